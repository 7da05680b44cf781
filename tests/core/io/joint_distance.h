// Test helpers shared by the reader/writer round-trip tests and the stylize tests.
#pragma once

#include <algorithm>
#include <vector>

#include <catch2/catch.hpp>

#include "core/motion/clip.h"
#include "core/motion/forward_kinematics.h"

namespace styleerd::test {

// The largest distance between the world positions of same-named joints of two clips, in
// file units of a's source.
inline float max_joint_distance_units(const Clip& a, const Clip& b) {
  REQUIRE(a.num_frames() == b.num_frames());
  REQUIRE(a.num_joints() == b.num_joints());
  const std::vector<glm::vec3> pa = world_positions_all_frames(a);
  const std::vector<glm::vec3> pb = world_positions_all_frames(b);
  const int n = a.num_joints();
  std::vector<int> b_index(n);
  for (int j = 0; j < n; ++j) {
    b_index[j] = b.skeleton.find(a.skeleton.names[j]);
    REQUIRE(b_index[j] >= 0);
  }
  float worst = 0.0f;
  for (int f = 0; f < a.num_frames(); ++f) {
    for (int j = 0; j < n; ++j) {
      worst = std::max(worst, glm::length(pa[static_cast<size_t>(f) * n + j] -
                                          pb[static_cast<size_t>(f) * n + b_index[j]]));
    }
  }
  return worst / a.source.metres_per_unit;
}

// The largest distance between the world positions of joint j of two clips on the same
// skeleton (joints in the same order), in metres.
inline float max_joint_distance_m(const Clip& a, const Clip& b) {
  REQUIRE(a.num_frames() == b.num_frames());
  const std::vector<glm::vec3> pa = world_positions_all_frames(a);
  const std::vector<glm::vec3> pb = world_positions_all_frames(b);
  REQUIRE(pa.size() == pb.size());
  float worst = 0.0f;
  for (size_t i = 0; i < pa.size(); ++i) worst = std::max(worst, glm::length(pa[i] - pb[i]));
  return worst;
}

}  // namespace styleerd::test
