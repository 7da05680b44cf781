#include "core/motion/skeleton.h"

#include <cassert>

#include "core/motion/printable_text.h"

namespace styleerd {

int Skeleton::add_joint(std::string name, int parent, glm::vec3 rest_offset_m,
                        glm::quat rest_rotation, glm::vec3 rest_scale) {
  assert(parent < num_joints());
  assert((parent == kNoParent) == names.empty());
  names.push_back(std::move(name));
  parents.push_back(parent);
  rest_offsets.push_back(rest_offset_m);
  rest_rotations.push_back(rest_rotation);
  rest_scales.push_back(rest_scale);
  end_sites.emplace_back();
  return num_joints() - 1;
}

int Skeleton::find(std::string_view name) const {
  for (int i = 0; i < num_joints(); ++i) {
    if (names[i] == name) return i;
  }
  return -1;
}

std::vector<int> Skeleton::children(int joint) const {
  std::vector<int> result;
  for (int i = joint + 1; i < num_joints(); ++i) {
    if (parents[i] == joint) result.push_back(i);
  }
  return result;
}

std::string Skeleton::validate() const {
  const size_t n = names.size();
  if (n == 0) return "skeleton has no joints";
  if (parents.size() != n || rest_offsets.size() != n || rest_rotations.size() != n ||
      rest_scales.size() != n || end_sites.size() != n) {
    return "skeleton arrays differ in size";
  }
  if (parents[0] != kNoParent) return "joint 0 must be the root";
  for (size_t i = 1; i < n; ++i) {
    if (parents[i] < 0 || parents[i] >= static_cast<int>(i)) {
      return "joint '" + printable_text(names[i]) + "' is not stored after its parent";
    }
  }
  return {};
}

}  // namespace styleerd
