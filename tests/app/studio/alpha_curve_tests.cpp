#include "app/studio/alpha_curve.h"

#include <catch2/catch.hpp>

using namespace styleerd;
using namespace styleerd::studio;

TEST_CASE("Alpha keys: bad indices and out-of-range values", "[alpha_curve]") {
  std::vector<AlphaKey> keys;
  CHECK(move_key(keys, 0, 1.0, 0.5f) == -1);
  CHECK_FALSE(remove_key(keys, 0));
  CHECK_FALSE(remove_key(keys, -1));
  CHECK(find_key(keys, 0.0, 1.0) == -1);
  CHECK(evaluate_keys(keys, 1.0, 0.7f) == 0.7f);
  add_key(keys, -2.0, 3.0f);  // time clamped to 0, alpha to 1
  REQUIRE(keys.size() == 1);
  CHECK(keys[0].time_seconds == 0.0);
  CHECK(keys[0].alpha == 1.0f);
  add_key(keys, 1.0, -1.0f);
  CHECK(keys[1].alpha == 0.0f);
}

TEST_CASE("Alpha keys stay sorted through add, move and delete", "[alpha_curve]") {
  std::vector<AlphaKey> keys;
  CHECK(add_key(keys, 2.0, 1.0f) == 0);
  CHECK(add_key(keys, 0.0, 0.0f) == 0);
  CHECK(add_key(keys, 1.0, 0.5f) == 1);
  CHECK(add_key(keys, 1.0 + 1e-4, 0.25f) == 1);  // same time: replaces
  REQUIRE(keys.size() == 3);
  CHECK(keys[1].alpha == 0.25f);
  // Moving the first key past the last one re-sorts.
  const int moved = move_key(keys, 0, 3.0, 0.75f);
  CHECK(moved == 2);
  CHECK(keys[0].time_seconds == 1.0);
  CHECK(keys[2].time_seconds == 3.0);
  // Landing on another key replaces it.
  CHECK(move_key(keys, 0, 2.0, 0.1f) == 0);
  CHECK(keys.size() == 2);
  CHECK(find_key(keys, 2.05, 0.1) == 0);
  CHECK(find_key(keys, 2.5, 0.1) == -1);
  CHECK(remove_key(keys, 0));
  CHECK(keys.size() == 1);
}

TEST_CASE("Alpha keys evaluate piecewise linear and hold at the ends", "[alpha_curve]") {
  const float tol = 1e-6f;
  std::vector<AlphaKey> keys = {{1.0, 0.2f}, {3.0, 1.0f}};
  CHECK(evaluate_keys(keys, 0.0, 0.5f) == Approx(0.2f).margin(tol));
  CHECK(evaluate_keys(keys, 2.0, 0.5f) == Approx(0.6f).margin(tol));
  CHECK(evaluate_keys(keys, 2.5, 0.5f) == Approx(0.8f).margin(tol));
  CHECK(evaluate_keys(keys, 9.0, 0.5f) == Approx(1.0f).margin(tol));
}
