// serialize_document (gltf_document.h): tinygltf's writer, and the repair of the `null`
// elements it writes.
#include <cstdint>
#include <cstring>
#include <exception>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/io/gltf/gltf_document.h"

namespace styleerd::gltf {

namespace {

// The image writer tinygltf calls while serializing: every image we write lives in a
// bufferView already; anything else keeps its original uri.
bool keep_image_uri(const std::string*, const std::string*, const tinygltf::Image*, bool,
                    std::string*, void*) {
  return false;
}

// tinygltf builds each element of a top-level array (nodes, scenes, textures ...) from its
// non-default properties only, so an element with none is a JSON null.
bool replace_null_elements(nlohmann::json& doc) {
  bool changed = false;
  for (auto& [key, value] : doc.items()) {
    if (!value.is_array()) continue;
    for (nlohmann::json& element : value) {
      if (element.is_null()) {
        element = nlohmann::json::object();
        changed = true;
      }
    }
  }
  return changed;
}

uint32_t read_u32(const std::string& bytes, size_t at) {
  uint32_t v = 0;
  std::memcpy(&v, bytes.data() + at, 4);  // GLB is little-endian, as is every target we build
  return v;
}

void write_u32(std::string& bytes, size_t at, uint32_t v) { std::memcpy(bytes.data() + at, &v, 4); }

}  // namespace

Result<std::string> serialize_document(const Model& model, bool binary, const std::string& path) {
  tinygltf::TinyGLTF writer;
  writer.SetImageWriter(&keep_image_uri, nullptr);
  std::ostringstream stream;
  bool ok = false;
  try {
    // tinygltf takes the model by non-const pointer but does not change it.
    ok = writer.WriteGltfSceneToStream(const_cast<Model*>(&model), stream, !binary, binary);
  } catch (const std::exception& e) {
    return file_error(path, std::string("cannot serialize the glTF document: ") + e.what());
  }
  if (!ok) return file_error(path, "cannot serialize the glTF document");
  std::string bytes = std::move(stream).str();

  // The JSON: all of a .gltf; in a .glb, the first chunk after the 12-byte header.
  size_t json_begin = 0, json_size = bytes.size();
  if (binary) {
    if (bytes.size() < 20) return file_error(path, "tinygltf wrote a GLB without a JSON chunk");
    json_begin = 20;
    json_size = read_u32(bytes, 12);
    if (json_size > bytes.size() - 20) return file_error(path, "tinygltf wrote a bad GLB");
  }
  const std::string_view text(bytes.data() + json_begin, json_size);
  if (text.find("null") == std::string_view::npos) return bytes;  // the usual case: nothing to do
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    return file_error(path, std::string("tinygltf wrote JSON that does not parse: ") + e.what());
  }
  if (!replace_null_elements(doc)) return bytes;
  if (!binary) return doc.dump(2) + "\n";
  // The chunk is padded with spaces to 4 bytes (GLB spec 4.4.3.1); the header's total length
  // and the chunk length change, the BIN chunk after it is copied as it is.
  std::string json = doc.dump();
  json.append((4 - json.size() % 4) % 4, ' ');
  std::string glb = bytes.substr(0, 20) + json + bytes.substr(20 + json_size);
  write_u32(glb, 8, static_cast<uint32_t>(glb.size()));
  write_u32(glb, 12, static_cast<uint32_t>(json.size()));
  return glb;
}

}  // namespace styleerd::gltf
