// SceneRenderer: draws characters (their skinned mesh, and/or a shaded capsule per bone and a
// sphere per joint) on a ground grid with soft contact shadows, into a rectangle of the
// current framebuffer. OpenGL 3.3 core; every call needs the context that init() ran in.
// Never calls ImGui.
//
// Bones drawn with a mesh show through it: they are drawn first and mark the stencil, and the
// mesh leaves those pixels alone, so the depth buffer still holds the nearest surface drawn.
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
#include "render/skinned_mesh_renderer.h"

namespace styleerd::render {

struct ViewportDraw {
  // Rectangle in framebuffer pixels, origin bottom-left (glViewport convention).
  int x_px = 0, y_px = 0, width_px = 1, height_px = 1;
  OrbitCamera camera;
  glm::vec3 ground_centre{0.0f};  // the grid is centred here (y ignored)
  float ground_half_size_m = 8.0f;
  float grid_spacing_m = 1.0f;  // between major grid lines (see grid_spacing_for)
  glm::vec4 background{0.16f, 0.17f, 0.19f, 1.0f};
  std::vector<CharacterDraw> characters;  // opaque ones are drawn before ghosts
};

// Ground size and grid spacing for a character of this size (its largest extent, metres):
// 1 m lines for people, 10 m for a 55 m creature, 0.1 m for a doll; the floor reaches at
// least 8 m and five sizes out.
float grid_spacing_for(float size_m);
float ground_half_size_for(float size_m);

class SceneRenderer {
 public:
  SceneRenderer() = default;
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  // Loads bones.vert/.frag, ground.vert/.frag, shadow.vert and skinned_mesh.vert/.frag from
  // shader_dir and builds the meshes.
  Status init(const std::string& shader_dir);
  bool ready() const { return vao_sphere_ != 0; }

  // Clears the rectangle and draws the ground and the characters into it.
  void draw(const ViewportDraw& viewport);

  // Triangles drawn by the draw() calls since reset_stats(), for the frame-rate report, and of
  // them the skinned meshes'.
  long long triangles_drawn() const { return triangles_; }
  long long mesh_triangles_drawn() const { return mesh_triangles_; }
  void reset_stats() { triangles_ = mesh_triangles_ = 0; }
  // Frees the GPU copies of meshes no longer alive (once a frame is enough).
  void collect_meshes() { meshes_.collect(); }

  // Time spent in each part of draw() while profiling is on: every part ends with glFinish(),
  // so that on software GL (where the CPU does the drawing) the wall time is the part's cost.
  // Profiling slows drawing down; measure the frame rate with it off.
  struct PartTimes {
    double floor_ms = 0, shadows_ms = 0, meshes_ms = 0, bones_ms = 0;
  };
  void set_profiling(bool on) { profiling_ = on; }
  const PartTimes& part_times() const { return part_times_; }
  void reset_part_times() { part_times_ = {}; }

 private:
  struct Instance {
    glm::vec3 start;
    glm::vec3 end;
    float radius;
    glm::vec4 color;
  };
  void append_character(const CharacterDraw& character);
  void draw_instances(const OrbitCamera& camera, const glm::mat4& view_projection);
  void draw_mesh(const CharacterDraw& character, const OrbitCamera& camera,
                 const glm::mat4& view_projection);

  ShaderProgram bones_;
  ShaderProgram ground_;
  ShaderProgram shadow_;  // shadow.vert + ground.frag
  unsigned vao_sphere_ = 0, vbo_sphere_ = 0, ibo_sphere_ = 0, vbo_instances_ = 0;
  unsigned vao_ground_ = 0, vbo_ground_ = 0;
  unsigned vao_shadows_ = 0, vbo_shadows_ = 0;
  int sphere_index_count_ = 0;
  std::vector<Instance> instances_;
  ContactShadows shadows_;
  SkinnedMeshRenderer meshes_;
  long long triangles_ = 0, mesh_triangles_ = 0;
  bool profiling_ = false;
  PartTimes part_times_;
};

}  // namespace styleerd::render
