// SceneRenderer: draws characters (a shaded capsule per bone, a sphere per joint) on a ground
// grid with soft contact shadows, into a rectangle of the current framebuffer. OpenGL 3.3
// core; every call needs the context that init() ran in. Never calls ImGui.
//
// Per-frame draws allocate nothing once the buffers have grown to the largest scene seen.
#pragma once

#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "core/motion/result.h"
#include "render/character_draw.h"
#include "render/contact_shadows.h"
#include "render/orbit_camera.h"
#include "render/shader_program.h"

namespace styleerd::render {

struct ViewportDraw {
  // Rectangle in framebuffer pixels, origin bottom-left (glViewport convention).
  int x_px = 0, y_px = 0, width_px = 1, height_px = 1;
  OrbitCamera camera;
  glm::vec3 ground_centre{0.0f};  // the grid is centred here (y ignored)
  float ground_half_size_m = 8.0f;
  glm::vec4 background{0.16f, 0.17f, 0.19f, 1.0f};
  std::vector<CharacterDraw> characters;  // opaque ones are drawn before ghosts
};

class SceneRenderer {
 public:
  SceneRenderer() = default;
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  // Loads bones.vert/.frag, ground.vert/.frag and shadow.vert from shader_dir and builds the
  // meshes.
  Status init(const std::string& shader_dir);
  bool ready() const { return vao_sphere_ != 0; }

  // Clears the rectangle and draws the ground and the characters into it.
  void draw(const ViewportDraw& viewport);

  // Triangles drawn by the last draw() calls since reset_stats(), for the frame-rate report.
  long long triangles_drawn() const { return triangles_; }
  void reset_stats() { triangles_ = 0; }

 private:
  struct Instance {
    glm::vec3 start;
    glm::vec3 end;
    float radius;
    glm::vec4 color;
  };
  void append_character(const CharacterDraw& character);
  void draw_instances(const OrbitCamera& camera, const glm::mat4& view_projection);

  ShaderProgram bones_;
  ShaderProgram ground_;
  ShaderProgram shadow_;  // shadow.vert + ground.frag
  unsigned vao_sphere_ = 0, vbo_sphere_ = 0, ibo_sphere_ = 0, vbo_instances_ = 0;
  unsigned vao_ground_ = 0, vbo_ground_ = 0;
  unsigned vao_shadows_ = 0, vbo_shadows_ = 0;
  int sphere_index_count_ = 0;
  std::vector<Instance> instances_;
  ContactShadows shadows_;
  long long triangles_ = 0;
};

}  // namespace styleerd::render
