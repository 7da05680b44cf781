#include "core/motion/skinned_mesh.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

namespace styleerd {

namespace {

glm::mat4 trs_matrix(glm::vec3 translation, glm::quat rotation, glm::vec3 scale) {
  glm::mat4 m = glm::mat4_cast(glm::normalize(rotation));
  m[0] *= scale.x;
  m[1] *= scale.y;
  m[2] *= scale.z;
  m[3] = glm::vec4(translation, 1.0f);
  return m;
}

}  // namespace

size_t SkinnedMesh::num_vertices() const {
  size_t n = 0;
  for (const MeshPrimitive& p : primitives) n += p.num_vertices();
  return n;
}

size_t SkinnedMesh::num_triangles() const {
  size_t n = 0;
  for (const MeshPrimitive& p : primitives) n += p.num_triangles();
  return n;
}

std::string SkinnedMesh::validate(int num_skeleton_joints) const {
  if (skin_joints.empty()) return "the skin has no joints";
  if (inverse_bind_matrices.size() != skin_joints.size() ||
      skin_joint_names.size() != skin_joints.size()) {
    return "the skin has " + std::to_string(skin_joints.size()) + " joints but " +
           std::to_string(inverse_bind_matrices.size()) + " inverse bind matrices and " +
           std::to_string(skin_joint_names.size()) + " names";
  }
  for (int j : skin_joints) {
    if (j < 0 || j >= num_skeleton_joints) {
      return "skin joint " + std::to_string(j) + " is not a joint of the skeleton (" +
             std::to_string(num_skeleton_joints) + " joints)";
    }
  }
  for (size_t t = 0; t < textures.size(); ++t) {
    const MeshTexture& tex = textures[t];
    if (tex.width <= 0 || tex.height <= 0 ||
        tex.rgba.size() != static_cast<size_t>(tex.width) * tex.height * 4) {
      return "texture " + std::to_string(t) + " has no valid pixels";
    }
  }
  for (size_t m = 0; m < materials.size(); ++m) {
    const int t = materials[m].base_color_texture;
    if (t >= static_cast<int>(textures.size()) || t < -1) {
      return "material " + std::to_string(m) + " uses texture " + std::to_string(t) +
             ", which does not exist";
    }
  }
  for (size_t i = 0; i < primitives.size(); ++i) {
    const MeshPrimitive& p = primitives[i];
    const std::string where = "primitive " + std::to_string(i) + ": ";
    const size_t n = p.positions.size();
    if (p.normals.size() != n || p.joints.size() != n || p.weights.size() != n ||
        (!p.uvs.empty() && p.uvs.size() != n)) {
      return where + "the vertex arrays differ in length";
    }
    if (p.indices.empty() || p.indices.size() % 3 != 0) {
      return where + std::to_string(p.indices.size()) + " indices do not make triangles";
    }
    for (uint32_t index : p.indices) {
      if (index >= n) {
        return where + "index " + std::to_string(index) + " is out of range (" + std::to_string(n) +
               " vertices)";
      }
    }
    if (p.material < -1 || p.material >= static_cast<int>(materials.size())) {
      return where + "material " + std::to_string(p.material) + " does not exist";
    }
    for (size_t v = 0; v < n; ++v) {
      for (int k = 0; k < kMaxSkinInfluences; ++k) {
        if (p.weights[v][k] > 0.0f && p.joints[v][k] >= skin_joints.size()) {
          return where + "vertex " + std::to_string(v) + " uses skin joint " +
                 std::to_string(p.joints[v][k]) + " of " + std::to_string(skin_joints.size());
        }
      }
      const glm::vec4 w = p.weights[v];
      if (std::abs(w.x + w.y + w.z + w.w - 1.0f) > 1e-3f) {
        return where + "the weights of vertex " + std::to_string(v) + " do not sum to 1";
      }
    }
  }
  return {};
}

bool SkinnedMesh::fits(const Skeleton& skeleton) const {
  if (skin_joints.size() != skin_joint_names.size()) return false;
  for (size_t i = 0; i < skin_joints.size(); ++i) {
    const int j = skin_joints[i];
    if (j < 0 || j >= skeleton.num_joints() ||
        skeleton.names[static_cast<size_t>(j)] != skin_joint_names[i]) {
      return false;
    }
  }
  return true;
}

void joint_world_matrices(const Clip& clip, int frame, std::span<glm::mat4> out) {
  const int n = clip.num_joints();
  assert(static_cast<int>(out.size()) >= n);
  assert(frame >= 0 && frame < clip.num_frames());
  const std::span<const glm::quat> rotations = clip.rotations(frame);
  for (int j = 0; j < n; ++j) {
    const glm::mat4 local =
        trs_matrix(clip.translation(frame, j), rotations[j], clip.scale(frame, j));
    const int parent = clip.skeleton.parents[j];
    out[j] = parent == kNoParent ? local : out[parent] * local;
  }
}

void rest_world_matrices(const Skeleton& skeleton, std::span<glm::mat4> out) {
  const int n = skeleton.num_joints();
  assert(static_cast<int>(out.size()) >= n);
  for (int j = 0; j < n; ++j) {
    const glm::mat4 local =
        trs_matrix(skeleton.rest_offsets[j], skeleton.rest_rotations[j], skeleton.rest_scales[j]);
    const int parent = skeleton.parents[j];
    out[j] = parent == kNoParent ? local : out[parent] * local;
  }
}

void skinning_matrices(const SkinnedMesh& mesh, std::span<const glm::mat4> joint_world,
                       const glm::mat4& model, std::span<glm::mat4> out) {
  assert(out.size() >= mesh.skin_joints.size());
  for (size_t i = 0; i < mesh.skin_joints.size(); ++i) {
    out[i] = model * joint_world[static_cast<size_t>(mesh.skin_joints[i])] *
             mesh.inverse_bind_matrices[i];
  }
}

glm::vec3 skin_position(const MeshPrimitive& primitive, size_t vertex,
                        std::span<const glm::mat4> skinning) {
  const glm::vec4 p(primitive.positions[vertex], 1.0f);
  glm::vec4 sum(0.0f);
  for (int k = 0; k < kMaxSkinInfluences; ++k) {
    const float w = primitive.weights[vertex][k];
    if (w != 0.0f) sum += w * (skinning[primitive.joints[vertex][k]] * p);
  }
  return glm::vec3(sum);
}

std::vector<glm::vec3> compute_normals(std::span<const glm::vec3> positions,
                                       std::span<const uint32_t> indices) {
  std::vector<glm::vec3> normals(positions.size(), glm::vec3(0.0f));
  for (size_t i = 0; i + 2 < indices.size(); i += 3) {
    const uint32_t a = indices[i], b = indices[i + 1], c = indices[i + 2];
    if (a >= positions.size() || b >= positions.size() || c >= positions.size()) continue;
    // The cross product's length is twice the area: larger faces count more.
    const glm::vec3 n = glm::cross(positions[b] - positions[a], positions[c] - positions[a]);
    normals[a] += n;
    normals[b] += n;
    normals[c] += n;
  }
  for (glm::vec3& n : normals) {
    const float length = glm::length(n);
    n = length > 1e-20f ? n / length : glm::vec3(0.0f, 1.0f, 0.0f);
  }
  return normals;
}

void normalize_influences(std::span<const uint16_t> joints, std::span<const float> weights,
                          int influences, std::vector<glm::u16vec4>& out_joints,
                          std::vector<glm::vec4>& out_weights) {
  assert(influences >= kMaxSkinInfluences && joints.size() == weights.size());
  const size_t n = weights.size() / static_cast<size_t>(influences);
  out_joints.resize(n);
  out_weights.resize(n);
  std::array<int, 16> order{};
  for (size_t v = 0; v < n; ++v) {
    const size_t base = v * static_cast<size_t>(influences);
    const int count = std::min(influences, static_cast<int>(order.size()));
    for (int k = 0; k < count; ++k) order[static_cast<size_t>(k)] = k;
    std::stable_sort(order.begin(), order.begin() + count, [&](int a, int b) {
      return weights[base + static_cast<size_t>(a)] > weights[base + static_cast<size_t>(b)];
    });
    glm::u16vec4 j(0);
    glm::vec4 w(0.0f);
    for (int k = 0; k < kMaxSkinInfluences; ++k) {
      const size_t i = base + static_cast<size_t>(order[static_cast<size_t>(k)]);
      const float value = std::isfinite(weights[i]) ? std::max(weights[i], 0.0f) : 0.0f;
      j[k] = value > 0.0f ? joints[i] : 0;
      w[k] = value;
    }
    const float sum = w.x + w.y + w.z + w.w;
    if (sum > 1e-8f) {
      w /= sum;
    } else {
      j = glm::u16vec4(0);
      w = glm::vec4(1.0f, 0.0f, 0.0f, 0.0f);
    }
    out_joints[v] = j;
    out_weights[v] = w;
  }
}

}  // namespace styleerd
