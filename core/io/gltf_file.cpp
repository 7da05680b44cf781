// GltfReader and GltfWriter. This is the only file that includes tinygltf (STYLE.md: one
// translation unit per third-party format library), which is why both classes live here.
//
// Reading: the document is parsed by tinygltf, every accessor we read is bounds-checked here
// (tinygltf does not check accessor ranges), keys are sampled with KeyframeTrack.
// Writing: a tinygltf::Model is built (from scratch, or from the clip's source document so
// meshes, materials, images and skins survive) and serialized by tinygltf.
#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <sstream>
#include <utility>

#include "core/io/atomic_file.h"
#include "core/io/gltf_reader.h"
#include "core/io/gltf_writer.h"
#include "core/io/keyframe_track.h"

namespace styleerd {

namespace {

using tinygltf::Model;

constexpr double kDefaultFps = 30.0;
constexpr double kMaxFps = 1000.0;
constexpr int64_t kMaxFrames = 1'000'000;
constexpr int64_t kMaxFrameJoints = 64'000'000;
constexpr size_t kMaxAccessorElements = size_t{1} << 26;
// The writer stores the clip's frame rate in each animation's extras under this key, so the
// reader samples our own files at their rate instead of the 30 fps default.
constexpr char kFpsExtra[] = "fps";
// Below this, a written channel is indistinguishable from the node's rest value and is left
// out (file units; well under the 1e-3 m round-trip tolerance).
constexpr float kConstantTolerance = 1e-6f;

Error file_error(const std::string& path, const std::string& what) {
  return Error{path + ": " + what};
}

std::string join_lines(const std::string& text) {
  std::string out;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    if (line.empty()) continue;
    if (!out.empty()) out += "; ";
    out += line;
  }
  return out;
}

// ---------------------------------------------------------------------------------------
// Transforms

struct Trs {
  glm::vec3 translation{0.0f};
  glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};
  glm::vec3 scale{1.0f};
};

glm::mat4 to_matrix(const Trs& trs) {
  glm::mat4 m = glm::mat4_cast(trs.rotation);
  m[0] *= trs.scale.x;
  m[1] *= trs.scale.y;
  m[2] *= trs.scale.z;
  m[3] = glm::vec4(trs.translation, 1.0f);
  return m;
}

// T * R * S of an affine matrix without shear (glTF node matrices must be decomposable, spec
// 3.5.3). A mirror is carried by a negative x scale.
Trs decompose(const glm::mat4& m) {
  Trs trs;
  trs.translation = glm::vec3(m[3]);
  const glm::vec3 c0(m[0]), c1(m[1]), c2(m[2]);
  glm::vec3 s(glm::length(c0), glm::length(c1), glm::length(c2));
  if (glm::determinant(glm::mat3(c0, c1, c2)) < 0.0f) s.x = -s.x;
  trs.scale = s;
  if (s.x == 0.0f || s.y == 0.0f || s.z == 0.0f) return trs;
  trs.rotation = glm::normalize(glm::quat_cast(glm::mat3(c0 / s.x, c1 / s.y, c2 / s.z)));
  return trs;
}

