#include "app/studio/character.h"

#include <catch2/catch.hpp>

#include "core/motion/forward_kinematics.h"
#include "tests/core/motion/humanoid_rigs.h"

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

TEST_CASE("Character stands a Z-up file upright and leaves a Y-up one as it is", "[character]") {
  const test::Rig z_rig = test::build_rig(test::unreal_spec());
  const Clip z_walk = test::walk_clip(z_rig, 10);
  const Character z = make_character(z_walk, "unreal.bvh");
  CHECK(z.upright != glm::quat(1, 0, 0, 0));
  const int head = z_walk.skeleton.find("head"), pelvis = z_walk.skeleton.find("pelvis");
  const int foot = z_walk.skeleton.find("foot_l");
  for (int f = 0; f < z.num_frames(); ++f) {
    INFO("frame " << f);
    const std::span<const glm::vec3> p = z.positions(f);
    CHECK(p[head].y > p[pelvis].y + 0.4f);  // the head above the hips, along +Y
    CHECK(p[foot].y < p[pelvis].y - 0.6f);
    CHECK(std::abs(p[foot].y) < 0.15f);  // feet near the floor at y = 0
  }
  // The clip itself is kept as read (exports write the file's own axes).
  CHECK(z.clip.root_translations == z_walk.root_translations);

  const test::Rig y_rig = test::build_rig(test::mixamo_spec("mixamorig:"));
  const Clip y_walk = test::walk_clip(y_rig, 10);
  const Character y = make_character(y_walk, "mixamo.bvh");
  CHECK(y.upright == glm::quat(1, 0, 0, 0));
  CHECK(y.world == world_positions_all_frames(y_walk));
  // Not a humanoid: left as it is.
  CHECK(make_character(helper_root_clip(), "x.bvh").upright == glm::quat(1, 0, 0, 0));
}
