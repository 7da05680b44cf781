// Skeleton: joint names, parents and rest pose.
//
// Contract:
// - Joints are stored parents-before-children: parents[i] < i, and the root (joint 0) has
//   parent kNoParent. Exactly one root.
// - Lengths are metres throughout the project; readers and writers convert from and to the
//   file's unit (see ClipSource::metres_per_unit).
// - rest_offsets[i] is the joint's translation in its parent's frame at rest (BVH OFFSET,
//   glTF node translation); rest_rotations[i] its rest local rotation (identity for BVH, the
//   glTF node rotation); rest_scales[i] its rest scale (1 for BVH).
// - end_sites[i] holds the BVH `End Site` offset below joint i, when the file had one, so a
//   writer can put it back; it plays no part in kinematics.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace styleerd {

constexpr int kNoParent = -1;

struct Skeleton {
  std::vector<std::string> names;
  std::vector<int> parents;
  std::vector<glm::vec3> rest_offsets;              // metres, parent frame
  std::vector<glm::quat> rest_rotations;            // unit quaternions
  std::vector<glm::vec3> rest_scales;               // 1 unless the source says otherwise
  std::vector<std::optional<glm::vec3>> end_sites;  // metres, joint frame

  int num_joints() const { return static_cast<int>(names.size()); }

  // Appends a joint and returns its index. The parent must already exist (or be kNoParent
  // for the first joint).
  int add_joint(std::string name, int parent, glm::vec3 rest_offset_m,
                glm::quat rest_rotation = glm::quat(1, 0, 0, 0),
                glm::vec3 rest_scale = glm::vec3(1));

  // Index of the joint with exactly this name, or -1.
  int find(std::string_view name) const;

  // Direct children of a joint, in index order.
  std::vector<int> children(int joint) const;

  // An empty string when the arrays agree in size and the order is parents-before-children,
  // otherwise what is wrong.
  std::string validate() const;
};

}  // namespace styleerd