bool finite(glm::vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

Result<Trs> node_rest(const tinygltf::Node& node, int index, const std::string& path) {
  const std::string where = "node " + std::to_string(index);
  Trs trs;
  if (!node.matrix.empty()) {
    if (node.matrix.size() != 16) return file_error(path, where + ": matrix must have 16 numbers");
    glm::mat4 m;
    for (int i = 0; i < 16; ++i) {
      if (!std::isfinite(node.matrix[i])) return file_error(path, where + ": matrix not finite");
      m[i / 4][i % 4] = static_cast<float>(node.matrix[i]);  // glTF matrices are column-major
    }
    trs = decompose(m);
  } else {
    if (!node.translation.empty()) {
      if (node.translation.size() != 3) {
        return file_error(path, where + ": translation must have 3 numbers");
      }
      trs.translation = glm::vec3(node.translation[0], node.translation[1], node.translation[2]);
    }
    if (!node.rotation.empty()) {
      if (node.rotation.size() != 4)
        return file_error(path, where + ": rotation must have 4 numbers");
      const glm::quat q(static_cast<float>(node.rotation[3]), static_cast<float>(node.rotation[0]),
                        static_cast<float>(node.rotation[1]), static_cast<float>(node.rotation[2]));
      const float length = glm::length(q);
      if (!(length > 1e-6f) || !std::isfinite(length)) {
        return file_error(path, where + ": rotation is not a quaternion");
      }
      trs.rotation = q / length;
    }
    if (!node.scale.empty()) {
      if (node.scale.size() != 3) return file_error(path, where + ": scale must have 3 numbers");
      trs.scale = glm::vec3(node.scale[0], node.scale[1], node.scale[2]);
    }
  }
  if (!finite(trs.translation) || !finite(trs.scale)) {
    return file_error(path, where + ": transform is not finite");
  }
  return trs;
}

void set_node_transform(tinygltf::Node& node, const Trs& trs) {
  node.matrix.clear();
  node.translation.clear();
  node.rotation.clear();
  node.scale.clear();
  if (trs.translation != glm::vec3(0.0f)) {
    node.translation = {trs.translation.x, trs.translation.y, trs.translation.z};
  }
  const glm::quat q = glm::normalize(trs.rotation);
  if (q != glm::quat(1.0f, 0.0f, 0.0f, 0.0f)) node.rotation = {q.x, q.y, q.z, q.w};
  if (trs.scale != glm::vec3(1.0f)) node.scale = {trs.scale.x, trs.scale.y, trs.scale.z};
}

// ---------------------------------------------------------------------------------------
// Loading and checking the document

// Keeps an image's encoded bytes instead of decoding it, so the writer can store it back
// unchanged. Images in a bufferView are read later, with bounds checks, by the writer.
bool keep_encoded_image(tinygltf::Image* image, const int, std::string*, std::string*, int, int,
                        const unsigned char* bytes, int size, void*) {
  if (image->bufferView >= 0) return true;
  image->image.assign(bytes, bytes + size);
  image->as_is = true;
  if (image->mimeType.empty() && size >= 4) {
    if (bytes[0] == 0x89 && bytes[1] == 'P' && bytes[2] == 'N' && bytes[3] == 'G') {
      image->mimeType = "image/png";
    } else if (bytes[0] == 0xFF && bytes[1] == 0xD8) {
      image->mimeType = "image/jpeg";
    }
  }
  return true;
}

// The image writer tinygltf calls while serializing: every image we write lives in a
// bufferView already; anything else keeps its original uri.
bool keep_image_uri(const std::string*, const std::string*, const tinygltf::Image*, bool,
                    std::string*, void*) {
  return false;
}

uint32_t read_u32(const std::string& data, size_t offset) {
  uint32_t value = 0;
  std::memcpy(&value, data.data() + offset, 4);  // GLB is little-endian, as is every target
  return value;
}

// GLB container checks with messages that say what is wrong (glTF 2.0 spec, section 4.4).
std::string check_glb_header(const std::string& data) {
  const size_t size = data.size();
  if (size < 12) return "truncated GLB: " + std::to_string(size) + " bytes, the header needs 12";
  if (const uint32_t version = read_u32(data, 4); version != 2) {
    return "GLB version " + std::to_string(version) + " (only version 2 is supported)";
  }
  const uint64_t length = read_u32(data, 8);
  if (length > size) {
    return "truncated GLB: the header says " + std::to_string(length) + " bytes, the file has " +
           std::to_string(size);
  }
  if (length < 20) return "truncated GLB: no JSON chunk";
  const uint64_t json_length = read_u32(data, 12);
  if (read_u32(data, 16) != 0x4E4F534A) return "the first GLB chunk is not JSON";
  if (20 + json_length > length) {
    return "truncated GLB: the JSON chunk of " + std::to_string(json_length) +
           " bytes does not fit in " + std::to_string(length) + " bytes";
  }
  const uint64_t bin_start = 20 + json_length;
  if (bin_start < length) {
    if (bin_start + 8 > length) return "truncated GLB: the BIN chunk header is cut off";
    const uint64_t bin_length = read_u32(data, bin_start);
    if (bin_start + 8 + bin_length > length) {
      return "truncated GLB: the BIN chunk of " + std::to_string(bin_length) +
             " bytes does not fit in the file";
    }
  }
  return {};
}

Result<std::shared_ptr<Model>> load_document(const std::string& path) {
  Result<std::string> bytes = read_file_bytes(path);
  if (!bytes) return Error{bytes.error()};
  const std::string& data = *bytes;
  const bool binary = data.size() >= 4 && data.compare(0, 4, "glTF") == 0;
  if (file_extension(path) == ".glb" && !binary) {
    return file_error(path, "not a GLB file (it does not start with 'glTF')");
  }
  if (binary) {
    if (std::string problem = check_glb_header(data); !problem.empty()) {
      return file_error(path, problem);
    }
  }
  if (data.size() >= std::numeric_limits<unsigned int>::max()) {
    return file_error(path, "file is too large for a glTF asset");
  }
  auto model = std::make_shared<Model>();
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(&keep_encoded_image, nullptr);
  std::string err, warn;
  std::string base_dir = std::filesystem::path(path).parent_path().string();
  if (base_dir.empty()) base_dir = ".";
  bool ok = false;
  try {
    ok = binary ? loader.LoadBinaryFromMemory(model.get(), &err, &warn,
                                              reinterpret_cast<const unsigned char*>(data.data()),
                                              static_cast<unsigned int>(data.size()), base_dir)
                : loader.LoadASCIIFromString(model.get(), &err, &warn, data.data(),
                                             static_cast<unsigned int>(data.size()), base_dir);
  } catch (const std::exception& e) {
    ok = false;
    err = e.what();
  }
  if (!ok) {
    return file_error(
        path, "not a valid glTF file: " +
                  (err.empty() ? std::string("tinygltf could not parse it") : join_lines(err)));
  }
  if (model->nodes.empty()) return file_error(path, "the file has no nodes");
  return model;
}

// Parent of every node (-1 for roots), after checking that the children lists form a forest.
Result<std::vector<int>> node_parents(const Model& model, const std::string& path) {
  const int n = static_cast<int>(model.nodes.size());
  std::vector<int> parents(n, -1);
  for (int i = 0; i < n; ++i) {
    for (int child : model.nodes[i].children) {
      if (child < 0 || child >= n) {
        return file_error(path, "node " + std::to_string(i) + " lists child " +
                                    std::to_string(child) + ", which does not exist");
      }
      if (parents[child] != -1 || child == i) {
        return file_error(path, "node " + std::to_string(child) + " has more than one parent");
      }
      parents[child] = i;
    }
  }
  // Every node has at most one parent, so a node that never reaches a root is on a cycle.
  std::vector<char> reaches_root(n, 0);
  for (int i = 0; i < n; ++i) {
    std::vector<int> chain;
    int p = i;
    while (p != -1 && !reaches_root[p] && static_cast<int>(chain.size()) <= n) {
      chain.push_back(p);
      p = parents[p];
    }
    if (static_cast<int>(chain.size()) > n) {
      return file_error(path, "the node hierarchy has a cycle through node " + std::to_string(i));
    }
    for (int c : chain) reaches_root[c] = 1;
  }
  return parents;
}

std::vector<int> ancestors_of(const std::vector<int>& parents, int node) {
  std::vector<int> chain;
  for (int p = parents[node]; p != -1; p = parents[p]) chain.push_back(p);
  std::reverse(chain.begin(), chain.end());  // outermost first
  return chain;
}

int common_ancestor(const std::vector<int>& parents, int a, int b) {
  std::vector<int> path_a = ancestors_of(parents, a);
  path_a.push_back(a);
  std::vector<int> path_b = ancestors_of(parents, b);
  path_b.push_back(b);
  int common = -1;
  for (size_t i = 0; i < std::min(path_a.size(), path_b.size()) && path_a[i] == path_b[i]; ++i) {
    common = path_a[i];
  }
  return common;
}

// ---------------------------------------------------------------------------------------
// Accessors

int component_size(int component_type) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return 4;
    default:
      return 0;
  }
}

// One component as a float; normalized integers map to [-1, 1] or [0, 1] (spec 3.11).
float read_component(const unsigned char* p, int component_type) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT: {
      float v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      int8_t v;
      std::memcpy(&v, p, 1);
      return std::max(v / 127.0f, -1.0f);
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return *p / 255.0f;
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      int16_t v;
      std::memcpy(&v, p, 2);
      return std::max(v / 32767.0f, -1.0f);
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      uint16_t v;
      std::memcpy(&v, p, 2);
      return v / 65535.0f;
    }
    default:
      return 0.0f;
  }
}

uint32_t read_index(const unsigned char* p, int component_type) {
  if (component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE) return *p;
  if (component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) {
    uint16_t v;
    std::memcpy(&v, p, 2);
    return v;
  }
  uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}

// Start of `needed` bytes at `offset` inside buffer view `view`, after checking that they lie
// inside the view and the view inside its buffer.
Result<const unsigned char*> view_bytes(const Model& model, int view, uint64_t offset,
                                        uint64_t needed, const std::string& what,
                                        const std::string& path) {
  if (view < 0 || view >= static_cast<int>(model.bufferViews.size())) {
    return file_error(path, what + ": bufferView " + std::to_string(view) + " does not exist");
  }
  const tinygltf::BufferView& v = model.bufferViews[view];
  if (v.buffer < 0 || v.buffer >= static_cast<int>(model.buffers.size())) {
    return file_error(path, "bufferView " + std::to_string(view) + ": buffer " +
                                std::to_string(v.buffer) + " does not exist");
  }
  const std::vector<unsigned char>& data = model.buffers[v.buffer].data;
  if (uint64_t{v.byteOffset} + v.byteLength > data.size()) {
    return file_error(path, "bufferView " + std::to_string(view) + " (bytes " +
                                std::to_string(v.byteOffset) + ".." +
                                std::to_string(v.byteOffset + v.byteLength) +
                                ") lies beyond the end of buffer " + std::to_string(v.buffer) +
                                " (" + std::to_string(data.size()) + " bytes)");
  }
  if (offset + needed > v.byteLength) {
    return file_error(path, what + " needs bytes " + std::to_string(offset) + ".." +
                                std::to_string(offset + needed) + " of bufferView " +
                                std::to_string(view) + ", which holds " +
                                std::to_string(v.byteLength) + " (accessor out of range)");
  }
  return data.data() + v.byteOffset + offset;
}

