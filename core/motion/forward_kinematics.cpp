#include "core/motion/forward_kinematics.h"

#include <algorithm>
#include <cassert>

namespace styleerd {

namespace {

// Scales are tracked per joint so that a parent's scale stretches its children's offsets.
void accumulate(const Skeleton& skeleton, int joint, glm::vec3 translation, glm::quat rotation,
                glm::vec3 scale, std::span<glm::vec3> positions, std::span<glm::quat> rotations,
                std::span<glm::vec3> scales) {
  const int parent = skeleton.parents[joint];
  if (parent == kNoParent) {
    positions[joint] = translation;
    rotations[joint] = rotation;
    scales[joint] = scale;
    return;
  }
  positions[joint] = positions[parent] + rotations[parent] * (scales[parent] * translation);
  rotations[joint] = glm::normalize(rotations[parent] * rotation);
  scales[joint] = scales[parent] * scale;
}

}  // namespace

void forward_kinematics(const Clip& clip, int frame, std::span<glm::vec3> world_positions,
                        std::span<glm::quat> world_rotations) {
  const int n = clip.num_joints();
  assert(static_cast<int>(world_positions.size()) >= n);
  assert(static_cast<int>(world_rotations.size()) >= n);
  assert(frame >= 0 && frame < clip.num_frames());
  const Skeleton& skeleton = clip.skeleton;
  const std::span<const glm::quat> local = clip.rotations(frame);
  const size_t first = static_cast<size_t>(frame) * static_cast<size_t>(n);
  const glm::vec3* offsets = clip.local_translations.empty()
                                 ? skeleton.rest_offsets.data()
                                 : clip.local_translations.data() + first;
  const glm::vec3* scale =
      clip.local_scales.empty() ? skeleton.rest_scales.data() : clip.local_scales.data() + first;
  const bool unit_scales =
      std::all_of(scale, scale + n, [](const glm::vec3& v) { return v == glm::vec3(1.0f); });
  if (unit_scales) {
    // The common case (every BVH, most glTF): no scale to carry, the same arithmetic as
    // accumulate's with scales of 1, and no buffer for them. Called for every frame of every
    // pass over a clip, so it allocates nothing.
    for (int j = 0; j < n; ++j) {
      const int parent = skeleton.parents[j];
      const glm::vec3 translation = j == 0 ? clip.root_translations[frame] : offsets[j];
      if (parent == kNoParent) {
        world_positions[j] = translation;
        world_rotations[j] = local[j];
        continue;
      }
      world_positions[j] = world_positions[parent] + world_rotations[parent] * translation;
      world_rotations[j] = glm::normalize(world_rotations[parent] * local[j]);
    }
    return;
  }
  thread_local std::vector<glm::vec3> scales;
  scales.resize(static_cast<size_t>(n));
  for (int j = 0; j < n; ++j) {
    accumulate(skeleton, j, j == 0 ? clip.root_translations[frame] : offsets[j], local[j], scale[j],
               world_positions, world_rotations, scales);
  }
}

void rest_pose_kinematics(const Skeleton& skeleton, std::span<glm::vec3> world_positions,
                          std::span<glm::quat> world_rotations) {
  const int n = skeleton.num_joints();
  std::vector<glm::vec3> scales(n);
  for (int j = 0; j < n; ++j) {
    accumulate(skeleton, j, skeleton.rest_offsets[j], skeleton.rest_rotations[j],
               skeleton.rest_scales[j], world_positions, world_rotations, scales);
  }
}

std::vector<glm::vec3> world_positions_all_frames(const Clip& clip) {
  const int n = clip.num_joints();
  std::vector<glm::vec3> result(static_cast<size_t>(n) * clip.num_frames());
  std::vector<glm::quat> rotations(n);
  for (int f = 0; f < clip.num_frames(); ++f) {
    forward_kinematics(clip, f, std::span(result).subspan(static_cast<size_t>(f) * n, n),
                       rotations);
  }
  return result;
}

float rest_height_m(const Skeleton& skeleton, glm::vec3 up) {
  const int n = skeleton.num_joints();
  if (n == 0) return 0.0f;
  std::vector<glm::vec3> positions(n);
  std::vector<glm::quat> rotations(n);
  rest_pose_kinematics(skeleton, positions, rotations);
  float lo = glm::dot(positions[0], up), hi = lo;
  for (const glm::vec3& p : positions) {
    lo = std::min(lo, glm::dot(p, up));
    hi = std::max(hi, glm::dot(p, up));
  }
  return hi - lo;
}

}  // namespace styleerd
