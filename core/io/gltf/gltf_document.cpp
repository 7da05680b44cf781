#include "core/io/gltf/gltf_document.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <exception>
#include <filesystem>
#include <limits>
#include <sstream>

#include "core/io/atomic_file.h"
#include "core/io/input_limits.h"
#include "core/io/motion_file.h"
#include "core/motion/printable_text.h"

namespace styleerd::gltf {

namespace {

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

bool finite(glm::vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// GLB container and image loading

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

// The files a glTF may name (external buffers and images): relative paths that stay inside
// the glTF's folder once symlinks are resolved, and nothing else. tinygltf's own callbacks
// would expand '~' and shell words, and look in the current folder too.
struct FolderAccess {
  std::string base_dir;                   // as passed to tinygltf
  std::filesystem::path root;             // its canonical form
  std::vector<std::string> refused;       // uris refused, each with the reason
  std::vector<std::string> refused_uris;  // the same uris, as the document spells them

  // The file `joined` (base_dir + "/" + uri, as tinygltf joins them) names, or "" with the
  // reason recorded when it may not be read.
  std::string resolve(const std::string& joined, bool record) {
    namespace fs = std::filesystem;
    const std::string prefix = base_dir.back() == '/' ? base_dir : base_dir + "/";
    if (joined.compare(0, prefix.size(), prefix) != 0) return {};  // tinygltf's "." fallback
    const std::string uri = joined.substr(prefix.size());
    auto refuse = [&](const std::string& why) {
      if (record &&
          std::find(refused_uris.begin(), refused_uris.end(), uri) == refused_uris.end()) {
        refused_uris.push_back(uri);
        refused.push_back("uri '" + printable_text(uri) + "' " + why);
      }
      return std::string();
    };
    if (uri.empty()) return refuse("is empty");
    if (uri[0] == '/')
      return refuse("is an absolute path; only paths inside the glTF's folder are read");
    const size_t colon = uri.find(':');
    if (colon != std::string::npos && colon > 0 && uri.find('/') > colon &&
        std::isalpha(static_cast<unsigned char>(uri[0]))) {
      return refuse(
          "has a URI scheme; only data: URIs and paths inside the glTF's folder are read");
    }
    std::error_code error;
    const fs::path file = fs::weakly_canonical(root / uri, error);
    if (error) return refuse("cannot be resolved (" + error.message() + ")");
    const auto [end, _] = std::mismatch(root.begin(), root.end(), file.begin(), file.end());
    if (end != root.end()) {
      return refuse("leads outside the glTF's folder; only files inside it are read");
    }
    if (!fs::exists(file, error)) return {};  // tinygltf reports "File not found"
    if (!fs::is_regular_file(file, error)) return refuse("is not a regular file");
    return file.string();
  }
};

std::string identity_path(const std::string& path, void*) { return path; }

// A uri decoded as tinygltf decodes it before opening the file ('+' is a space, %XX a byte;
// a non-hex digit counts as 0).
std::string percent_decoded(const std::string& uri) {
  const auto hex = [](unsigned char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return 0;
  };
  std::string out;
  for (size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '+') {
      out += ' ';
    } else if (uri[i] == '%' && uri.size() > i + 2) {
      out += static_cast<char>(hex(static_cast<unsigned char>(uri[i + 1])) * 16 +
                               hex(static_cast<unsigned char>(uri[i + 2])));
      i += 2;
    } else {
      out += uri[i];
    }
  }
  return out;
}

bool folder_file_exists(const std::string& path, void* access) {
  return !static_cast<FolderAccess*>(access)->resolve(path, true).empty();
}

bool folder_read_file(std::vector<unsigned char>* out, std::string* err, const std::string& path,
                      void* access) {
  const std::string file = static_cast<FolderAccess*>(access)->resolve(path, true);
  if (file.empty()) {
    if (err) *err += "not read\n";
    return false;
  }
  Result<std::string> bytes = read_file_bytes(file);
  if (!bytes) {
    if (err) *err += bytes.error() + "\n";
    return false;
  }
  out->assign(bytes->begin(), bytes->end());
  return true;
}

bool refuse_write(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err += "the reader writes no files\n";
  return false;
}

// Leaves out the images whose uri was refused, with a warning each; the textures that used
// one lose their source.
void drop_refused_images(Model& model, const FolderAccess& access, const std::string& path,
                         std::vector<std::string>* warnings) {
  for (int i = static_cast<int>(model.images.size()) - 1; i >= 0; --i) {
    const tinygltf::Image& image = model.images[i];
    const auto refused = std::find(access.refused_uris.begin(), access.refused_uris.end(),
                                   percent_decoded(image.uri));
    if (image.bufferView >= 0 || !image.image.empty() || refused == access.refused_uris.end()) {
      continue;
    }
    if (warnings) {
      warnings->push_back(path + ": image " + std::to_string(i) +
                          " left out: " + access.refused[refused - access.refused_uris.begin()]);
    }
    model.images.erase(model.images.begin() + i);
    for (tinygltf::Texture& texture : model.textures) {
      if (texture.source == i) {
        texture.source = -1;
        // tinygltf writes a texture with no property as null, which is not valid glTF.
        if (texture.name.empty()) texture.name = "image left out";
      } else if (texture.source > i) {
        --texture.source;
      }
    }
  }
}

}  // namespace

Error file_error(const std::string& path, const std::string& what) {
  return Error{path + ": " + what};
}

glm::mat4 to_matrix(const Trs& trs) {
  glm::mat4 m = glm::mat4_cast(trs.rotation);
  m[0] *= trs.scale.x;
  m[1] *= trs.scale.y;
  m[2] *= trs.scale.z;
  m[3] = glm::vec4(trs.translation, 1.0f);
  return m;
}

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

Result<std::shared_ptr<Model>> load_document(const std::string& path,
                                             std::vector<std::string>* warnings) {
  Result<std::string> bytes = read_file_bytes(path);
  if (!bytes) return Error{bytes.error()};
  const std::string& data = *bytes;
  const bool binary = data.size() >= 4 && data.compare(0, 4, "glTF") == 0;
  if (file_extension(path) == ".glb" && !binary) {
    return file_error(path, "not a GLB file (it does not start with 'glTF')");
  }
  std::string_view json = data;
  if (binary) {
    if (std::string problem = check_glb_header(data); !problem.empty()) {
      return file_error(path, problem);
    }
    json = json.substr(20, read_u32(data, 12));
  }
  if (data.size() >= std::numeric_limits<unsigned int>::max()) {
    return file_error(path, "file is too large for a glTF asset");
  }
  // tinygltf converts JSON values recursively: deep nesting would overflow the stack.
  if (std::string problem = json_nesting_problem(json); !problem.empty()) {
    return file_error(path, problem);
  }
  auto model = std::make_shared<Model>();
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(&keep_encoded_image, nullptr);
  FolderAccess access;
  access.base_dir = std::filesystem::path(path).parent_path().string();
  if (access.base_dir.empty()) access.base_dir = ".";
  std::error_code error;
  access.root = std::filesystem::canonical(access.base_dir, error);
  if (error) return file_error(path, "cannot resolve its folder (" + error.message() + ")");
  loader.SetFsCallbacks(
      {&folder_file_exists, &identity_path, &folder_read_file, &refuse_write, &access});
  std::string err, warn;
  bool ok = false;
  try {
    ok = binary
             ? loader.LoadBinaryFromMemory(model.get(), &err, &warn,
                                           reinterpret_cast<const unsigned char*>(data.data()),
                                           static_cast<unsigned int>(data.size()), access.base_dir)
             : loader.LoadASCIIFromString(model.get(), &err, &warn, data.data(),
                                          static_cast<unsigned int>(data.size()), access.base_dir);
  } catch (const std::exception& e) {
    ok = false;
    err = e.what();
  } catch (...) {
    ok = false;
    err = "unexpected failure in tinygltf";
  }
  if (!ok) {
    if (!access.refused.empty()) return file_error(path, access.refused.front());
    return file_error(
        path, "not a valid glTF file: " + (err.empty() ? std::string("tinygltf could not parse it")
                                                       : printable_text(join_lines(err))));
  }
  if (model->nodes.empty()) return file_error(path, "the file has no nodes");
  if (model->nodes.size() > static_cast<size_t>(kMaxGltfNodes)) {
    return file_error(path, "the file has " + std::to_string(model->nodes.size()) +
                                " nodes, more than the " + std::to_string(kMaxGltfNodes) +
                                " this reader accepts");
  }
  drop_refused_images(*model, access, path, warnings);
  return model;
}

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

bool is_trs_path(const std::string& target_path) {
  return target_path == "translation" || target_path == "rotation" || target_path == "scale";
}

}  // namespace styleerd::gltf
