// The round-trip property (issue 16, item 7): a clip a reader accepted, written by our writer
// and read back, is the same clip within tolerance. Shared by the fuzz targets
// (tests/fuzz/fuzz_bvh.cpp, fuzz_gltf.cpp) and the Catch test over the seed corpus
// (tests/core/io/round_trip_tests.cpp), so it uses neither Catch nor libFuzzer.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/motion/clip.h"
#include "core/motion/forward_kinematics.h"
#include "core/motion/printable_text.h"

namespace styleerd::test {

// What "the same clip" allows, relative to the clip's own size: a writer stores numbers
// rounded (BVH: six decimals of the file unit and of a degree; glTF: float), and a long
// chain of float transforms adds rounding of its own.
struct RoundTripTolerance {
  double absolute_units = 1e-3;  // of the file unit (BvhWriter's contract)
  double relative = 1e-4;        // of the largest world coordinate of the clip
  double rotation = 1e-4;        // |q1 - q2| (about half the angle in radians)
};

// An empty string when `after` (written and read back) is the same clip as `before`:
// the same joint names and parents, frame count and rate, world positions of every joint at
// every frame within tolerance, and local rotations within tolerance (a leaf joint's rotation
// moves no position). Otherwise the first difference, in words.
inline std::string round_trip_difference(const Clip& before, const Clip& after,
                                         const RoundTripTolerance& tolerance = {}) {
  if (before.num_joints() != after.num_joints()) {
    return std::to_string(before.num_joints()) + " joints became " +
           std::to_string(after.num_joints());
  }
  if (before.num_frames() != after.num_frames()) {
    return std::to_string(before.num_frames()) + " frames became " +
           std::to_string(after.num_frames());
  }
  const int n = before.num_joints();
  for (int j = 0; j < n; ++j) {
    if (before.skeleton.names[j] != after.skeleton.names[j]) {
      return "joint " + std::to_string(j) + " '" + printable_text(before.skeleton.names[j]) +
             "' became '" + printable_text(after.skeleton.names[j]) + "'";
    }
    if (before.skeleton.parents[j] != after.skeleton.parents[j]) {
      return "joint " + std::to_string(j) + " has parent " +
             std::to_string(after.skeleton.parents[j]) + " instead of " +
             std::to_string(before.skeleton.parents[j]);
    }
  }
  if (!(std::abs(before.fps - after.fps) <= 1e-6 * before.fps)) {
    return "the rate " + std::to_string(before.fps) + " fps became " + std::to_string(after.fps);
  }
  const std::vector<glm::vec3> pa = world_positions_all_frames(before);
  const std::vector<glm::vec3> pb = world_positions_all_frames(after);
  double extent = 0.0;
  for (const glm::vec3& p : pa) {
    for (int a = 0; a < 3; ++a) extent = std::max(extent, std::abs(static_cast<double>(p[a])));
  }
  const double unit_m = before.source.metres_per_unit > 0.0f ? before.source.metres_per_unit : 1.0;
  const double allowed = tolerance.absolute_units * unit_m + tolerance.relative * extent;
  for (size_t i = 0; i < pa.size(); ++i) {
    const double distance = glm::length(glm::dvec3(pa[i]) - glm::dvec3(pb[i]));
    // Equal values pass even where they are not finite (the same inf on both sides).
    if (pa[i] == pb[i]) continue;
    if (!(distance <= allowed)) {
      return "joint " + std::to_string(i % n) + " at frame " + std::to_string(i / n) +
             " moved by " + std::to_string(distance) + " m (" + std::to_string(allowed) +
             " m allowed)";
    }
  }
  for (size_t i = 0; i < before.local_rotations.size(); ++i) {
    const glm::dquat a(before.local_rotations[i]);
    glm::dquat b(after.local_rotations[i]);
    if (glm::dot(a, b) < 0.0) b = -b;
    const glm::dquat d = a - b;
    const double difference = std::sqrt(d.w * d.w + d.x * d.x + d.y * d.y + d.z * d.z);
    if (!(difference <= tolerance.rotation)) {
      return "the rotation of joint " + std::to_string(i % n) + " at frame " +
             std::to_string(i / n) + " changed by " + std::to_string(difference);
    }
  }
  return "";
}

}  // namespace styleerd::test
