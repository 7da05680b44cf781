// A skeleton with the model's 21 bandai2 joint names and plausible offsets (metres), written
// by us for tests (not taken from the data), standing upright and facing +Z at rest, and a
// walking-like clip on it.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include <glm/gtc/constants.hpp>

#include "core/motion/clip.h"

namespace styleerd::test {

inline Skeleton model_skeleton_fixture() {
  Skeleton s;
  const int hips = s.add_joint("Hips", kNoParent, {0, 0.93f, 0});
  const int spine = s.add_joint("Spine", hips, {0, 0.1f, 0});
  const int chest = s.add_joint("Chest", spine, {0, 0.12f, 0});
  const int neck = s.add_joint("Neck", chest, {0, 0.2f, 0});
  s.add_joint("Head", neck, {0, 0.08f, 0});
  for (int side = 0; side < 2; ++side) {
    const float x = side == 0 ? 1.0f : -1.0f;
    const char* suffix = side == 0 ? "_L" : "_R";
    const int shoulder =
        s.add_joint(std::string("Shoulder") + suffix, chest, {x * 0.05f, 0.15f, 0});
    const int upper = s.add_joint(std::string("UpperArm") + suffix, shoulder, {x * 0.12f, 0, 0});
    const int lower = s.add_joint(std::string("LowerArm") + suffix, upper, {x * 0.26f, 0, 0});
    s.add_joint(std::string("Hand") + suffix, lower, {x * 0.24f, 0, 0});
  }
  for (int side = 0; side < 2; ++side) {
    const float x = side == 0 ? 1.0f : -1.0f;
    const char* suffix = side == 0 ? "_L" : "_R";
    const int upper = s.add_joint(std::string("UpperLeg") + suffix, hips, {x * 0.09f, -0.05f, 0});
    const int lower = s.add_joint(std::string("LowerLeg") + suffix, upper, {0, -0.41f, 0});
    const int foot = s.add_joint(std::string("Foot") + suffix, lower, {0, -0.41f, 0});
    s.add_joint(std::string("Toes") + suffix, foot, {0, -0.05f, 0.12f});
  }
  return s;
}

// A walk-like motion: root moves along a curve and turns, legs and arms swing.
inline Clip walking_fixture(int frames = 48, float turn_rad_per_s = 0.5f) {
  Clip clip;
  clip.name = "walking_fixture";
  clip.skeleton = model_skeleton_fixture();
  clip.fps = 30;
  clip.resize(frames);
  float heading = 0.3f;
  glm::vec3 root(0.5f, 0.93f, -1.0f);
  for (int f = 0; f < frames; ++f) {
    const float t = f / 30.0f;
    heading += turn_rad_per_s / 30.0f;
    root += glm::angleAxis(heading, glm::vec3(0, 1, 0)) * glm::vec3(0, 0, 1.2f / 30.0f);
    root.y = 0.93f + 0.02f * std::sin(t * 12.0f);
    clip.root_translations[f] = root;
    std::span<glm::quat> q = clip.rotations(f);
    q[0] = glm::angleAxis(heading, glm::vec3(0, 1, 0)) *
           glm::angleAxis(0.05f * std::sin(t * 6.0f), glm::vec3(0, 0, 1));
    const float swing = 0.5f * std::sin(t * 6.0f);
    q[clip.skeleton.find("UpperLeg_L")] = glm::angleAxis(swing, glm::vec3(1, 0, 0));
    q[clip.skeleton.find("UpperLeg_R")] = glm::angleAxis(-swing, glm::vec3(1, 0, 0));
    q[clip.skeleton.find("LowerLeg_L")] =
        glm::angleAxis(0.3f + 0.3f * std::cos(t * 6), glm::vec3(1, 0, 0));
    q[clip.skeleton.find("UpperArm_L")] = glm::angleAxis(-swing, glm::vec3(1, 0, 0));
    q[clip.skeleton.find("Spine")] = glm::angleAxis(0.1f * swing, glm::vec3(0, 1, 0));
  }
  return clip;
}

// The walking fixture with both knees and both arms swinging alike (the fixture bends the
// left knee only), so that the data's mean pose stands symmetric, as real data does (the
// mirror, core/motion/mirror.h, needs that).
inline Clip symmetric_walking_fixture(int frames = 48, float turn_rad_per_s = 0.5f) {
  Clip clip = walking_fixture(frames, turn_rad_per_s);
  const Skeleton& s = clip.skeleton;
  for (int f = 0; f < frames; ++f) {
    const std::span<glm::quat> q = clip.rotations(f);
    const float t = f / 30.0f;
    q[s.find("LowerLeg_L")] = glm::angleAxis(0.3f + 0.3f * std::cos(t * 6), glm::vec3(1, 0, 0));
    q[s.find("LowerLeg_R")] = glm::angleAxis(0.3f - 0.3f * std::cos(t * 6), glm::vec3(1, 0, 0));
    q[s.find("UpperArm_R")] = glm::angleAxis(0.5f * std::sin(t * 6), glm::vec3(1, 0, 0));
  }
  return clip;
}

// Standing for a second (the feet planted), then the walking fixture's legs on the spot (the
// root still): a clip whose contacts are not all zero, as the walking fixture's are.
inline Clip standing_then_stepping_fixture(int frames = 60) {
  Clip clip = walking_fixture(frames, 0.0f);
  const std::vector<glm::quat> first(clip.rotations(0).begin(), clip.rotations(0).end());
  for (int f = 0; f < clip.num_frames(); ++f) {
    if (f < 30) {
      std::copy(first.begin(), first.end(), clip.rotations(f).begin());
      clip.root_translations[f] = clip.root_translations[0];
    }
    clip.root_translations[f] = {0.5f, clip.root_translations[f].y, -1.0f};
  }
  return clip;
}

}  // namespace styleerd::test
