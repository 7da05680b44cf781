// CharacterDraw: what the renderer needs of one posed character. No GL.
#pragma once

#include <span>

#include <glm/glm.hpp>

namespace styleerd::render {

struct CharacterDraw {
  std::span<const glm::vec3> world_positions;  // metres, one per joint
  std::span<const int> parents;                // parents[j] < j, root -1, -2: not drawn
  glm::vec4 color{0.8f, 0.8f, 0.8f, 1.0f};     // linear RGB; alpha < 1 draws it as a ghost
  float bone_radius_m = 0.03f;
};

}  // namespace styleerd::render
