// Small humanoid skeletons and clips written for the tests (no shared data): a model-like
// skeleton with the bandai2 joint names lying along X at rest, a Mixamo-like T-pose, a
// CMU-like A-pose with zero-length helper joints, and a glTF-like skeleton with generic names
// under a Z-up armature node. Offsets are plausible human proportions in metres, made up here.
#pragma once

#include <cmath>
#include <string>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "core/motion/clip.h"
#include "core/motion/skeleton.h"

namespace styleerd::test {

// 21 joints named like the model skeleton; every bone along +-X at rest, left = +Z.
inline Skeleton model_like_skeleton() {
  Skeleton s;
  const int hips = s.add_joint("Hips", kNoParent, {0, 0.9f, 0});
  const int spine = s.add_joint("Spine", hips, {0.14f, 0, 0});
  const int chest = s.add_joint("Chest", spine, {0.10f, -0.004f, 0});
  const int neck = s.add_joint("Neck", chest, {0.17f, 0, 0});
  s.add_joint("Head", neck, {0.07f, 0, 0});
  for (int side = 0; side < 2; ++side) {
    const float z = side == 0 ? 1.0f : -1.0f;
    const std::string suffix = side == 0 ? "_L" : "_R";
    const int shoulder = s.add_joint("Shoulder" + suffix, chest, {0.13f, -0.002f, 0.05f * z});
    const int upper = s.add_joint("UpperArm" + suffix, shoulder, {0.05f * z, 0, 0});
    const int lower = s.add_joint("LowerArm" + suffix, upper, {0.25f * z, 0, 0});
    s.add_joint("Hand" + suffix, lower, {0.22f * z, 0, 0});
  }
  for (int side = 0; side < 2; ++side) {
    const float z = side == 0 ? 1.0f : -1.0f;
    const std::string suffix = side == 0 ? "_L" : "_R";
    const int upper = s.add_joint("UpperLeg" + suffix, hips, {-0.05f, 0, 0.09f * z});
    const int lower = s.add_joint("LowerLeg" + suffix, upper, {-0.40f, 0, 0});
    const int foot = s.add_joint("Foot" + suffix, lower, {-0.39f, 0, 0});
    s.add_joint("Toes" + suffix, foot, {-0.05f, 0.12f, 0});
  }
  return s;
}

// Mixamo-like names (mixamorig: prefix), T-pose, Y up, facing +Z, hips 1 m high, with a
// clavicle, three spine joints, finger and end joints.
inline Skeleton mixamo_like_skeleton() {
  Skeleton s;
  const int hips = s.add_joint("mixamorig:Hips", kNoParent, {0, 1.0f, 0});
  const int spine = s.add_joint("mixamorig:Spine", hips, {0, 0.10f, 0});
  const int spine1 = s.add_joint("mixamorig:Spine1", spine, {0, 0.12f, 0.01f});
  const int spine2 = s.add_joint("mixamorig:Spine2", spine1, {0, 0.13f, 0});
  const int neck = s.add_joint("mixamorig:Neck", spine2, {0, 0.15f, 0.01f});
  const int head = s.add_joint("mixamorig:Head", neck, {0, 0.10f, 0.02f});
  s.add_joint("mixamorig:HeadTop_End", head, {0, 0.18f, 0});
  for (int side = 0; side < 2; ++side) {
    const float x = side == 0 ? 1.0f : -1.0f;
    const std::string name = side == 0 ? "Left" : "Right";
    const int sh = s.add_joint("mixamorig:" + name + "Shoulder", spine2, {0.06f * x, 0.10f, 0});
    const int arm = s.add_joint("mixamorig:" + name + "Arm", sh, {0.12f * x, 0, 0});
    const int fore = s.add_joint("mixamorig:" + name + "ForeArm", arm, {0.27f * x, 0, 0});
    const int hand = s.add_joint("mixamorig:" + name + "Hand", fore, {0.25f * x, 0, 0});
    const int index = s.add_joint("mixamorig:" + name + "HandIndex1", hand, {0.09f * x, 0, 0.02f});
    s.add_joint("mixamorig:" + name + "HandIndex2", index, {0.03f * x, 0, 0});
    s.add_joint("mixamorig:" + name + "HandThumb1", hand, {0.03f * x, 0, 0.03f});
  }
  for (int side = 0; side < 2; ++side) {
    const float x = side == 0 ? 1.0f : -1.0f;
    const std::string name = side == 0 ? "Left" : "Right";
    const int up = s.add_joint("mixamorig:" + name + "UpLeg", hips, {0.09f * x, -0.06f, 0});
    const int leg = s.add_joint("mixamorig:" + name + "Leg", up, {0, -0.44f, 0});
    const int foot = s.add_joint("mixamorig:" + name + "Foot", leg, {0, -0.42f, -0.02f});
    const int toe = s.add_joint("mixamorig:" + name + "ToeBase", foot, {0, -0.06f, 0.13f});
    s.add_joint("mixamorig:" + name + "Toe_End", toe, {0, 0, 0.06f});
  }
  return s;
}

// CMU-like: zero-length LHipJoint / LowerBack / Neck / LeftShoulder helpers, A-pose arms
// (45 degrees down), Y up, facing +Z, a little smaller than the model.
inline Skeleton cmu_like_skeleton() {
  Skeleton s;
  const float d = std::sqrt(0.5f);
  const int hips = s.add_joint("Hips", kNoParent, {0, 0.85f, 0});
  for (int side = 0; side < 2; ++side) {
    const float x = side == 0 ? 1.0f : -1.0f;
    const std::string n = side == 0 ? "Left" : "Right";
    const int helper = s.add_joint(side == 0 ? "LHipJoint" : "RHipJoint", hips, {0, 0, 0});
    const int up = s.add_joint(n + "UpLeg", helper, {0.08f * x, -0.05f, 0.02f});
    const int leg = s.add_joint(n + "Leg", up, {0.05f * x, -0.36f, 0});
    const int foot = s.add_joint(n + "Foot", leg, {0.05f * x, -0.36f, 0});
    s.add_joint(n + "ToeBase", foot, {0, -0.04f, 0.11f});
  }
  const int lower_back = s.add_joint("LowerBack", hips, {0, 0, 0});
  const int spine = s.add_joint("Spine", lower_back, {0, 0.10f, -0.01f});
  const int spine1 = s.add_joint("Spine1", spine, {0, 0.10f, 0});
  const int neck = s.add_joint("Neck", spine1, {0, 0, 0});
  const int neck1 = s.add_joint("Neck1", neck, {0, 0.09f, 0.01f});
  s.add_joint("Head", neck1, {0, 0.09f, 0});
  for (int side = 0; side < 2; ++side) {
    const float x = side == 0 ? 1.0f : -1.0f;
    const std::string n = side == 0 ? "Left" : "Right";
    const int sh = s.add_joint(n + "Shoulder", spine1, {0, 0, 0});
    const int arm = s.add_joint(n + "Arm", sh, {0.17f * x, 0.06f, -0.01f});
    const int fore = s.add_joint(n + "ForeArm", arm, {0.25f * d * x, -0.25f * d, 0});
    const int hand = s.add_joint(n + "Hand", fore, {0.18f * d * x, -0.18f * d, 0});
    s.add_joint(n + "FingerBase", hand, {0, 0, 0});
    s.add_joint(side == 0 ? "LThumb" : "RThumb", hand, {0.02f * x, -0.02f, 0.02f});
  }
  return s;
}

// glTF-like: a Z-up armature node (rotated -90 degrees about X) above generic names with no
// hint but sides and body parts (leg_joint_L_1 ...), non-identity rest rotations.
inline Skeleton gltf_like_skeleton() {
  Skeleton s;
  const glm::quat z_up = glm::angleAxis(-1.5707964f, glm::vec3(1, 0, 0));
  const int armature = s.add_joint("Armature", kNoParent, {0, 0, 0}, z_up);
  // Below the armature, Z is up and -Y forward.
  const glm::quat twist = glm::angleAxis(0.3f, glm::vec3(0, 0, 1));
  const int torso1 = s.add_joint("torso_joint_1", armature, {0, 0, 0.95f}, twist);
  const glm::quat untwist = glm::conjugate(twist);
  for (int side = 0; side < 2; ++side) {
    const float x = side == 0 ? 1.0f : -1.0f;
    const std::string n = side == 0 ? "L" : "R";
    const int l1 = s.add_joint("leg_joint_" + n + "_1", torso1,
                               untwist * glm::vec3(0.1f * x, 0, -0.05f), untwist);
    const int l2 = s.add_joint("leg_joint_" + n + "_2", l1, {0, 0, -0.42f});
    const int l3 = s.add_joint("leg_joint_" + n + "_3", l2, {0, 0.01f, -0.40f});
    s.add_joint("leg_joint_" + n + "_5", l3, {0, -0.12f, -0.06f});
  }
  const int torso2 =
      s.add_joint("torso_joint_2", torso1, untwist * glm::vec3(0, 0, 0.15f), untwist);
  const int torso3 = s.add_joint("torso_joint_3", torso2, {0, 0, 0.22f});
  const int neck1 = s.add_joint("neck_joint_1", torso3, {0, 0, 0.12f});
  s.add_joint("neck_joint_2", neck1, {0, -0.01f, 0.1f});
  for (int side = 0; side < 2; ++side) {
    const float x = side == 0 ? 1.0f : -1.0f;
    const std::string n = side == 0 ? "L" : "R";
    const glm::quat down = glm::angleAxis(-1.2f * x, glm::vec3(0, 1, 0));
    const int a1 = s.add_joint("arm_joint_" + n + "_1", torso3, {0.18f * x, 0, 0.05f}, down);
    const int a2 = s.add_joint("arm_joint_" + n + "_2", a1, {0.27f * x, 0, 0});
    s.add_joint("arm_joint_" + n + "_3", a2, {0.24f * x, 0, 0});
  }
  return s;
}

// A clip of `frames` frames on `skeleton`: every joint swings smoothly about its own axes
// (a few tens of degrees), the root walks along a curve and turns. Deterministic.
inline Clip swinging_clip(const Skeleton& skeleton, int frames, double fps = 30.0) {
  Clip clip;
  clip.name = "swinging";
  clip.skeleton = skeleton;
  clip.fps = fps;
  clip.resize(frames);
  const int n = skeleton.num_joints();
  for (int f = 0; f < frames; ++f) {
    const float t = static_cast<float>(f / fps);
    std::span<glm::quat> local = clip.rotations(f);
    for (int j = 0; j < n; ++j) {
      const float a = 0.4f * std::sin(2.1f * t + 0.7f * j);
      const float b = 0.25f * std::cos(1.3f * t + 0.3f * j);
      const float c = 0.15f * std::sin(0.9f * t + 1.1f * j);
      const glm::quat swing = glm::quat(glm::vec3(a, b, c));
      local[j] = glm::normalize(skeleton.rest_rotations[j] * swing);
    }
    const glm::vec3 rest = skeleton.rest_offsets[0];
    clip.root_translations[f] =
        rest + glm::vec3(0.8f * std::sin(0.4f * t), 0.03f * std::sin(5.0f * t), 1.2f * t);
  }
  return clip;
}

}  // namespace styleerd::test
