// GltfReader::read_skinned_mesh: the skinned mesh of a clip read from glTF, taken from the
// document the clip carries (ClipSource::gltf_document) into a SkinnedMesh
// (core/motion/skinned_mesh.h), so the editor can draw the character's own mesh.
#include <stb/stb_image.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>

#include <glm/gtc/type_ptr.hpp>

#include "core/io/gltf/gltf_accessors.h"
#include "core/io/gltf/gltf_document.h"
#include "core/io/gltf/gltf_reader.h"

namespace styleerd {

namespace {

using gltf::file_error;
using gltf::Model;
using gltf::read_floats;
using gltf::read_unsigned;
using gltf::view_bytes;

int attribute(const tinygltf::Primitive& p, const std::string& name) {
  auto it = p.attributes.find(name);
  return it == p.attributes.end() ? -1 : it->second;
}

// Triangle list indices of a primitive (TRIANGLES, TRIANGLE_STRIP or TRIANGLE_FAN, indexed
// or not); an empty result with no error for points and lines, which a mesh view skips.
Result<std::vector<uint32_t>> triangle_indices(const Model& model, const tinygltf::Primitive& p,
                                               size_t num_vertices, const std::string& context,
                                               const std::string& path) {
  std::vector<uint32_t> raw;
  if (p.indices >= 0) {
    Result<std::vector<uint32_t>> read =
        read_unsigned(model, p.indices, TINYGLTF_TYPE_SCALAR, context + " indices", path);
    if (!read) return Error{read.error()};
    raw = std::move(read).value();
  } else {
    raw.resize(num_vertices);
    for (size_t i = 0; i < num_vertices; ++i) raw[i] = static_cast<uint32_t>(i);
  }
  for (uint32_t index : raw) {
    if (index >= num_vertices) {
      return file_error(path, context + ": index " + std::to_string(index) + " is past the " +
                                  std::to_string(num_vertices) + " vertices");
    }
  }
  const int mode = p.mode < 0 ? TINYGLTF_MODE_TRIANGLES : p.mode;
  std::vector<uint32_t> out;
  if (mode == TINYGLTF_MODE_TRIANGLES) {
    raw.resize(raw.size() - raw.size() % 3);
    out = std::move(raw);
  } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
    for (size_t i = 2; i < raw.size(); ++i) {
      // Every other triangle of a strip is flipped to keep the winding.
      if (i % 2 == 0) {
        out.insert(out.end(), {raw[i - 2], raw[i - 1], raw[i]});
      } else {
        out.insert(out.end(), {raw[i - 1], raw[i - 2], raw[i]});
      }
    }
  } else if (mode == TINYGLTF_MODE_TRIANGLE_FAN) {
    for (size_t i = 2; i < raw.size(); ++i) out.insert(out.end(), {raw[0], raw[i - 1], raw[i]});
  }
  return out;
}

// The texels of an image: its encoded bytes (kept by the loader, or in a bufferView) decoded
// to RGBA8.
Result<MeshTexture> decode_image(const Model& model, int image_index, const std::string& path) {
  const std::string what = "image " + std::to_string(image_index);
  if (image_index < 0 || image_index >= static_cast<int>(model.images.size())) {
    return file_error(path, what + " does not exist");
  }
  const tinygltf::Image& image = model.images[image_index];
  const unsigned char* bytes = image.image.data();
  uint64_t size = image.image.size();
  if (image.bufferView >= 0) {
    if (image.bufferView >= static_cast<int>(model.bufferViews.size())) {
      return file_error(
          path, what + ": bufferView " + std::to_string(image.bufferView) + " does not exist");
    }
    size = model.bufferViews[image.bufferView].byteLength;
    Result<const unsigned char*> view = view_bytes(model, image.bufferView, 0, size, what, path);
    if (!view) return Error{view.error()};
    bytes = *view;
  }
  if (size == 0) {
    return file_error(path, what + (image.uri.empty() ? "" : " (" + image.uri + ")") +
                                " has no data (a missing file?)");
  }
  if (size > static_cast<uint64_t>(std::numeric_limits<int>::max())) {
    return file_error(path, what + " is too large");
  }
  int width = 0, height = 0, channels = 0;
  unsigned char* pixels =
      stbi_load_from_memory(bytes, static_cast<int>(size), &width, &height, &channels, 4);
  if (!pixels) {
    return file_error(path, what + (image.uri.empty() ? "" : " (" + image.uri + ")") +
                                " cannot be decoded: " + stbi_failure_reason());
  }
  MeshTexture texture;
  texture.width = width;
  texture.height = height;
  texture.rgba.assign(pixels, pixels + static_cast<size_t>(width) * height * 4);
  stbi_image_free(pixels);
  return texture;
}

}  // namespace

