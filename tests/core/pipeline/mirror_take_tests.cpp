#include "core/pipeline/mirror_take.h"

#include <catch2/catch.hpp>

#include "core/motion/mirror.h"
#include "tests/core/motion/humanoid_fixtures.h"
#include "tests/core/motion/mirror_check.h"

namespace styleerd {
namespace {

TEST_CASE("mirror_for_user: a rig from its rest pose, a rig without sides refused") {
  const Clip clip = test::swinging_clip(test::mixamo_like_skeleton(), 12);
  Result<MirroredClip> mirrored = mirror_for_user(clip, "/nonexistent/model");
  REQUIRE(mirrored.ok());
  CHECK(mirrored->how == "mirrored from its rest pose");
  Result<std::vector<int>> partners = mirror_partners(clip.skeleton);
  REQUIRE(partners.ok());
  CHECK(test::worst_mirror_error(clip, mirrored->clip, *partners) < 1e-5f);

  Clip spine;
  spine.skeleton.add_joint("Hips", kNoParent, {0, 1, 0});
  spine.skeleton.add_joint("Spine", 0, {0, 0.1f, 0});
  spine.resize(3);
  Result<MirroredClip> refused = mirror_for_user(spine, "/nonexistent/model");
  REQUIRE_FALSE(refused.ok());
  CHECK_THAT(refused.error(), Catch::Contains("no joint has a left or right partner"));
}

TEST_CASE("mirrored_file_name: left and right swapped, _mirrored added, the extension kept") {
  CHECK(mirrored_file_name("/data/dataset-2_raise-up-left-hand_normal_008.bvh") ==
        "dataset-2_raise-up-right-hand_normal_008_mirrored.bvh");
  CHECK(mirrored_file_name("walk_turn_Right.glb") == "walk_turn_Left_mirrored.glb");
  CHECK(mirrored_file_name("a/b/CesiumMan.gltf") == "CesiumMan_mirrored.gltf");
  CHECK(mirrored_file_name("demo_walk_normal") == "demo_walk_normal_mirrored");
}

}  // namespace
}  // namespace styleerd