// Reads accessor `index` as floats (count x components), with every range checked.
// Integer components are accepted only when normalized and allow_normalized is set.
Result<std::vector<float>> read_floats(const Model& model, int index, int expected_type,
                                       bool allow_normalized, const std::string& context,
                                       const std::string& path) {
  if (index < 0 || index >= static_cast<int>(model.accessors.size())) {
    return file_error(path, context + ": accessor " + std::to_string(index) + " does not exist");
  }
  const tinygltf::Accessor& a = model.accessors[index];
  const std::string what = context + ": accessor " + std::to_string(index);
  const int components = tinygltf::GetNumComponentsInType(static_cast<uint32_t>(a.type));
  if (a.type != expected_type) {
    return file_error(
        path,
        what + " has " + std::to_string(components) + " components per element, expected " +
            std::to_string(tinygltf::GetNumComponentsInType(static_cast<uint32_t>(expected_type))));
  }
  const int ct = a.componentType;
  const bool is_float = ct == TINYGLTF_COMPONENT_TYPE_FLOAT;
  const bool is_normalized_int = a.normalized && ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT &&
                                 component_size(ct) > 0 && ct != TINYGLTF_COMPONENT_TYPE_FLOAT;
  if (!is_float && !(allow_normalized && is_normalized_int)) {
    return file_error(path, what + " has component type " + std::to_string(ct) + ", expected " +
                                (allow_normalized ? "float or a normalized integer" : "float"));
  }
  const uint64_t element = static_cast<uint64_t>(components) * component_size(ct);
  const uint64_t count = a.count;
  if (count > kMaxAccessorElements) {
    return file_error(path, what + " has " + std::to_string(count) + " elements, too many");
  }
  std::vector<float> out;
  if (a.bufferView < 0) {
    if (!a.sparse.isSparse) return file_error(path, what + " has no bufferView");
    out.assign(count * components, 0.0f);
  } else {
    const tinygltf::BufferView* view = a.bufferView < static_cast<int>(model.bufferViews.size())
                                           ? &model.bufferViews[a.bufferView]
                                           : nullptr;
    const uint64_t stride = view && view->byteStride ? view->byteStride : element;
    if (stride < element) {
      return file_error(
          path, what + ": byteStride " + std::to_string(stride) + " is smaller than an element");
    }
    const uint64_t needed = count == 0 ? 0 : (count - 1) * stride + element;
    Result<const unsigned char*> base =
        view_bytes(model, a.bufferView, a.byteOffset, needed, what, path);
    if (!base) return Error{base.error()};
    out.resize(count * components);
    for (uint64_t i = 0; i < count; ++i) {
      for (int c = 0; c < components; ++c) {
        out[i * components + c] = read_component(*base + i * stride + c * component_size(ct), ct);
      }
    }
  }
  if (a.sparse.isSparse) {
    const auto& sparse = a.sparse;
    const uint64_t n = sparse.count < 0 ? 0 : static_cast<uint64_t>(sparse.count);
    if (n > count) return file_error(path, what + ": more sparse values than elements");
    const int index_size = component_size(sparse.indices.componentType);
    if (index_size == 0 || sparse.indices.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT ||
        sparse.indices.componentType == TINYGLTF_COMPONENT_TYPE_BYTE ||
        sparse.indices.componentType == TINYGLTF_COMPONENT_TYPE_SHORT) {
      return file_error(path, what + ": sparse indices must be unsigned integers");
    }
    Result<const unsigned char*> indices =
        view_bytes(model, sparse.indices.bufferView, std::max(0, sparse.indices.byteOffset),
                   n * index_size, what + " sparse indices", path);
    if (!indices) return Error{indices.error()};
    Result<const unsigned char*> values =
        view_bytes(model, sparse.values.bufferView, std::max(0, sparse.values.byteOffset),
                   n * element, what + " sparse values", path);
    if (!values) return Error{values.error()};
    for (uint64_t i = 0; i < n; ++i) {
      const uint32_t target = read_index(*indices + i * index_size, sparse.indices.componentType);
      if (target >= count) return file_error(path, what + ": sparse index out of range");
      for (int c = 0; c < components; ++c) {
        out[target * components + c] =
            read_component(*values + i * element + c * component_size(ct), ct);
      }
    }
  }
  return out;
}

// ---------------------------------------------------------------------------------------
// Reader

struct SkeletonLayout {
  std::vector<int> nodes;      // joint -> node index, parents before children
  std::vector<int> parents;    // joint -> parent joint (kNoParent for the root)
  std::vector<int> ancestors;  // nodes above nodes[0], outermost first
};

bool is_trs_path(const std::string& target_path) {
  return target_path == "translation" || target_path == "rotation" || target_path == "scale";
}

std::vector<int> scene_roots(const Model& model, const std::vector<int>& parents) {
  std::vector<int> roots;
  const int n = static_cast<int>(model.nodes.size());
  if (!model.scenes.empty()) {
    const int scene = model.defaultScene >= 0 && model.defaultScene < int(model.scenes.size())
                          ? model.defaultScene
                          : 0;
    for (int node : model.scenes[scene].nodes) {
      if (node >= 0 && node < n && parents[node] == -1) roots.push_back(node);
    }
  }
  if (roots.empty()) {
    for (int i = 0; i < n; ++i) {
      if (parents[i] == -1) roots.push_back(i);
    }
  }
  return roots;
}

