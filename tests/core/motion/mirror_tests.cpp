#include "core/motion/mirror.h"

#include <catch2/catch.hpp>

#include <cmath>

#include "core/motion/forward_kinematics.h"
#include "tests/core/model/model_skeleton_fixture.h"
#include "tests/core/motion/mirror_check.h"

namespace styleerd {
namespace {

float rotation_distance(const glm::quat& a, const glm::quat& b) {
  return 1.0f - std::abs(glm::dot(glm::normalize(a), glm::normalize(b)));
}

// The fixture skeleton re-expressed with other joint frames, as rigs are built: every joint's
// frame turned by `frames[j]` (a quarter-turn rotation), the right side's unlike the left's,
// the way bandai2's right arm points along -x where its left points along +x. Offsets and
// motion are rewritten so that every world position stays the same.
struct Reframed {
  Skeleton skeleton;
  std::vector<glm::quat> frames;
  std::vector<glm::quat> reference;  // the fixture's symmetric rest pose, in the new frames

  Clip convert(const Clip& clip) const {
    Clip out = clip;
    out.skeleton = skeleton;
    for (int f = 0; f < clip.num_frames(); ++f) {
      const std::span<const glm::quat> in = clip.rotations(f);
      const std::span<glm::quat> q = out.rotations(f);
      for (int j = 0; j < clip.num_joints(); ++j) {
        const int p = skeleton.parents[j];
        const glm::quat parent_frame = p == kNoParent ? glm::quat(1, 0, 0, 0) : frames[p];
        q[j] = glm::conjugate(parent_frame) * in[j] * frames[j];
      }
    }
    return out;
  }
};

Reframed reframed_fixture() {
  Reframed r;
  r.skeleton = test::model_skeleton_fixture();
  const int n = r.skeleton.num_joints();
  const glm::quat half_y = glm::angleAxis(glm::pi<float>(), glm::vec3(0, 1, 0));
  const glm::quat quarter_x = glm::angleAxis(glm::half_pi<float>(), glm::vec3(1, 0, 0));
  const glm::quat quarter_z = glm::angleAxis(glm::half_pi<float>(), glm::vec3(0, 0, 1));
  r.frames.assign(static_cast<size_t>(n), glm::quat(1, 0, 0, 0));
  for (int j = 0; j < n; ++j) {
    const std::string& name = r.skeleton.names[j];
    if (name == "Chest") r.frames[j] = quarter_x;  // a quarter turn from the hips' frame
    if (name.ends_with("_R")) r.frames[j] = half_y;
    if (name.starts_with("UpperLeg") || name.starts_with("LowerLeg")) {
      r.frames[j] = r.frames[j] * quarter_z;
    }
  }
  const Skeleton original = r.skeleton;
  for (int j = 1; j < n; ++j) {
    const int p = original.parents[j];
    r.skeleton.rest_offsets[j] = glm::conjugate(r.frames[p]) * original.rest_offsets[j];
  }
  r.reference.resize(static_cast<size_t>(n));
  for (int j = 0; j < n; ++j) {
    const int p = original.parents[j];
    r.reference[j] =
        (p == kNoParent ? glm::quat(1, 0, 0, 0) : glm::conjugate(r.frames[p])) * r.frames[j];
  }
  return r;
}

// A lopsided motion: the left arm raised, the body turning left, so that its mirror differs.
Clip lopsided_walk(int frames = 30) {
  Clip clip = test::walking_fixture(frames, 0.8f);
  const int arm = clip.skeleton.find("UpperArm_L");
  const int elbow = clip.skeleton.find("LowerArm_R");
  for (int f = 0; f < frames; ++f) {
    clip.rotations(f)[arm] = glm::angleAxis(1.2f + 0.01f * f, glm::normalize(glm::vec3(0, 1, 1)));
    clip.rotations(f)[elbow] = glm::angleAxis(0.6f, glm::vec3(0, 1, 0));
  }
  return clip;
}

TEST_CASE("Mirror: left and right partners come from the joints' names") {
  const Skeleton skeleton = test::model_skeleton_fixture();
  Result<std::vector<int>> partners = mirror_partners(skeleton);
  REQUIRE(partners.ok());
  CHECK((*partners)[skeleton.find("Hips")] == skeleton.find("Hips"));
  CHECK((*partners)[skeleton.find("Head")] == skeleton.find("Head"));
  CHECK((*partners)[skeleton.find("UpperArm_L")] == skeleton.find("UpperArm_R"));
  CHECK((*partners)[skeleton.find("Toes_R")] == skeleton.find("Toes_L"));

  Skeleton mixamo;
  const int hips = mixamo.add_joint("mixamorig:Hips", kNoParent, {0, 1, 0});
  const int left = mixamo.add_joint("mixamorig:LeftUpLeg", hips, {0.1f, 0, 0});
  mixamo.add_joint("mixamorig:LeftLeg", left, {0, -0.4f, 0});
  const int right = mixamo.add_joint("mixamorig:RightUpLeg", hips, {-0.1f, 0, 0});
  mixamo.add_joint("mixamorig:RightLeg", right, {0, -0.4f, 0});
  Result<std::vector<int>> m = mirror_partners(mixamo);
  REQUIRE(m.ok());
  CHECK(*m == std::vector<int>{0, 3, 4, 1, 2});

  // CMU's hands: "lhand" and "rhand", a side glued to the word.
  Skeleton cmu;
  const int root = cmu.add_joint("Hips", kNoParent, {0, 1, 0});
  const int lw = cmu.add_joint("LeftWrist", root, {0.5f, 0, 0});
  cmu.add_joint("lhand", lw, {0.1f, 0, 0});
  const int rw = cmu.add_joint("RightWrist", root, {-0.5f, 0, 0});
  cmu.add_joint("rhand", rw, {-0.1f, 0, 0});
  Result<std::vector<int>> hands = mirror_partners(cmu);
  REQUIRE(hands.ok());
  CHECK(*hands == std::vector<int>{0, 3, 4, 1, 2});

  // CesiumMan's arms: numbered up one side and down the other, paired by where they hang.
  Skeleton cesium;
  const int torso = cesium.add_joint("torso_joint_3", kNoParent, {0, 1, 0});
  const int r1 = cesium.add_joint("Skeleton_arm_joint_R", torso, {-0.2f, 0, 0});
  cesium.add_joint("Skeleton_arm_joint_R__2_", r1, {-0.3f, 0, 0});
  const int l4 = cesium.add_joint("Skeleton_arm_joint_L__4_", torso, {0.2f, 0, 0});
  cesium.add_joint("Skeleton_arm_joint_L__3_", l4, {0.3f, 0, 0});
  Result<std::vector<int>> numbered = mirror_partners(cesium);
  REQUIRE(numbered.ok());
  CHECK(*numbered == std::vector<int>{0, 3, 4, 1, 2});
  // Two candidates hanging from the same joint: no guess, an error.
  cesium.add_joint("Skeleton_arm_joint_L__9_", torso, {0.2f, 0.1f, 0});
  Result<std::vector<int>> ambiguous = mirror_partners(cesium);
  REQUIRE_FALSE(ambiguous.ok());
  CHECK_THAT(ambiguous.error(), Catch::Contains("no joint of the other side"));
}

TEST_CASE("Mirror: a side without its partner, or hung elsewhere, is named") {
  Skeleton lone;
  const int hips = lone.add_joint("Hips", kNoParent, {0, 1, 0});
  lone.add_joint("Hand_L", hips, {0.3f, 0, 0});
  Result<std::vector<int>> a = mirror_partners(lone);
  REQUIRE_FALSE(a.ok());
  CHECK_THAT(a.error(), Catch::Contains("'Hand_L'") && Catch::Contains("no joint of the other"));

  Skeleton crooked;
  const int root = crooked.add_joint("Hips", kNoParent, {0, 1, 0});
  const int arm = crooked.add_joint("Arm_L", root, {0.2f, 0, 0});
  crooked.add_joint("Arm_R", root, {-0.2f, 0, 0});
  crooked.add_joint("Hand_L", arm, {0.3f, 0, 0});
  crooked.add_joint("Hand_R", root, {-0.5f, 0, 0});
  // Hand_R's name pairs it with Hand_L, but it hangs from the hips, not from Arm_R.
  Result<std::vector<int>> b = mirror_partners(crooked);
  REQUIRE_FALSE(b.ok());
  CHECK_THAT(b.error(), Catch::Contains("'Hand_L'") && Catch::Contains("no joint of the other") &&
                            Catch::Contains("'Hand_R' hangs from 'Hips'"));

  // A joint of no side (a prop) under one side's hand has no mirror image.
  Skeleton prop;
  const int p_root = prop.add_joint("Hips", kNoParent, {0, 1, 0});
  const int p_left = prop.add_joint("Hand_L", p_root, {0.3f, 0, 0});
  prop.add_joint("Hand_R", p_root, {-0.3f, 0, 0});
  prop.add_joint("Sword", p_left, {0.1f, 0, 0});
  Result<std::vector<int>> sword = mirror_partners(prop);
  REQUIRE_FALSE(sword.ok());
  CHECK_THAT(sword.error(), Catch::Contains("'Sword'") && Catch::Contains("not partners"));

  Skeleton spine;
  spine.add_joint("Hips", kNoParent, {0, 1, 0});
  spine.add_joint("Spine", 0, {0, 0.1f, 0});
  Result<MirrorMap> c = mirror_map(spine, std::vector<glm::quat>(2, glm::quat(1, 0, 0, 0)));
  REQUIRE_FALSE(c.ok());
  CHECK_THAT(c.error(), Catch::Contains("no joint has a left or right partner"));
}

TEST_CASE("Mirror: every joint lands on the reflection of its partner, in any joint frames") {
  const Reframed r = reframed_fixture();
  Result<MirrorMap> map = mirror_map(r.skeleton, r.reference);
  REQUIRE(map.ok());
  CHECK(map->pairs == 8);
  const Clip clip = r.convert(lopsided_walk());
  const Clip mirrored = mirror_clip(clip, *map);
  REQUIRE(mirrored.num_frames() == clip.num_frames());
  CHECK(test::worst_mirror_error(clip, mirrored, map->partners) < 1e-5f);
  // The motion did change: the raised arm is now the right one.
  const std::vector<glm::vec3> before = world_positions_all_frames(clip);
  const std::vector<glm::vec3> after = world_positions_all_frames(mirrored);
  const int left_hand = clip.skeleton.find("Hand_L");
  CHECK(glm::length(after[left_hand] - before[left_hand]) > 0.1f);
}

TEST_CASE("Mirror: the reference pose mirrors onto itself and twice is the clip again") {
  const Reframed r = reframed_fixture();
  Result<MirrorMap> map = mirror_map(r.skeleton, r.reference);
  REQUIRE(map.ok());
  Clip pose;
  pose.skeleton = r.skeleton;
  pose.resize(1);
  for (int j = 0; j < pose.num_joints(); ++j) pose.rotations(0)[j] = r.reference[j];
  const Clip mirrored_pose = mirror_clip(pose, *map);
  for (int j = 0; j < pose.num_joints(); ++j) {
    INFO(pose.skeleton.names[j]);
    CHECK(rotation_distance(mirrored_pose.rotations(0)[j], r.reference[j]) < 1e-6f);
  }

  const Clip clip = r.convert(lopsided_walk());
  const Clip twice = mirror_clip(mirror_clip(clip, *map), *map);
  float worst_rotation = 0.0f, worst_root = 0.0f;
  for (int f = 0; f < clip.num_frames(); ++f) {
    worst_root =
        std::max(worst_root, glm::length(twice.root_translations[f] - clip.root_translations[f]));
    for (int j = 0; j < clip.num_joints(); ++j) {
      worst_rotation =
          std::max(worst_rotation, rotation_distance(twice.rotations(f)[j], clip.rotations(f)[j]));
    }
  }
  CHECK(worst_rotation < 1e-6f);
  CHECK(worst_root < 1e-6f);
}

TEST_CASE("Mirror: a reference a few degrees off symmetric gives the same map") {
  const Reframed r = reframed_fixture();
  std::vector<glm::quat> off = r.reference;
  for (size_t j = 0; j < off.size(); ++j) {
    off[j] =
        off[j] * glm::angleAxis(0.02f * std::sin(1.0f + j), glm::normalize(glm::vec3(1, 2, 3)));
  }
  Result<MirrorMap> exact = mirror_map(r.skeleton, r.reference);
  Result<MirrorMap> noisy = mirror_map(r.skeleton, off);
  REQUIRE(exact.ok());
  REQUIRE(noisy.ok());
  for (size_t j = 0; j < off.size(); ++j) {
    INFO(r.skeleton.names[j]);
    CHECK(rotation_distance(noisy->corrections[j], exact->corrections[j]) < 1e-6f);
  }
}

TEST_CASE("Mirror: sides built unlike, or a pose of the wrong size, are refused") {
  const Reframed r = reframed_fixture();
  Skeleton longer = r.skeleton;
  longer.rest_offsets[longer.find("Hand_R")] *= 1.3f;
  Result<MirrorMap> a = mirror_map(longer, r.reference);
  REQUIRE_FALSE(a.ok());
  CHECK_THAT(a.error(), Catch::Contains("Hand_") && Catch::Contains("is not the mirror"));

  Result<MirrorMap> b = mirror_map(r.skeleton, std::vector<glm::quat>(3, glm::quat(1, 0, 0, 0)));
  REQUIRE_FALSE(b.ok());
  CHECK_THAT(b.error(), Catch::Contains("3 rotations for 21 joints"));

  // The joints' frames taken as the world's (an identity reference): the right arm's half
  // turn makes its offsets point the other way from the left's mirror.
  Result<MirrorMap> c =
      mirror_map(r.skeleton, std::vector<glm::quat>(r.reference.size(), glm::quat(1, 0, 0, 0)));
  REQUIRE_FALSE(c.ok());
  CHECK_THAT(c.error(), Catch::Contains("cannot mirror"));
}

TEST_CASE("Mirror: a rig facing +x at rest is mirrored across its own left and right") {
  const glm::quat turn = glm::angleAxis(glm::half_pi<float>(), glm::vec3(0, 1, 0));
  const Clip facing_z = lopsided_walk();
  Clip clip = facing_z;
  for (glm::vec3& o : clip.skeleton.rest_offsets) o = turn * o;
  for (int f = 0; f < clip.num_frames(); ++f) {
    clip.root_translations[f] = turn * facing_z.root_translations[f];
    for (int j = 0; j < clip.num_joints(); ++j) {
      clip.rotations(f)[j] = turn * facing_z.rotations(f)[j] * glm::conjugate(turn);
    }
  }
  Result<MirrorMap> map =
      mirror_map(clip.skeleton, std::vector<glm::quat>(clip.num_joints(), glm::quat(1, 0, 0, 0)));
  REQUIRE(map.ok());
  CHECK(map->axis == 2);
  CHECK(test::worst_mirror_error(clip, mirror_clip(clip, *map), map->partners, 2) < 1e-5f);
}

TEST_CASE("Mirror: labels swap left and right as words") {
  CHECK(mirrored_label("raise-up-left-hand") == "raise-up-right-hand");
  CHECK(mirrored_label("walk-turn-right") == "walk-turn-left");
  CHECK(mirrored_label("wave_Left_hand") == "wave_Right_hand");
  CHECK(mirrored_label("TURN RIGHT") == "TURN LEFT");
  CHECK(mirrored_label("left") == "right");
  CHECK(mirrored_label("walk") == "walk");
  CHECK(mirrored_label("leftover-brighten") == "leftover-brighten");
  CHECK(mirrored_label("") == "");
}

}  // namespace
}  // namespace styleerd
