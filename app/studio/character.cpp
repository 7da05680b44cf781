#include "app/studio/character.h"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "core/io/gltf/gltf_reader.h"
#include "core/motion/forward_kinematics.h"
#include "core/motion/retarget.h"

namespace styleerd::studio {

int Character::frame_at(double time_seconds, bool wrap) const {
  const int n = num_frames();
  if (n <= 0) return 0;
  int k = static_cast<int>(std::floor(time_seconds * clip.fps + 1e-6));
  if (wrap) {
    k %= n;
    if (k < 0) k += n;
  }
  return std::clamp(k, 0, n - 1);
}

std::span<const glm::vec3> Character::positions(int frame) const {
  const size_t j = static_cast<size_t>(clip.num_joints());
  if (empty() || world.size() < j) return {};
  frame = std::clamp(frame, 0, num_frames() - 1);
  return {world.data() + static_cast<size_t>(frame) * j, j};
}

glm::vec3 Character::root_position(int frame) const {
  std::span<const glm::vec3> p = positions(frame);
  return p.empty() ? offset_m : p[static_cast<size_t>(display_root)] + offset_m;
}

void Character::frame_bounds(int frame, glm::vec3& lo, glm::vec3& hi) const {
  std::span<const glm::vec3> p = positions(frame);
  lo = glm::vec3(-0.5f, 0.0f, -0.5f);
  hi = glm::vec3(0.5f, 1.8f, 0.5f);
  if (p.empty()) return;
  lo = hi = p[static_cast<size_t>(display_root)];
  for (size_t j = 0; j < p.size(); ++j) {
    if (parents[j] == kHiddenJoint) continue;
    lo = glm::min(lo, p[j]);
    hi = glm::max(hi, p[j]);
  }
  lo += offset_m;
  hi += offset_m;
}

Character make_character(Clip clip, std::string path) {
  Character c;
  c.world = world_positions_all_frames(clip);
  c.upright = upright_rotation(clip);
  if (c.upright != glm::quat(1.0f, 0.0f, 0.0f, 0.0f)) {
    for (glm::vec3& p : c.world) p = c.upright * p;
  }
  c.parents = clip.skeleton.parents;
  const int n = clip.num_joints();
  for (int j = 0; j < n; ++j) {
    if (clip.skeleton.children(j).size() >= 2) {
      c.display_root = j;
      break;
    }
  }
  for (int j = c.display_root; j >= 0 && j < n;) {
    const int parent = c.parents[static_cast<size_t>(j)];
    if (j != c.display_root) c.parents[static_cast<size_t>(j)] = kHiddenJoint;
    j = parent;
  }
  if (n > 0) c.parents[static_cast<size_t>(c.display_root)] = kNoParent;
  // Size from the first frame's largest extent: rest poses may lie on their side.
  float height = 1.7f;
  const size_t j = static_cast<size_t>(clip.num_joints());
  if (clip.num_frames() > 0 && j > 0) {
    const size_t root = static_cast<size_t>(c.display_root);
    glm::vec3 lo = c.world[root], hi = c.world[root];
    for (size_t i = 0; i < j; ++i) {
      if (c.parents[i] == kHiddenJoint) continue;
      lo = glm::min(lo, c.world[i]);
      hi = glm::max(hi, c.world[i]);
    }
    const glm::vec3 extent = hi - lo;
    height = std::max({extent.x, extent.y, extent.z});
  }
  // Thin enough to read the pose, thick enough to see at a distance.
  c.size_m = height > 1e-3f ? height : 1.7f;
  c.bone_radius_m = std::clamp(0.02f * (height > 0.1f ? height : 1.7f), 0.005f, 20.0f);
  c.clip = std::move(clip);
  c.path = std::move(path);
  return c;
}

void load_character_mesh(Character& c) {
  c.mesh.reset();
  c.mesh_problem.clear();
  if (c.clip.source.format != SourceFormat::kGltf) return;
  Result<SkinnedMesh> mesh = GltfReader::read_skinned_mesh(c.clip);
  if (!mesh) {
    c.mesh_problem = mesh.error();
    return;
  }
  if (mesh->empty()) return;
  c.mesh = std::make_shared<const SkinnedMesh>(std::move(mesh).value());
}

bool pose_character_mesh(const Character& c, const SkinnedMesh& mesh, int frame, glm::vec3 offset,
                         std::vector<glm::mat4>& joint_world, std::vector<glm::mat4>& skinning) {
  if (c.empty() || mesh.empty() || !mesh.fits(c.clip.skeleton)) return false;
  joint_world.resize(static_cast<size_t>(c.clip.num_joints()));
  skinning.resize(mesh.skin_joints.size());
  joint_world_matrices(c.clip, std::clamp(frame, 0, c.num_frames() - 1), joint_world);
  skinning_matrices(
      mesh, joint_world,
      glm::translate(glm::mat4(1.0f), c.offset_m + offset) * glm::mat4_cast(c.upright), skinning);
  return true;
}

}  // namespace styleerd::studio