// The skin's joints plus the nodes that connect them (or, with no skin, the tree below the
// animated nodes' common ancestor), ordered parents before children.
Result<SkeletonLayout> choose_layout(const Model& model, const std::vector<int>& parents,
                                     int animation, const std::string& path) {
  const int n = static_cast<int>(model.nodes.size());
  int skin = -1;
  for (int i = 0; i < n && skin < 0; ++i) {
    if (model.nodes[i].skin >= 0) skin = model.nodes[i].skin;
  }
  if (skin < 0 && !model.skins.empty()) skin = 0;
  if (skin >= static_cast<int>(model.skins.size())) {
    return file_error(path, "a node uses skin " + std::to_string(skin) + ", which does not exist");
  }
  std::vector<int> seeds;
  if (skin >= 0) {
    seeds = model.skins[skin].joints;
    if (seeds.empty()) return file_error(path, "skin " + std::to_string(skin) + " has no joints");
    for (int joint : seeds) {
      if (joint < 0 || joint >= n) {
        return file_error(path, "skin " + std::to_string(skin) + " lists joint node " +
                                    std::to_string(joint) + ", which does not exist");
      }
    }
  } else {
    if (animation >= 0) {
      for (const tinygltf::AnimationChannel& channel : model.animations[animation].channels) {
        if (channel.target_node >= 0 && channel.target_node < n &&
            is_trs_path(channel.target_path)) {
          seeds.push_back(channel.target_node);
        }
      }
    }
    if (seeds.empty()) seeds.push_back(scene_roots(model, parents).front());
  }
  int root = seeds.front();
  for (int seed : seeds) {
    root = common_ancestor(parents, root, seed);
    if (root < 0) {
      return file_error(path, skin >= 0 ? "the joints of skin " + std::to_string(skin) +
                                              " do not share a common root node"
                                        : "the animated nodes lie in separate node trees");
    }
  }
  // Without a skin the whole tree is the skeleton, from its top node down.
  while (skin < 0 && parents[root] != -1) root = parents[root];
  std::vector<char> member(n, 0);
  if (skin >= 0) {
    for (int seed : seeds) {
      for (int p = seed; p != -1; p = parents[p]) {
        member[p] = 1;
        if (p == root) break;
      }
    }
  } else {
    std::vector<int> stack = {root};
    while (!stack.empty()) {
      const int node = stack.back();
      stack.pop_back();
      member[node] = 1;
      for (int child : model.nodes[node].children) stack.push_back(child);
    }
  }
  SkeletonLayout layout;
  // Node index order when it already puts parents first (files we write, most exporters),
  // so that a round trip keeps the joint order; otherwise depth-first from the root.
  bool ascending_ok = true;
  for (int i = 0; i < n && ascending_ok; ++i) {
    if (member[i] && i != root && !(parents[i] < i && member[parents[i]])) ascending_ok = false;
    if (member[i] && i < root) ascending_ok = false;
  }
  if (ascending_ok) {
    for (int i = 0; i < n; ++i) {
      if (member[i]) layout.nodes.push_back(i);
    }
  } else {
    std::vector<int> stack = {root};
    while (!stack.empty()) {
      const int node = stack.back();
      stack.pop_back();
      layout.nodes.push_back(node);
      const std::vector<int>& children = model.nodes[node].children;
      for (auto it = children.rbegin(); it != children.rend(); ++it) {
        if (member[*it]) stack.push_back(*it);
      }
    }
  }
  std::vector<int> joint_of_node(n, -1);
  for (int j = 0; j < static_cast<int>(layout.nodes.size()); ++j)
    joint_of_node[layout.nodes[j]] = j;
  for (int node : layout.nodes) {
    layout.parents.push_back(node == root ? kNoParent : joint_of_node[parents[node]]);
  }
  layout.ancestors = ancestors_of(parents, root);
  return layout;
}

struct NodeTracks {
  const KeyframeTrack* translation = nullptr;
  const KeyframeTrack* rotation = nullptr;
  const KeyframeTrack* scale = nullptr;
  bool any() const { return translation || rotation || scale; }
};

Result<KeyframeTrack> load_track(const Model& model, int animation, int channel, int components,
                                 const std::string& path) {
  const tinygltf::Animation& anim = model.animations[animation];
  const int sampler_index = anim.channels[channel].sampler;
  const std::string where = "animation " + std::to_string(animation);
  if (sampler_index < 0 || sampler_index >= static_cast<int>(anim.samplers.size())) {
    return file_error(path, where + " channel " + std::to_string(channel) + " uses sampler " +
                                std::to_string(sampler_index) + ", which does not exist");
  }
  const tinygltf::AnimationSampler& sampler = anim.samplers[sampler_index];
  const std::string context = where + " sampler " + std::to_string(sampler_index);
  KeyframeTrack track;
  track.components = components;
  if (sampler.interpolation == "LINEAR" || sampler.interpolation.empty()) {
    track.interpolation = Interpolation::kLinear;
  } else if (sampler.interpolation == "STEP") {
    track.interpolation = Interpolation::kStep;
  } else if (sampler.interpolation == "CUBICSPLINE") {
    track.interpolation = Interpolation::kCubicSpline;
  } else {
    return file_error(path,
                      context + ": unsupported interpolation '" + sampler.interpolation + "'");
  }
  Result<std::vector<float>> times =
      read_floats(model, sampler.input, TINYGLTF_TYPE_SCALAR, false, context + " input", path);
  if (!times) return Error{times.error()};
  Result<std::vector<float>> values =
      read_floats(model, sampler.output, components == 4 ? TINYGLTF_TYPE_VEC4 : TINYGLTF_TYPE_VEC3,
                  components == 4, context + " output", path);
  if (!values) return Error{values.error()};
  track.times = std::move(times).value();
  track.values = std::move(values).value();
  if (std::string problem = track.validate(); !problem.empty()) {
    return file_error(path, context + ": " + problem);
  }
  if (components == 4 && !track.align_quaternions()) {
    return file_error(path, context + ": a rotation key has zero length");
  }
  return track;
}

std::string animation_name(const Model& model, int index) {
  const std::string& name = model.animations[index].name;
  return name.empty() ? "animation_" + std::to_string(index) : name;
}

// ---------------------------------------------------------------------------------------
// Writer

// Where a clip's joints go in the written document, and how its values map to node values.
struct WriteTarget {
  std::vector<int> joint_nodes;
  float metres_per_unit = 1.0f;
  // Inverse of the world transform of the nodes above the root joint: the reader folded it
  // into the root, the writer takes it out again.
  glm::mat4 above_root_inverse{1.0f};
  bool above_identity = true;
};

Trs clip_local(const Clip& clip, int frame, int joint) {
  return {clip.translation(frame, joint), clip.rotations(frame)[joint], clip.scale(frame, joint)};
}

Trs to_file(const WriteTarget& target, Trs trs, bool is_root) {
  trs.translation /= target.metres_per_unit;
  if (is_root && !target.above_identity)
    trs = decompose(target.above_root_inverse * to_matrix(trs));
  trs.rotation = glm::normalize(trs.rotation);
  return trs;
}

size_t append_bytes(Model& out, const void* bytes, size_t size) {
  std::vector<unsigned char>& data = out.buffers[0].data;
  while (data.size() % 4 != 0) data.push_back(0);  // accessor data is 4-byte aligned
  const size_t offset = data.size();
  const auto* begin = static_cast<const unsigned char*>(bytes);
  data.insert(data.end(), begin, begin + size);
  return offset;
}

int add_view(Model& out, const void* bytes, size_t size) {
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = append_bytes(out, bytes, size);
  view.byteLength = size;
  out.bufferViews.push_back(view);
  return static_cast<int>(out.bufferViews.size()) - 1;
}

