// How far a clip's bones turned about themselves against another clip's on the same skeleton:
// the measure of a retarget that wrings a skinned limb (a bone turned about its own axis moves
// no joint, so joint distances do not see it; a mesh does). For the tests and
// tests/tools/bone_twist.
#pragma once

#include <cmath>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "core/motion/clip.h"
#include "core/motion/forward_kinematics.h"

namespace styleerd::test {

// For every joint but the root with a child at a distance (its bone), the mean over frames of
// the absolute turn about that bone of `output`'s world rotation relative to `input`'s, in
// degrees, then the mean over those joints. -1 when the clips are not on one skeleton with one
// frame count, or have no bone.
inline double mean_bone_twist_deg(const Clip& input, const Clip& output) {
  const int n = input.num_joints();
  if (output.num_joints() != n || output.skeleton.names != input.skeleton.names ||
      output.num_frames() != input.num_frames() || input.num_frames() == 0) {
    return -1.0;
  }
  std::vector<int> child(n, -1);
  for (int j = n - 1; j > 0; --j) {
    const int p = input.skeleton.parents[j];
    if (p > 0 && glm::length(input.skeleton.rest_offsets[j]) > 1e-4f) child[p] = j;
  }
  std::vector<glm::vec3> pi(n), po(n);
  std::vector<glm::quat> ri(n), ro(n);
  std::vector<double> total(n, 0.0);
  for (int f = 0; f < input.num_frames(); ++f) {
    forward_kinematics(input, f, pi, ri);
    forward_kinematics(output, f, po, ro);
    for (int j = 1; j < n; ++j) {
      if (child[j] < 0) continue;
      const glm::quat d = glm::conjugate(ri[j]) * ro[j];  // in the joint's own frame
      const glm::vec3 axis = glm::normalize(input.skeleton.rest_offsets[child[j]]);
      const float turn = 2.0f * std::atan2(glm::dot(glm::vec3(d.x, d.y, d.z), axis), d.w);
      total[j] += std::abs(std::remainder(turn, 6.2831853f));
    }
  }
  double sum = 0.0;
  int bones = 0;
  for (int j = 1; j < n; ++j) {
    if (child[j] < 0) continue;
    sum += glm::degrees(total[j] / input.num_frames());
    ++bones;
  }
  return bones > 0 ? sum / bones : -1.0;
}

}  // namespace styleerd::test
