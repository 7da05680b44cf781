#include "app/studio/character.h"

#include <catch2/catch.hpp>

using namespace styleerd;
using namespace styleerd::studio;

namespace {

// joint_Root (static) -> Hips with two legs, like bandai2's layout.
Clip helper_root_clip() {
  Clip clip;
  const int root = clip.skeleton.add_joint("joint_Root", kNoParent, {0, 0, 0});
  const int hips = clip.skeleton.add_joint("Hips", root, {0, 1, 0});
  clip.skeleton.add_joint("LegL", hips, {0.1f, -0.9f, 0});
  clip.skeleton.add_joint("LegR", hips, {-0.1f, -0.9f, 0});
  clip.resize(3);
  clip.fps = 10.0;
  return clip;
}

}  // namespace

TEST_CASE("Character of an empty clip draws nothing and frames a default box", "[character]") {
  Character c = make_character(Clip{}, "");
  CHECK(c.empty());
  CHECK(c.positions(0).empty());
  CHECK(c.frame_at(5.0, true) == 0);
  glm::vec3 lo, hi;
  c.frame_bounds(0, lo, hi);
  CHECK(hi.y > lo.y);
}

TEST_CASE("Character hides helper joints above the hips and maps time to frames", "[character]") {
  Character c = make_character(helper_root_clip(), "x.bvh");
  REQUIRE(c.num_frames() == 3);
  CHECK(c.display_root == 1);
  CHECK(c.parents[0] == kHiddenJoint);
  CHECK(c.parents[1] == kNoParent);
  CHECK(c.parents[2] == 1);
  CHECK(c.root_position(0).y == Approx(1.0f).margin(1e-6f));
  CHECK(c.bone_radius_m > 0.005f);
  // Frame k covers [k / fps, (k + 1) / fps).
  CHECK(c.frame_at(0.0, false) == 0);
  CHECK(c.frame_at(0.1, false) == 1);
  CHECK(c.frame_at(0.29, false) == 2);
  CHECK(c.frame_at(0.35, false) == 2);
  CHECK(c.frame_at(0.35, true) == 0);
  CHECK(c.frame_at(-0.05, true) == 2);
  glm::vec3 lo, hi;
  c.frame_bounds(0, lo, hi);
  CHECK(lo.y == Approx(0.1f).margin(1e-6f));  // the hidden root at y = 0 is left out
  CHECK(hi.y == Approx(1.0f).margin(1e-6f));
}