int add_float_accessor(Model& out, const std::vector<float>& values, int type, bool min_max) {
  const int components = tinygltf::GetNumComponentsInType(static_cast<uint32_t>(type));
  tinygltf::Accessor accessor;
  accessor.bufferView = add_view(out, values.data(), values.size() * sizeof(float));
  accessor.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  accessor.type = type;
  accessor.count = values.size() / components;
  if (min_max) {
    accessor.minValues.assign(components, std::numeric_limits<double>::infinity());
    accessor.maxValues.assign(components, -std::numeric_limits<double>::infinity());
    for (size_t i = 0; i < values.size(); ++i) {
      double& lo = accessor.minValues[i % components];
      double& hi = accessor.maxValues[i % components];
      lo = std::min<double>(lo, values[i]);
      hi = std::max<double>(hi, values[i]);
    }
  }
  out.accessors.push_back(accessor);
  return static_cast<int>(out.accessors.size()) - 1;
}

// Is the clip's source document usable for writing back, with its joints where the document
// has them? Anything else (a retargeted skeleton, another file's joints) is written fresh.
const Model* source_document(const Clip& clip) {
  if (clip.source.format != SourceFormat::kGltf || !clip.source.gltf_document) return nullptr;
  const auto* model = static_cast<const Model*>(clip.source.gltf_document.get());
  const std::vector<int>& nodes = clip.source.gltf_joint_nodes;
  if (static_cast<int>(nodes.size()) != clip.num_joints()) return nullptr;
  Result<std::vector<int>> parents = node_parents(*model, clip.source.path);
  if (!parents) return nullptr;
  std::vector<char> seen(model->nodes.size(), 0);
  for (int j = 0; j < clip.num_joints(); ++j) {
    const int node = nodes[j];
    if (node < 0 || node >= static_cast<int>(model->nodes.size()) || seen[node]) return nullptr;
    seen[node] = 1;
    if (j > 0 && (*parents)[node] != nodes[clip.skeleton.parents[j]]) return nullptr;
  }
  return model;
}

// What a write-back keeps of a clip's source animation besides the joints: morph weights, and
// the channels of nodes that are neither joints nor above the root (props). Sampler indices
// are this struct's own; accessor indices are the source's until repack_source remaps them.
struct KeptChannels {
  std::vector<tinygltf::AnimationSampler> samplers;
  std::vector<tinygltf::AnimationChannel> channels;
};

KeptChannels kept_channels(const Model& source, int animation, const std::vector<int>& joint_nodes,
                           const std::vector<int>& node_parents) {
  KeptChannels kept;
  if (animation < 0 || animation >= static_cast<int>(source.animations.size())) return kept;
  std::vector<char> carried(source.nodes.size(), 0);
  for (int node : joint_nodes) carried[static_cast<size_t>(node)] = 1;
  if (!joint_nodes.empty()) {
    for (int node : ancestors_of(node_parents, joint_nodes[0]))
      carried[static_cast<size_t>(node)] = 1;
  }
  const tinygltf::Animation& anim = source.animations[static_cast<size_t>(animation)];
  for (const tinygltf::AnimationChannel& channel : anim.channels) {
    const int node = channel.target_node;
    if (node < 0 || node >= static_cast<int>(source.nodes.size())) continue;
    if (channel.sampler < 0 || channel.sampler >= static_cast<int>(anim.samplers.size())) continue;
    const bool weights = channel.target_path == "weights";
    if (!weights && (!is_trs_path(channel.target_path) || carried[static_cast<size_t>(node)])) {
      continue;
    }
    kept.samplers.push_back(anim.samplers[static_cast<size_t>(channel.sampler)]);
    tinygltf::AnimationChannel copy = channel;
    copy.sampler = static_cast<int>(kept.samplers.size()) - 1;
    kept.channels.push_back(copy);
  }
  return kept;
}

// Drops the source's animations and the accessors and buffer views only they used, and packs
// every remaining buffer view and image into one buffer. Documents that use extensions keep
// every accessor, view and buffer (extensions may point at them by index); our data is then
// appended to buffer 0.
Status repack_source(Model& out, const std::string& path, std::vector<KeptChannels>& kept) {
  const size_t num_accessors = out.accessors.size();
  std::vector<char> used(num_accessors, 0), animated(num_accessors, 0);
  auto mark = [&](std::vector<char>& flags, int index) {
    if (index >= 0 && index < static_cast<int>(num_accessors)) flags[index] = 1;
  };
  for (const tinygltf::Mesh& mesh : out.meshes) {
    for (const tinygltf::Primitive& primitive : mesh.primitives) {
      for (const auto& [name, index] : primitive.attributes) mark(used, index);
      mark(used, primitive.indices);
      for (const auto& target : primitive.targets) {
        for (const auto& [name, index] : target) mark(used, index);
      }
    }
  }
  for (const tinygltf::Skin& skin : out.skins) mark(used, skin.inverseBindMatrices);
  for (const KeptChannels& k : kept) {
    for (const tinygltf::AnimationSampler& sampler : k.samplers) {
      mark(used, sampler.input);
      mark(used, sampler.output);
    }
  }
  for (const tinygltf::Animation& animation : out.animations) {
    for (const tinygltf::AnimationSampler& sampler : animation.samplers) {
      mark(animated, sampler.input);
      mark(animated, sampler.output);
    }
  }
  out.animations.clear();

  if (!out.extensionsUsed.empty()) {
    if (out.buffers.empty()) out.buffers.emplace_back();
    for (tinygltf::Buffer& buffer : out.buffers) buffer.uri.clear();  // embedded on output
    for (tinygltf::Image& image : out.images) {
      if (image.as_is && !image.image.empty()) {
        image.bufferView = add_view(out, image.image.data(), image.image.size());
        image.uri.clear();
      }
    }
    return Status::Ok();
  }

  // Accessors: keep those anything but an animation uses.
  std::vector<int> accessor_map(num_accessors, -1);
  std::vector<tinygltf::Accessor> accessors;
  for (size_t i = 0; i < num_accessors; ++i) {
    if (used[i] || !animated[i]) {
      accessor_map[i] = static_cast<int>(accessors.size());
      accessors.push_back(out.accessors[i]);
    }
  }
  auto remap_accessor = [&](int& index, const std::string& what) -> Status {
    if (index < 0) return Status::Ok();
    if (index >= static_cast<int>(num_accessors)) {
      return file_error(
          path, what + " uses accessor " + std::to_string(index) + ", which does not exist");
    }
    index = accessor_map[index];
    return Status::Ok();
  };
  for (size_t m = 0; m < out.meshes.size(); ++m) {
    const std::string what = "mesh " + std::to_string(m);
    for (tinygltf::Primitive& primitive : out.meshes[m].primitives) {
      for (auto& [name, index] : primitive.attributes) {
        if (Status s = remap_accessor(index, what); !s) return s;
      }
      if (Status s = remap_accessor(primitive.indices, what); !s) return s;
      for (auto& target : primitive.targets) {
        for (auto& [name, index] : target) {
          if (Status s = remap_accessor(index, what); !s) return s;
        }
      }
    }
  }
  for (size_t s = 0; s < out.skins.size(); ++s) {
    if (Status status =
            remap_accessor(out.skins[s].inverseBindMatrices, "skin " + std::to_string(s));
        !status) {
      return status;
    }
  }
  for (KeptChannels& k : kept) {
    for (tinygltf::AnimationSampler& sampler : k.samplers) {
      if (Status s = remap_accessor(sampler.input, "a kept animation sampler"); !s) return s;
      if (Status s = remap_accessor(sampler.output, "a kept animation sampler"); !s) return s;
    }
  }

  // Buffer views: those the kept accessors and undecoded images use, packed into one buffer.
  const Model source_views = [&] {
    Model views;
    views.bufferViews = std::move(out.bufferViews);
    views.buffers = std::move(out.buffers);
    return views;
  }();
  out.bufferViews.clear();
  out.buffers.assign(1, tinygltf::Buffer());
  std::map<int, int> view_map;
  auto copy_view = [&](int& view, const std::string& what) -> Status {
    if (view < 0) return Status::Ok();
    if (auto it = view_map.find(view); it != view_map.end()) {
      view = it->second;
      return Status::Ok();
    }
    Result<const unsigned char*> bytes = view_bytes(source_views, view, 0, 0, what, path);
    if (!bytes) return Error{bytes.error()};
    tinygltf::BufferView copy = source_views.bufferViews[view];
    copy.buffer = 0;
    copy.byteOffset = append_bytes(out, *bytes, copy.byteLength);
    out.bufferViews.push_back(copy);
    view_map[view] = static_cast<int>(out.bufferViews.size()) - 1;
    view = view_map[view];
    return Status::Ok();
  };
  for (size_t i = 0; i < accessors.size(); ++i) {
    tinygltf::Accessor& a = accessors[i];
    const std::string what = "accessor " + std::to_string(i);
    if (Status s = copy_view(a.bufferView, what); !s) return s;
    if (a.sparse.isSparse) {
      if (Status s = copy_view(a.sparse.indices.bufferView, what); !s) return s;
      if (Status s = copy_view(a.sparse.values.bufferView, what); !s) return s;
    }
  }
  out.accessors = std::move(accessors);
  for (size_t i = 0; i < out.images.size(); ++i) {
    tinygltf::Image& image = out.images[i];
    if (image.as_is && !image.image.empty()) {
      image.bufferView = add_view(out, image.image.data(), image.image.size());
      image.uri.clear();
    } else if (image.bufferView >= 0) {
      if (Status s = copy_view(image.bufferView, "image " + std::to_string(i)); !s) return s;
    }
  }
  return Status::Ok();
}

