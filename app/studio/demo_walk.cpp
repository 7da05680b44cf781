#include "app/studio/demo_walk.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/motion/forward_kinematics.h"

namespace styleerd::studio {

namespace {

constexpr float kDeg = static_cast<float>(M_PI / 180.0);

glm::quat rot_x(float rad) { return glm::angleAxis(rad, glm::vec3(1, 0, 0)); }
glm::quat rot_y(float rad) { return glm::angleAxis(rad, glm::vec3(0, 1, 0)); }
glm::quat rot_z(float rad) { return glm::angleAxis(rad, glm::vec3(0, 0, 1)); }

struct LegAngles {
  float hip, knee, ankle;  // radians; hip > 0 swings the leg forward, knee > 0 bends it
};

// One leg at gait phase p (radians): swing while the thigh moves forward (cos p > 0).
LegAngles leg_at(float p) {
  LegAngles a;
  a.hip = 24.0f * kDeg * std::sin(p);
  const float swing = std::max(0.0f, std::cos(p));
  a.knee = 6.0f * kDeg + 55.0f * kDeg * swing * swing;
  // Foot kept level with the ground, plus a push-off before the swing starts.
  const float push = std::max(0.0f, -std::sin(p)) * std::max(0.0f, std::cos(p + 0.6f));
  a.ankle = a.hip - a.knee + 20.0f * kDeg * push;
  return a;
}

}  // namespace

Skeleton demo_skeleton() {
  Skeleton s;
  const int hips = s.add_joint("Hips", kNoParent, {0.0f, 0.93f, 0.0f});
  const int spine = s.add_joint("Spine", hips, {0.0f, 0.10f, 0.0f});
  const int chest = s.add_joint("Chest", spine, {0.0f, 0.14f, 0.0f});
  const int neck = s.add_joint("Neck", chest, {0.0f, 0.20f, 0.0f});
  s.add_joint("Head", neck, {0.0f, 0.10f, 0.01f});
  s.end_sites.back() = glm::vec3(0.0f, 0.16f, 0.0f);
  for (float side : {1.0f, -1.0f}) {
    const char* suffix = side > 0 ? "_L" : "_R";
    const int shoulder =
        s.add_joint(std::string("Shoulder") + suffix, chest, {0.03f * side, 0.16f, 0.0f});
    const int upper = s.add_joint(std::string("UpperArm") + suffix, shoulder, {0.14f * side, 0, 0});
    const int lower = s.add_joint(std::string("LowerArm") + suffix, upper, {0.27f * side, 0, 0});
    s.add_joint(std::string("Hand") + suffix, lower, {0.25f * side, 0, 0});
    s.end_sites.back() = glm::vec3(0.08f * side, 0, 0);
  }
  for (float side : {1.0f, -1.0f}) {
    const char* suffix = side > 0 ? "_L" : "_R";
    const int upper =
        s.add_joint(std::string("UpperLeg") + suffix, hips, {0.09f * side, -0.04f, 0.0f});
    const int lower = s.add_joint(std::string("LowerLeg") + suffix, upper, {0.0f, -0.42f, 0.0f});
    const int foot = s.add_joint(std::string("Foot") + suffix, lower, {0.0f, -0.41f, 0.0f});
    s.add_joint(std::string("Toes") + suffix, foot, {0.0f, -0.05f, 0.13f});
    s.end_sites.back() = glm::vec3(0.0f, 0.0f, 0.05f);
  }
  return s;
}

Clip make_demo_walk(const DemoWalkOptions& options) {
  Clip clip;
  clip.name = "demo_walk_normal";
  clip.skeleton = demo_skeleton();
  clip.fps = options.fps > 0 ? options.fps : 30.0;
  const int num_frames =
      std::max(2, static_cast<int>(std::lround(options.duration_seconds * clip.fps)) + 1);
  clip.resize(num_frames);
  const Skeleton& s = clip.skeleton;
  const int hips = s.find("Hips"), spine = s.find("Spine"), chest = s.find("Chest");
  const int neck = s.find("Neck"), head = s.find("Head");
  const int feet[] = {s.find("Foot_L"), s.find("Toes_L"), s.find("Foot_R"), s.find("Toes_R")};

  std::vector<glm::vec3> world(static_cast<size_t>(clip.num_joints()));
  std::vector<glm::quat> world_rot(world.size());
  for (int k = 0; k < num_frames; ++k) {
    const double t = k / clip.fps;
    const float phase = static_cast<float>(2.0 * M_PI * t / options.cycle_seconds);
    std::span<glm::quat> r = clip.rotations(k);

    r[hips] = rot_y(-5.0f * kDeg * std::sin(phase)) * rot_z(2.5f * kDeg * std::cos(2 * phase));
    r[spine] = rot_x(4.0f * kDeg);
    r[chest] = rot_y(9.0f * kDeg * std::sin(phase)) * rot_x(2.0f * kDeg);
    r[neck] = rot_y(-3.0f * kDeg * std::sin(phase)) * rot_x(-3.0f * kDeg);
    r[head] = rot_x(-2.0f * kDeg);

    for (int side = 0; side < 2; ++side) {
      const float sign = side == 0 ? 1.0f : -1.0f;
      const char* suffix = side == 0 ? "_L" : "_R";
      // Legs: the left leg leads at phase 0, the right half a cycle later.
      const LegAngles leg = leg_at(phase + (side == 0 ? 0.0f : static_cast<float>(M_PI)));
      r[s.find(std::string("UpperLeg") + suffix)] = rot_x(-leg.hip);
      r[s.find(std::string("LowerLeg") + suffix)] = rot_x(leg.knee);
      r[s.find(std::string("Foot") + suffix)] = rot_x(leg.ankle);
      r[s.find(std::string("Toes") + suffix)] = glm::quat(1, 0, 0, 0);
      // Arms hang 75 degrees down from the T-pose and swing against the leg of their side.
      const float swing = -18.0f * kDeg * std::sin(phase) * sign;
      r[s.find(std::string("Shoulder") + suffix)] = glm::quat(1, 0, 0, 0);
      r[s.find(std::string("UpperArm") + suffix)] = rot_x(-swing) * rot_z(-75.0f * kDeg * sign);
      const float elbow = 14.0f * kDeg + 12.0f * kDeg * std::max(0.0f, std::sin(swing * 3.0f));
      r[s.find(std::string("LowerArm") + suffix)] = rot_y(-elbow * sign);
      r[s.find(std::string("Hand") + suffix)] = rot_z(-8.0f * kDeg * sign);
    }

    // Root path, then the height that puts the lowest foot point on the floor.
    glm::vec3 root(0.02f * std::cos(phase), s.rest_offsets[hips].y,
                   static_cast<float>(options.speed_m_s * t));
    clip.root_translations[k] = root;
    forward_kinematics(clip, k, world, world_rot);
    float lowest = std::numeric_limits<float>::max();
    for (int f : feet) lowest = std::min(lowest, world[static_cast<size_t>(f)].y);
    root.y -= lowest;
    clip.root_translations[k] = root;
  }
  return clip;
}

}  // namespace styleerd::studio
