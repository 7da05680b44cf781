// The parts of SceneRenderer that need no GL: the floor's size and grid spacing.
#include "render/scene_renderer.h"

#include <limits>

#include <catch2/catch.hpp>

using styleerd::render::grid_spacing_for;
using styleerd::render::ground_half_size_for;

TEST_CASE("The grid spacing follows the character's size", "[scene_renderer]") {
  CHECK(grid_spacing_for(1.7f) == Approx(1.0f));
  CHECK(grid_spacing_for(1.2f) == Approx(1.0f));    // a child or CesiumMan: still metres
  CHECK(grid_spacing_for(55.0f) == Approx(10.0f));  // the Fox, 55 units tall
  CHECK(grid_spacing_for(0.2f) == Approx(0.1f));
  // Bad sizes fall back to metres; absurd ones are clamped.
  CHECK(grid_spacing_for(0.0f) == Approx(1.0f));
  CHECK(grid_spacing_for(-3.0f) == Approx(1.0f));
  CHECK(grid_spacing_for(1e9f) == Approx(1000.0f));
}

TEST_CASE("The floor reaches five character sizes out and at least 8 m", "[scene_renderer]") {
  CHECK(ground_half_size_for(1.2f) == Approx(8.0f));
  CHECK(ground_half_size_for(1.7f) == Approx(8.5f));
  CHECK(ground_half_size_for(55.0f) == Approx(275.0f));
  CHECK(ground_half_size_for(std::numeric_limits<float>::quiet_NaN()) == Approx(8.0f));
}