Result<SkinnedMesh> GltfReader::read_skinned_mesh(const Clip& clip) {
  const std::string& path = clip.source.path;
  const auto* model = static_cast<const Model*>(clip.source.gltf_document.get());
  if (clip.source.format != SourceFormat::kGltf || !model) {
    return file_error(path, "the clip carries no glTF document to read a mesh from");
  }
  const int num_nodes = static_cast<int>(model->nodes.size());
  // The skin the skeleton was built from (the reader's layout): the first one a node uses.
  int skin = -1;
  for (int i = 0; i < num_nodes && skin < 0; ++i) {
    if (model->nodes[i].skin >= 0) skin = model->nodes[i].skin;
  }
  SkinnedMesh mesh;
  if (skin < 0) return mesh;  // nothing skinned: not an error
  if (skin >= static_cast<int>(model->skins.size())) {
    return file_error(path, "a node uses skin " + std::to_string(skin) + ", which does not exist");
  }
  const tinygltf::Skin& s = model->skins[skin];
  const std::string skin_what = "skin " + std::to_string(skin);
  const float mpu = clip.source.metres_per_unit > 0.0f ? clip.source.metres_per_unit : 1.0f;
  for (int node : s.joints) {
    auto it =
        std::find(clip.source.gltf_joint_nodes.begin(), clip.source.gltf_joint_nodes.end(), node);
    if (it == clip.source.gltf_joint_nodes.end()) {
      return file_error(path, skin_what + " joint node " + std::to_string(node) +
                                  " is not a joint of the clip's skeleton");
    }
    const int joint = static_cast<int>(it - clip.source.gltf_joint_nodes.begin());
    mesh.skin_joints.push_back(joint);
    mesh.skin_joint_names.push_back(clip.skeleton.names[static_cast<size_t>(joint)]);
  }
  if (s.inverseBindMatrices >= 0) {
    Result<std::vector<float>> m = read_floats(*model, s.inverseBindMatrices, TINYGLTF_TYPE_MAT4,
                                               false, skin_what + " inverseBindMatrices", path);
    if (!m) return Error{m.error()};
    if (m->size() < s.joints.size() * 16) {
      return file_error(path, skin_what + " has " + std::to_string(m->size() / 16) +
                                  " inverse bind matrices for " + std::to_string(s.joints.size()) +
                                  " joints");
    }
    for (size_t i = 0; i < s.joints.size(); ++i) {
      glm::mat4 ibm = glm::make_mat4(m->data() + i * 16);  // column-major, as glTF
      ibm[3] = glm::vec4(glm::vec3(ibm[3]) * mpu, ibm[3][3]);
      mesh.inverse_bind_matrices.push_back(ibm);
    }
  } else {
    mesh.inverse_bind_matrices.assign(s.joints.size(), glm::mat4(1.0f));
  }

  std::map<int, int> texture_of_image;  // image -> index into mesh.textures
  std::map<int, int> material_of;       // glTF material -> index into mesh.materials
  auto material_index = [&](int material) -> Result<int> {
    if (material < 0) return -1;
    if (material >= static_cast<int>(model->materials.size())) {
      return file_error(path, "material " + std::to_string(material) + " does not exist");
    }
    if (auto it = material_of.find(material); it != material_of.end()) return it->second;
    const tinygltf::Material& m = model->materials[material];
    MeshMaterial out;
    out.name = m.name;
    const std::vector<double>& f = m.pbrMetallicRoughness.baseColorFactor;
    if (f.size() == 4) out.base_color = glm::vec4(f[0], f[1], f[2], f[3]);
    out.double_sided = m.doubleSided;
    if (m.alphaMode == "MASK") out.alpha_cutoff = static_cast<float>(m.alphaCutoff);
    const int texture = m.pbrMetallicRoughness.baseColorTexture.index;
    if (texture >= 0) {
      if (texture >= static_cast<int>(model->textures.size())) {
        return file_error(path, "material " + std::to_string(material) + " uses texture " +
                                    std::to_string(texture) + ", which does not exist");
      }
      const tinygltf::Texture& t = model->textures[texture];
      const int image = t.source;
      auto found = texture_of_image.find(image);
      if (found == texture_of_image.end()) {
        Result<MeshTexture> decoded = decode_image(*model, image, path);
        if (!decoded) return Error{decoded.error()};
        if (t.sampler >= 0 && t.sampler < static_cast<int>(model->samplers.size())) {
          decoded->repeat = model->samplers[t.sampler].wrapS != TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE;
        }
        mesh.textures.push_back(std::move(decoded).value());
        found = texture_of_image.emplace(image, static_cast<int>(mesh.textures.size()) - 1).first;
      }
      out.base_color_texture = found->second;
    }
    mesh.materials.push_back(std::move(out));
    material_of.emplace(material, static_cast<int>(mesh.materials.size()) - 1);
    return static_cast<int>(mesh.materials.size()) - 1;
  };

  std::vector<int> meshes;  // each mesh once, even when several nodes show it
  for (int i = 0; i < num_nodes; ++i) {
    const tinygltf::Node& node = model->nodes[i];
    if (node.skin != skin || node.mesh < 0) continue;
    if (node.mesh >= static_cast<int>(model->meshes.size())) {
      return file_error(path, "node " + std::to_string(i) + " uses mesh " +
                                  std::to_string(node.mesh) + ", which does not exist");
    }
    if (std::find(meshes.begin(), meshes.end(), node.mesh) == meshes.end())
      meshes.push_back(node.mesh);
  }
  for (int m : meshes) {
    const tinygltf::Mesh& source = model->meshes[m];
    if (mesh.name.empty()) mesh.name = source.name;
    for (size_t pi = 0; pi < source.primitives.size(); ++pi) {
      const tinygltf::Primitive& p = source.primitives[pi];
      const std::string where = "mesh " + std::to_string(m) + " primitive " + std::to_string(pi);
      const int position = attribute(p, "POSITION");
      if (position < 0) return file_error(path, where + " has no POSITION");
      const int joints0 = attribute(p, "JOINTS_0"), weights0 = attribute(p, "WEIGHTS_0");
      if (joints0 < 0 || weights0 < 0) {
        return file_error(path, where + " is on a skinned node but has no JOINTS_0 and WEIGHTS_0");
      }
      MeshPrimitive out;
      Result<std::vector<float>> positions =
          read_floats(*model, position, TINYGLTF_TYPE_VEC3, false, where + " POSITION", path);
      if (!positions) return Error{positions.error()};
      const size_t n = positions->size() / 3;
      out.positions.resize(n);
      for (size_t v = 0; v < n; ++v) {
        out.positions[v] =
            glm::vec3((*positions)[3 * v], (*positions)[3 * v + 1], (*positions)[3 * v + 2]) * mpu;
      }
      Result<std::vector<uint32_t>> indices = triangle_indices(*model, p, n, where, path);
      if (!indices) return Error{indices.error()};
      if (indices->empty()) continue;  // points or lines
      out.indices = std::move(indices).value();
      // Influences: JOINTS_0/WEIGHTS_0 and, where present, JOINTS_1/WEIGHTS_1.
      std::vector<std::vector<uint32_t>> joint_sets;
      std::vector<std::vector<float>> weight_sets;
      for (int set = 0; set < 2; ++set) {
        const std::string suffix = set == 0 ? "_0" : "_1";
        const int ja = attribute(p, "JOINTS" + suffix), wa = attribute(p, "WEIGHTS" + suffix);
        if (ja < 0 || wa < 0) break;
        Result<std::vector<uint32_t>> j =
            read_unsigned(*model, ja, TINYGLTF_TYPE_VEC4, where + " JOINTS" + suffix, path);
        if (!j) return Error{j.error()};
        Result<std::vector<float>> w =
            read_floats(*model, wa, TINYGLTF_TYPE_VEC4, true, where + " WEIGHTS" + suffix, path);
        if (!w) return Error{w.error()};
        if (j->size() != 4 * n || w->size() != 4 * n) {
          return file_error(path, where + ": JOINTS" + suffix + " or WEIGHTS" + suffix +
                                      " has a different count than POSITION");
        }
        joint_sets.push_back(std::move(j).value());
        weight_sets.push_back(std::move(w).value());
      }
      const size_t influences = 4 * joint_sets.size();
      std::vector<uint16_t> joints(influences * n);
      std::vector<float> weights(influences * n);
      for (size_t set = 0; set < joint_sets.size(); ++set) {
        for (size_t v = 0; v < n; ++v) {
          for (size_t k = 0; k < 4; ++k) {
            const uint32_t joint = joint_sets[set][4 * v + k];
            const float weight = weight_sets[set][4 * v + k];
            if (weight != 0.0f && joint >= s.joints.size()) {
              return file_error(path, where + ": vertex " + std::to_string(v) + " uses joint " +
                                          std::to_string(joint) + " of a skin with " +
                                          std::to_string(s.joints.size()));
            }
            const size_t at = v * influences + 4 * set + k;
            joints[at] = static_cast<uint16_t>(joint < s.joints.size() ? joint : 0);
            weights[at] = weight;
          }
        }
      }
      normalize_influences(joints, weights, static_cast<int>(influences), out.joints, out.weights);
      if (const int normal = attribute(p, "NORMAL"); normal >= 0) {
        Result<std::vector<float>> normals =
            read_floats(*model, normal, TINYGLTF_TYPE_VEC3, true, where + " NORMAL", path);
        if (!normals) return Error{normals.error()};
        if (normals->size() != 3 * n) {
          return file_error(path, where + ": NORMAL has a different count than POSITION");
        }
        out.normals.resize(n);
        for (size_t v = 0; v < n; ++v) {
          const glm::vec3 nv((*normals)[3 * v], (*normals)[3 * v + 1], (*normals)[3 * v + 2]);
          const float length = glm::length(nv);
          out.normals[v] =
              length > 1e-12f && std::isfinite(length) ? nv / length : glm::vec3(0.0f, 1.0f, 0.0f);
        }
      } else {
        out.normals = compute_normals(out.positions, out.indices);
      }
      Result<int> material = material_index(p.material);
      if (!material) return Error{material.error()};
      out.material = *material;
      const int tex_coord =
          p.material >= 0
              ? model->materials[p.material].pbrMetallicRoughness.baseColorTexture.texCoord
              : 0;
      if (const int uv = attribute(p, "TEXCOORD_" + std::to_string(std::max(0, tex_coord)));
          uv >= 0) {
        Result<std::vector<float>> uvs =
            read_floats(*model, uv, TINYGLTF_TYPE_VEC2, true, where + " TEXCOORD", path);
        if (!uvs) return Error{uvs.error()};
        if (uvs->size() != 2 * n) {
          return file_error(path, where + ": TEXCOORD has a different count than POSITION");
        }
        out.uvs.resize(n);
        for (size_t v = 0; v < n; ++v) out.uvs[v] = glm::vec2((*uvs)[2 * v], (*uvs)[2 * v + 1]);
      }
      mesh.primitives.push_back(std::move(out));
    }
  }
  if (std::string problem = mesh.validate(clip.num_joints()); !problem.empty()) {
    return file_error(path, problem);
  }
  return mesh;
}

}  // namespace styleerd