// Skeleton nodes, one scene and a skin with inverse bind matrices, for a clip that did not
// come from a glTF document.
void build_fresh(Model& out, const Skeleton& skeleton, WriteTarget& target) {
  const int n = skeleton.num_joints();
  out.buffers.assign(1, tinygltf::Buffer());
  std::vector<glm::mat4> world(n);
  std::vector<float> inverse_bind;
  inverse_bind.reserve(static_cast<size_t>(n) * 16);
  for (int j = 0; j < n; ++j) {
    const Trs rest{skeleton.rest_offsets[j], skeleton.rest_rotations[j], skeleton.rest_scales[j]};
    tinygltf::Node node;
    node.name = skeleton.names[j];
    set_node_transform(node, rest);
    out.nodes.push_back(node);
    const int parent = skeleton.parents[j];
    if (parent != kNoParent) out.nodes[parent].children.push_back(j);
    world[j] = parent == kNoParent ? to_matrix(rest) : world[parent] * to_matrix(rest);
    glm::mat4 ibm = glm::inverse(world[j]);
    // An inverse bind matrix must be affine with an exact (0, 0, 0, 1) last row.
    ibm[0][3] = ibm[1][3] = ibm[2][3] = 0.0f;
    ibm[3][3] = 1.0f;
    for (int c = 0; c < 4; ++c) {
      for (int r = 0; r < 4; ++r) inverse_bind.push_back(ibm[c][r]);
    }
    target.joint_nodes.push_back(j);
  }
  tinygltf::Scene scene;
  scene.nodes = {0};
  out.scenes.push_back(scene);
  out.defaultScene = 0;
  tinygltf::Skin skin;
  skin.name = "skeleton";
  skin.skeleton = 0;
  skin.joints = target.joint_nodes;
  skin.inverseBindMatrices = add_float_accessor(out, inverse_bind, TINYGLTF_TYPE_MAT4, false);
  out.skins.push_back(skin);
}

void add_channel(tinygltf::Animation& animation, int input, int output, int node,
                 const char* target_path) {
  tinygltf::AnimationSampler sampler;
  sampler.input = input;
  sampler.output = output;
  sampler.interpolation = "LINEAR";
  animation.samplers.push_back(sampler);
  tinygltf::AnimationChannel channel;
  channel.sampler = static_cast<int>(animation.samplers.size()) - 1;
  channel.target_node = node;
  channel.target_path = target_path;
  animation.channels.push_back(channel);
}

// One animation: keys at t = k / fps, a rotation channel per joint, translation and scale
// channels where they differ from the node's rest value.
void add_animation(Model& out, const Clip& clip, int index, const std::vector<Trs>& node_rests,
                   const WriteTarget& target, std::map<std::pair<int, double>, int>& inputs,
                   const KeptChannels& kept) {
  const int frames = clip.num_frames();
  tinygltf::Animation animation;
  animation.name = clip.name.empty() ? "animation_" + std::to_string(index) : clip.name;
  animation.extras =
      tinygltf::Value(tinygltf::Value::Object{{kFpsExtra, tinygltf::Value(clip.fps)}});
  const auto key = std::make_pair(frames, clip.fps);
  if (inputs.find(key) == inputs.end()) {
    std::vector<float> times(frames);
    for (int k = 0; k < frames; ++k) times[k] = static_cast<float>(k / clip.fps);
    inputs[key] = add_float_accessor(out, times, TINYGLTF_TYPE_SCALAR, true);
  }
  const int input = inputs[key];
  std::vector<Trs> values(frames);
  for (int j = 0; j < clip.num_joints(); ++j) {
    float translation_change = 0.0f, scale_change = 0.0f;
    for (int k = 0; k < frames; ++k) {
      values[k] = to_file(target, clip_local(clip, k, j), j == 0);
      translation_change = std::max(translation_change,
                                    glm::length(values[k].translation - node_rests[j].translation));
      scale_change = std::max(scale_change, glm::length(values[k].scale - node_rests[j].scale));
    }
    std::vector<float> rotations;
    rotations.reserve(static_cast<size_t>(frames) * 4);
    glm::quat previous = values[0].rotation;
    for (int k = 0; k < frames; ++k) {
      glm::quat q = values[k].rotation;
      if (glm::dot(q, previous) < 0.0f) q = -q;  // keep the sign continuous for LINEAR slerp
      previous = q;
      rotations.insert(rotations.end(), {q.x, q.y, q.z, q.w});
    }
    const int node = target.joint_nodes[j];
    add_channel(animation, input, add_float_accessor(out, rotations, TINYGLTF_TYPE_VEC4, false),
                node, "rotation");
    if (j == 0 || translation_change > kConstantTolerance) {
      std::vector<float> translations;
      translations.reserve(static_cast<size_t>(frames) * 3);
      for (const Trs& v : values) {
        translations.insert(translations.end(),
                            {v.translation.x, v.translation.y, v.translation.z});
      }
      add_channel(animation, input,
                  add_float_accessor(out, translations, TINYGLTF_TYPE_VEC3, false), node,
                  "translation");
    }
    if (scale_change > kConstantTolerance) {
      std::vector<float> scales;
      scales.reserve(static_cast<size_t>(frames) * 3);
      for (const Trs& v : values) scales.insert(scales.end(), {v.scale.x, v.scale.y, v.scale.z});
      add_channel(animation, input, add_float_accessor(out, scales, TINYGLTF_TYPE_VEC3, false),
                  node, "scale");
    }
  }
  const int first_kept = static_cast<int>(animation.samplers.size());
  animation.samplers.insert(animation.samplers.end(), kept.samplers.begin(), kept.samplers.end());
  for (tinygltf::AnimationChannel channel : kept.channels) {
    channel.sampler += first_kept;
    animation.channels.push_back(channel);
  }
  out.animations.push_back(std::move(animation));
}

