// SkinnedMeshRenderer: draws SkinnedMesh characters with linear blend skinning on the GPU
// (shaders/skinned_mesh.vert: four influences, the skinning matrices in a texture buffer, so
// a rig of any size fits) and their base colour and base-colour texture
// (shaders/skinned_mesh.frag). Needs the GL context that init() ran in. Never calls ImGui.
//
// GPU copies are made the first time a mesh is drawn and kept while the mesh's shared_ptr
// lives (a weak_ptr tells); collect() frees those of meshes that are gone.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include <glm/glm.hpp>

#include "core/motion/result.h"
#include "core/motion/skinned_mesh.h"
#include "render/shader_program.h"

namespace styleerd::render {

struct MeshDrawParams {
  glm::mat4 view_projection{1.0f};
  glm::vec3 camera_pos{0.0f};
  glm::vec3 light_dir{0.0f, 1.0f, 0.0f};  // towards the light, unit
  glm::vec3 rim_color{1.0f};              // the viewport's colour, as a thin rim light
  float opacity = 1.0f;                   // < 1: a ghost (no depth writes: the caller's job)
  bool depth_only = false;                // write depth, no colour
};

class SkinnedMeshRenderer {
 public:
  SkinnedMeshRenderer() = default;
  ~SkinnedMeshRenderer();
  SkinnedMeshRenderer(const SkinnedMeshRenderer&) = delete;
  SkinnedMeshRenderer& operator=(const SkinnedMeshRenderer&) = delete;

  // Loads skinned_mesh.vert/.frag from shader_dir.
  Status init(const std::string& shader_dir);

  // Draws every primitive of the mesh with one skinning matrix per skin joint. Returns the
  // triangles drawn.
  long long draw(const std::shared_ptr<const SkinnedMesh>& mesh,
                 std::span<const glm::mat4> skinning, const MeshDrawParams& params);

  // Frees the GPU copies of meshes that no longer exist.
  void collect();
  size_t num_cached() const { return cache_.size(); }

 private:
  struct GpuPrimitive {
    unsigned vao = 0, vbo = 0, ibo = 0;
    int index_count = 0;
    int material = -1;
  };
  struct GpuMesh {
    std::weak_ptr<const SkinnedMesh> source;
    std::vector<GpuPrimitive> primitives;
    std::vector<unsigned> textures;
  };
  GpuMesh& upload(const std::shared_ptr<const SkinnedMesh>& mesh);
  static void release(GpuMesh& gpu);

  ShaderProgram program_;
  unsigned skinning_buffer_ = 0, skinning_texture_ = 0;
  std::unordered_map<const SkinnedMesh*, GpuMesh> cache_;
};

}  // namespace styleerd::render
