// The check every mirror test makes: how far a mirrored clip's joints are from the reflection
// of its source's partner joints.
#pragma once

#include <algorithm>
#include <vector>

#include "core/motion/clip.h"
#include "core/motion/forward_kinematics.h"

namespace styleerd::test {

// The largest distance (metres) over frames and joints between joint j of `mirrored` and
// joint partners[j] of `source` reflected through the plane normal to world axis `axis`.
inline float worst_mirror_error(const Clip& source, const Clip& mirrored,
                                const std::vector<int>& partners, int axis = 0) {
  const std::vector<glm::vec3> a = world_positions_all_frames(source);
  const std::vector<glm::vec3> b = world_positions_all_frames(mirrored);
  const int n = source.num_joints();
  const int frames = std::min(source.num_frames(), mirrored.num_frames());
  float worst = 0.0f;
  for (int f = 0; f < frames; ++f) {
    for (int j = 0; j < n; ++j) {
      glm::vec3 want = a[static_cast<size_t>(f) * n + partners[j]];
      want[axis] = -want[axis];
      worst = std::max(worst, glm::length(b[static_cast<size_t>(f) * n + j] - want));
    }
  }
  return worst;
}

}  // namespace styleerd::test