bool same_skeleton(const Skeleton& a, const Skeleton& b) {
  return a.names == b.names && a.parents == b.parents;
}

}  // namespace

Result<std::vector<std::string>> GltfReader::animation_names(const std::string& path) {
  Result<std::shared_ptr<Model>> document = load_document(path);
  if (!document) return Error{document.error()};
  std::vector<std::string> names;
  for (int i = 0; i < static_cast<int>((*document)->animations.size()); ++i) {
    names.push_back(animation_name(**document, i));
  }
  return names;
}

Result<Clip> GltfReader::read_file(const std::string& path, const ReadOptions& options) {
  if (!(options.sample_fps >= 0.0) || options.sample_fps > kMaxFps) {
    return file_error(path, "sample rate " + std::to_string(options.sample_fps) +
                                " fps is out of range (0 < fps <= 1000)");
  }
  if (!(options.metres_per_unit >= 0.0f) || !std::isfinite(options.metres_per_unit)) {
    return file_error(path, "metres per unit must be positive");
  }
  Result<std::shared_ptr<Model>> document = load_document(path);
  if (!document) return Error{document.error()};
  const Model& model = **document;
  const int num_animations = static_cast<int>(model.animations.size());
  int animation = -1;
  if (num_animations > 0) {
    animation = options.animation_index < 0 ? 0 : options.animation_index;
  }
  if (animation >= num_animations || (num_animations == 0 && options.animation_index > 0)) {
    return file_error(path, "animation " + std::to_string(options.animation_index) +
                                " does not exist (the file has " + std::to_string(num_animations) +
                                ")");
  }

  Result<std::vector<int>> parents = node_parents(model, path);
  if (!parents) return Error{parents.error()};
  const int num_nodes = static_cast<int>(model.nodes.size());
  std::vector<Trs> rests;
  rests.reserve(num_nodes);
  for (int i = 0; i < num_nodes; ++i) {
    Result<Trs> rest = node_rest(model.nodes[i], i, path);
    if (!rest) return Error{rest.error()};
    rests.push_back(*rest);
  }
  Result<SkeletonLayout> layout_result = choose_layout(model, *parents, animation, path);
  if (!layout_result) return Error{layout_result.error()};
  const SkeletonLayout& layout = *layout_result;
  const int n = static_cast<int>(layout.nodes.size());

  // Tracks of the skeleton's nodes and of the nodes above its root.
  std::vector<char> tracked(num_nodes, 0);
  for (int node : layout.nodes) tracked[node] = 1;
  for (int node : layout.ancestors) tracked[node] = 1;
  std::vector<NodeTracks> tracks(num_nodes);
  std::vector<std::unique_ptr<KeyframeTrack>> storage;
  double end_seconds = 0.0;
  if (animation >= 0) {
    const tinygltf::Animation& anim = model.animations[animation];
    for (int c = 0; c < static_cast<int>(anim.channels.size()); ++c) {
      const tinygltf::AnimationChannel& channel = anim.channels[c];
      if (!is_trs_path(channel.target_path)) continue;  // morph weights, extensions
      if (channel.target_node < 0 || channel.target_node >= num_nodes) {
        return file_error(path, "animation " + std::to_string(animation) + " channel " +
                                    std::to_string(c) + " targets node " +
                                    std::to_string(channel.target_node) + ", which does not exist");
      }
      if (!tracked[channel.target_node]) continue;
      const bool rotation = channel.target_path == "rotation";
      Result<KeyframeTrack> track = load_track(model, animation, c, rotation ? 4 : 3, path);
      if (!track) return Error{track.error()};
      storage.push_back(std::make_unique<KeyframeTrack>(std::move(track).value()));
      end_seconds = std::max(end_seconds, static_cast<double>(storage.back()->times.back()));
      NodeTracks& node_tracks = tracks[channel.target_node];
      (rotation                               ? node_tracks.rotation
       : channel.target_path == "translation" ? node_tracks.translation
                                              : node_tracks.scale) = storage.back().get();
    }
  }

  double fps = options.sample_fps > 0.0 ? options.sample_fps : kDefaultFps;
  if (options.sample_fps == 0.0 && animation >= 0) {
    const tinygltf::Value& extras = model.animations[animation].extras;
    if (extras.IsObject() && extras.Has(kFpsExtra) && extras.Get(kFpsExtra).IsNumber()) {
      const double stored = extras.Get(kFpsExtra).GetNumberAsDouble();
      if (stored > 0.0 && stored <= kMaxFps) fps = stored;
    }
  }
  // Frame k is at k / fps; the last frame is the first at or after the last key (a hundredth
  // of a frame of slack absorbs float key times).
  const double frames_real = animation >= 0 ? std::ceil(end_seconds * fps - 0.01) + 1.0 : 1.0;
  if (!(frames_real <= static_cast<double>(kMaxFrames)) ||
      frames_real * n > static_cast<double>(kMaxFrameJoints)) {
    return file_error(path, "animation lasts " + std::to_string(end_seconds) + " s, " +
                                "more frames at " + std::to_string(fps) +
                                " fps than this reader accepts");
  }
  const int frames = std::max(1, static_cast<int>(frames_real));

  const float metres_per_unit = options.metres_per_unit > 0.0f ? options.metres_per_unit : 1.0f;
  auto local = [&](int node, double time) {
    Trs trs = rests[node];
    const NodeTracks& t = tracks[node];
    if (t.translation) trs.translation = t.translation->sample_vec3(time);
    if (t.rotation) trs.rotation = t.rotation->sample_quat(time);
    if (t.scale) trs.scale = t.scale->sample_vec3(time);
    return trs;
  };
  bool ancestors_animated = false;
  glm::mat4 above_rest(1.0f);
  for (int node : layout.ancestors) {
    ancestors_animated = ancestors_animated || tracks[node].any();
    above_rest = above_rest * to_matrix(rests[node]);
  }
  const bool above_identity = !ancestors_animated && above_rest == glm::mat4(1.0f);
  // The root joint's local transform with everything above it folded in.
  auto root_local = [&](const Trs& trs, double time, bool at_rest) {
    if (above_identity) return trs;
    glm::mat4 above = above_rest;
    if (ancestors_animated && !at_rest) {
      above = glm::mat4(1.0f);
      for (int node : layout.ancestors) above = above * to_matrix(local(node, time));
    }
    return decompose(above * to_matrix(trs));
  };

  Clip clip;
  std::vector<std::string> used_names;
  for (int j = 0; j < n; ++j) {
    const int node = layout.nodes[j];
    std::string name = model.nodes[node].name;
    if (name.empty()) name = "node_" + std::to_string(node);
    if (clip.skeleton.find(name) >= 0) name += "_" + std::to_string(node);  // names must be unique
    Trs rest = j == 0 ? root_local(rests[node], 0.0, true) : rests[node];
    clip.skeleton.add_joint(std::move(name), layout.parents[j], rest.translation * metres_per_unit,
                            rest.rotation, rest.scale);
  }
  bool animated_translations = false, animated_scales = false;
  for (int j = 0; j < n; ++j) {
    const NodeTracks& t = tracks[layout.nodes[j]];
    animated_translations = animated_translations || (j > 0 && t.translation);
    animated_scales = animated_scales || t.scale;
  }
  for (int node : layout.ancestors) animated_scales = animated_scales || tracks[node].scale;
  clip.fps = fps;
  if (animated_translations) clip.local_translations.assign(static_cast<size_t>(frames) * n, {});
  if (animated_scales) clip.local_scales.assign(static_cast<size_t>(frames) * n, glm::vec3(1));
  clip.resize(frames);
  for (int k = 0; k < frames; ++k) {
    const double time = k / fps;
    std::span<glm::quat> rotations = clip.rotations(k);
    for (int j = 0; j < n; ++j) {
      Trs trs = local(layout.nodes[j], time);
      if (j == 0) trs = root_local(trs, time, false);
      glm::quat q = glm::normalize(trs.rotation);
      // Sign continuity from frame to frame (q and -q are the same rotation).
      if (k > 0 && glm::dot(q, clip.rotations(k - 1)[j]) < 0.0f) q = -q;
      rotations[j] = q;
      const size_t i = static_cast<size_t>(k) * n + j;
      if (j == 0) clip.root_translations[k] = trs.translation * metres_per_unit;
      if (animated_translations) clip.local_translations[i] = trs.translation * metres_per_unit;
      if (animated_scales) clip.local_scales[i] = trs.scale;
    }
  }
  clip.name = animation >= 0 ? animation_name(model, animation)
                             : std::filesystem::path(path).stem().string();
  clip.source.format = SourceFormat::kGltf;
  clip.source.path = path;
  clip.source.metres_per_unit = metres_per_unit;
  clip.source.gltf_joint_nodes = layout.nodes;
  clip.source.gltf_animation = animation;
  clip.source.gltf_document = std::shared_ptr<const void>(*document, document->get());
  if (std::string problem = clip.validate(); !problem.empty()) return file_error(path, problem);
  return clip;
}

