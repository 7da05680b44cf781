#include "core/io/length_unit.h"

#include <catch2/catch.hpp>

using namespace styleerd;

TEST_CASE("Length units: bad names and numbers", "[unit]") {
  for (const char* bad : {"", "feet", "CM", "-1", "0", "1e999", "nan", "2m"}) {
    INFO(bad);
    Result<float> unit = parse_length_unit(bad);
    REQUIRE_FALSE(unit.ok());
    CHECK_THAT(unit.error(), Catch::Contains("is not one of m, cm, mm, inch"));
  }
}

TEST_CASE("Length units: names and numbers in metres per unit", "[unit]") {
  CHECK(*parse_length_unit("m") == 1.0f);
  CHECK(*parse_length_unit("cm") == 0.01f);
  CHECK(*parse_length_unit("mm") == 0.001f);
  CHECK(*parse_length_unit("inch") == 0.0254f);
  CHECK(*parse_length_unit("0.056444") == Approx(0.056444f));
  CHECK(length_unit_name(0.01f) == "cm");
  CHECK(length_unit_name(0.0254f / 0.45f) == "CMU (0.0254/0.45 m)");
  CHECK(length_unit_name(0.5f) == "0.5 m");
}
