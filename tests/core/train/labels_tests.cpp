#include "core/train/labels.h"

#include <catch2/catch.hpp>

using namespace styleerd;

TEST_CASE("Labels from Bandai and Xia file names", "[labels]") {
  auto bandai = labels_from_file_name("/x/dataset-2_walk-turn-left_elderly_011.bvh");
  REQUIRE(bandai);
  CHECK(bandai->style == "elderly");
  CHECK(bandai->content == "walk-turn-left");

  auto xia = labels_from_file_name("old_13_000.bvh");
  REQUIRE(xia);
  CHECK(xia->style == "old");
  CHECK(xia->content == "run");

  CHECK_FALSE(labels_from_file_name("old_99_000.bvh"));  // unknown content code
  CHECK_FALSE(labels_from_file_name("131_01.bvh"));
  CHECK_FALSE(labels_from_file_name("dataset-2_walk_normal_x.bvh"));
}

TEST_CASE("labels.csv parsing and its errors", "[labels]") {
  auto ok = parse_labels_csv("file,style,content\na.bvh, Proud ,walk\r\n\n# note\nb.bvh,old,run\n",
                             "labels.csv");
  REQUIRE(ok);
  CHECK(ok->size() == 2);
  CHECK(ok->at("a.bvh").style == "proud");

  auto fields = parse_labels_csv("a.bvh,proud\n", "labels.csv");
  REQUIRE_FALSE(fields);
  CHECK(fields.error().find("labels.csv:1:") == 0);

  auto twice = parse_labels_csv("a.bvh,proud,walk\na.bvh,old,walk\n", "l.csv");
  REQUIRE_FALSE(twice);
  CHECK(twice.error().find("l.csv:2:") == 0);

  auto empty = parse_labels_csv("a.bvh,,walk\n", "l.csv");
  CHECK_FALSE(empty);
}

TEST_CASE("Vocabulary is sorted and unique", "[labels]") {
  CHECK(vocabulary({"b", "a", "b"}) == std::vector<std::string>{"a", "b"});
}
