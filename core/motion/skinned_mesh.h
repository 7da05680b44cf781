// SkinnedMesh: a character's triangle mesh bound to its skeleton for linear blend skinning
// (glTF 2.0, section 3.7.3 "Skins"), as GltfReader::read_skinned_mesh gives it. No GL: the
// renderer (render/mesh_cache.h) uploads it, the editor poses it with skinning_matrices().
//
// Contract:
// - Lengths are metres, like the Skeleton it is bound to: positions and the translations of
//   the inverse bind matrices are the file's values times ClipSource::metres_per_unit.
// - A vertex's skinned position is sum_k weights[k] * S[joints[k]] * position with
//   S[i] = world(skin_joints[i]) * inverse_bind_matrices[i], world the joint's full world
//   matrix (parent * T * R * S). Four influences per vertex; weights sum to 1.
// - Every primitive is an indexed triangle list; normals are unit length (computed from the
//   triangles where the file has none); uvs is empty or one per vertex.
// - Colours are as stored (base colour factors in linear RGBA, texels as the file's sRGB
//   bytes); the renderer decides how to show them.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/type_precision.hpp>

#include "core/motion/clip.h"

namespace styleerd {

constexpr int kMaxSkinInfluences = 4;

struct MeshTexture {
  int width = 0, height = 0;
  std::vector<unsigned char> rgba;  // width * height * 4 bytes, rows top to bottom
  bool repeat = true;               // sampler wrap: repeat (else clamp to edge)
};

struct MeshMaterial {
  std::string name;
  glm::vec4 base_color{1.0f};   // linear RGBA factor
  int base_color_texture = -1;  // index into SkinnedMesh::textures, -1: none
  bool double_sided = false;
  float alpha_cutoff = -1.0f;  // alphaMode MASK: texels below are discarded; < 0: opaque
};

struct MeshPrimitive {
  std::vector<glm::vec3> positions;  // metres, bind space
  std::vector<glm::vec3> normals;    // unit, bind space
  std::vector<glm::vec2> uvs;        // empty, or one per vertex
  std::vector<glm::u16vec4> joints;  // indices into SkinnedMesh::skin_joints
  std::vector<glm::vec4> weights;    // each sums to 1
  std::vector<uint32_t> indices;     // triangles, 3 per face
  int material = -1;                 // index into SkinnedMesh::materials, -1: default grey

  size_t num_vertices() const { return positions.size(); }
  size_t num_triangles() const { return indices.size() / 3; }
};

struct SkinnedMesh {
  std::string name;
  // Skin joint i is skeleton joint skin_joints[i]; skeleton_joint_names[i] is that joint's
  // name, so a clip on another copy of the skeleton (the stylized result) can be checked.
  std::vector<int> skin_joints;
  std::vector<std::string> skin_joint_names;
  std::vector<glm::mat4> inverse_bind_matrices;  // metres
  std::vector<MeshPrimitive> primitives;
  std::vector<MeshMaterial> materials;
  std::vector<MeshTexture> textures;

  bool empty() const { return primitives.empty(); }
  size_t num_vertices() const;
  size_t num_triangles() const;
  // An empty string when every array agrees in size, every index is in range (joints against
  // skin_joints, skin joints against num_skeleton_joints, materials, textures) and every
  // weight row sums to 1 (1e-3); otherwise what is wrong.
  std::string validate(int num_skeleton_joints) const;
  // True when skin joint i of this mesh is joint skin_joints[i] of `skeleton` by name too.
  bool fits(const Skeleton& skeleton) const;
};

// Full world matrix of every joint at a frame (parent * T * R * S), metres; out has
// num_joints entries.
void joint_world_matrices(const Clip& clip, int frame, std::span<glm::mat4> out);
// The same for the rest pose.
void rest_world_matrices(const Skeleton& skeleton, std::span<glm::mat4> out);

// out[i] = model * joint_world[skin_joints[i]] * inverse_bind_matrices[i]; out has
// skin_joints.size() entries. `model` places the character (the reference's offset).
void skinning_matrices(const SkinnedMesh& mesh, std::span<const glm::mat4> joint_world,
                       const glm::mat4& model, std::span<glm::mat4> out);

// The CPU twin of shaders/skinned_mesh.vert: vertex v of a primitive, skinned.
glm::vec3 skin_position(const MeshPrimitive& primitive, size_t vertex,
                        std::span<const glm::mat4> skinning);

// Smooth normals from the triangles (area weighted); vertices in no triangle get +Y.
std::vector<glm::vec3> compute_normals(std::span<const glm::vec3> positions,
                                       std::span<const uint32_t> indices);

// Keeps the four largest influences of each vertex and scales them to sum 1; a vertex with no
// weight at all is bound to skin joint 0. `joints` / `weights` have `influences` entries per
// vertex (4 or 8, from JOINTS_0/1, WEIGHTS_0/1).
void normalize_influences(std::span<const uint16_t> joints, std::span<const float> weights,
                          int influences, std::vector<glm::u16vec4>& out_joints,
                          std::vector<glm::vec4>& out_weights);

}  // namespace styleerd
