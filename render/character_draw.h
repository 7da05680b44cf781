// CharacterDraw: what the renderer needs of one posed character. No GL.
#pragma once

#include <memory>
#include <span>

#include <glm/glm.hpp>

#include "core/motion/skinned_mesh.h"

namespace styleerd::render {

struct CharacterDraw {
  std::span<const glm::vec3> world_positions;  // metres, one per joint
  std::span<const int> parents;                // parents[j] < j, root -1, -2: not drawn
  glm::vec4 color{0.8f, 0.8f, 0.8f, 1.0f};     // linear RGB; alpha < 1 draws it as a ghost
  float bone_radius_m = 0.03f;
  // The character's skinned mesh, or null: drawn with `skinning` (one matrix per skin joint,
  // core/motion/skinned_mesh.h), its own colours and a rim light of `color`. The renderer
  // keeps a GPU copy while the mesh lives.
  std::shared_ptr<const SkinnedMesh> mesh;
  std::span<const glm::mat4> skinning;
  // Bones (capsules) are drawn when there is no mesh or this is set; over a mesh they show
  // through it.
  bool draw_bones = true;

  bool has_mesh() const {
    return mesh && !mesh->empty() && skinning.size() >= mesh->skin_joints.size();
  }
};

}  // namespace styleerd::render
