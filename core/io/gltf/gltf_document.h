// The parsed glTF document shared by GltfReader and GltfWriter (core/io/gltf/ only): loading
// and checking a file, node transforms and the node tree. Together with gltf_accessors.h and
// the reader and writer sources, this folder is the only place that includes tinygltf
// (STYLE.md: one home per third-party format library).
#pragma once

#include <tiny_gltf.h>

#include <memory>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "core/motion/result.h"

namespace styleerd::gltf {

using tinygltf::Model;

// The writer stores the clip's frame rate in each animation's extras under this key, so the
// reader samples our own files at their rate instead of the 30 fps default.
inline constexpr char kFpsExtra[] = "fps";

// "path: what".
Error file_error(const std::string& path, const std::string& what);

// A node's local transform.
struct Trs {
  glm::vec3 translation{0.0f};
  glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};
  glm::vec3 scale{1.0f};
};

// T * R * S.
glm::mat4 to_matrix(const Trs& trs);

// T * R * S of an affine matrix without shear (glTF node matrices must be decomposable, spec
// 3.5.3). A mirror is carried by a negative x scale.
Trs decompose(const glm::mat4& m);

// A node's rest transform from its TRS or matrix; errors name the node.
Result<Trs> node_rest(const tinygltf::Node& node, int index, const std::string& path);

// Reads and parses a .gltf or .glb with its external buffers (GLB container checked first).
// Images keep their encoded bytes. External files are read only from inside the glTF's folder
// (relative paths that stay inside it after symlinks are resolved; no absolute paths, no URI
// schemes but data:): a buffer elsewhere is an error, an image elsewhere is left out with a
// warning. JSON nesting and the node count are bounded (core/io/input_limits.h). Errors start
// with the path; a file with no nodes is one.
Result<std::shared_ptr<Model>> load_document(const std::string& path,
                                             std::vector<std::string>* warnings = nullptr);

// The document as .gltf text (pretty-printed, buffers as data URIs) or .glb bytes, by
// tinygltf, with every array element that tinygltf writes as `null` (an element whose every
// property has its default value, such as a node with no transform, name or children) written
// as `{}` instead: glTF does not allow null there and load_document refuses it
// (gltf_serialize.cpp). Images keep their uri or bufferView. Errors start with the path.
Result<std::string> serialize_document(const Model& model, bool binary, const std::string& path);

// Parent of every node (-1 for roots), after checking that the children lists form a forest.
Result<std::vector<int>> node_parents(const Model& model, const std::string& path);

// The nodes above `node`, outermost first.
std::vector<int> ancestors_of(const std::vector<int>& parents, int node);

// Is this an animation channel path we sample (translation, rotation, scale)?
bool is_trs_path(const std::string& target_path);

}  // namespace styleerd::gltf