Status GltfWriter::write_file(std::span<const Clip> clips, const std::string& path) {
  const std::string ext = file_extension(path);
  if (ext != ".gltf" && ext != ".glb") {
    return file_error(path, "a glTF file must end in .gltf or .glb");
  }
  if (clips.empty()) return file_error(path, "nothing to write (no clips)");
  const Clip& first = clips.front();
  for (const Clip& clip : clips) {
    if (std::string problem = clip.validate(); !problem.empty()) {
      return file_error(path, "clip '" + clip.name + "': " + problem);
    }
    if (clip.num_frames() == 0) return file_error(path, "clip '" + clip.name + "' has no frames");
    if (!same_skeleton(clip.skeleton, first.skeleton)) {
      return file_error(
          path, "clip '" + clip.name + "' is on another skeleton than clip '" + first.name + "'");
    }
  }

  Model out;
  WriteTarget target;
  std::vector<Trs> node_rests;
  const Skeleton& skeleton = first.skeleton;
  std::vector<KeptChannels> kept(clips.size());
  if (const Model* source = source_document(first)) {
    Result<std::vector<int>> source_parents = node_parents(*source, first.source.path);
    if (!source_parents) return file_error(path, source_parents.error());
    for (size_t i = 0; i < clips.size(); ++i) {
      // Only clips of this same document carry its other channels along.
      if (clips[i].source.gltf_document != first.source.gltf_document) continue;
      kept[i] = kept_channels(*source, clips[i].source.gltf_animation,
                              first.source.gltf_joint_nodes, *source_parents);
    }
    out = *source;
    if (Status s = repack_source(out, first.source.path, kept); !s) {
      return file_error(path, s.error());
    }
    target.joint_nodes = first.source.gltf_joint_nodes;
    target.metres_per_unit = first.source.metres_per_unit > 0 ? first.source.metres_per_unit : 1;
    Result<std::vector<int>> parents = node_parents(*source, first.source.path);
    glm::mat4 above(1.0f);
    for (int node : ancestors_of(*parents, target.joint_nodes[0])) {
      Result<Trs> rest = node_rest(source->nodes[node], node, first.source.path);
      if (!rest) return file_error(path, rest.error());
      above = above * to_matrix(*rest);
    }
    target.above_identity = above == glm::mat4(1.0f);
    target.above_root_inverse = glm::inverse(above);
  } else {
    build_fresh(out, skeleton, target);
  }
  out.asset.version = "2.0";
  out.asset.generator = "StyleERD Studio";
  for (int j = 0; j < skeleton.num_joints(); ++j) {
    const Trs rest{skeleton.rest_offsets[j], skeleton.rest_rotations[j], skeleton.rest_scales[j]};
    node_rests.push_back(to_file(target, rest, j == 0));
    set_node_transform(out.nodes[target.joint_nodes[j]], node_rests.back());
  }
  std::map<std::pair<int, double>, int> inputs;
  for (size_t i = 0; i < clips.size(); ++i) {
    add_animation(out, clips[i], static_cast<int>(i), node_rests, target, inputs, kept[i]);
  }

  const bool binary = ext == ".glb";
  tinygltf::TinyGLTF writer;
  writer.SetImageWriter(&keep_image_uri, nullptr);
  std::ostringstream stream;
  bool ok = false;
  try {
    ok = writer.WriteGltfSceneToStream(&out, stream, !binary, binary);
  } catch (const std::exception& e) {
    return file_error(path, std::string("cannot serialize the glTF document: ") + e.what());
  }
  if (!ok) return file_error(path, "cannot serialize the glTF document");
  return write_file_atomically(path, stream.str());
}

}  // namespace styleerd
