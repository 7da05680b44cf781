// Tests of core/io/gltf/gltf_serialize.cpp (serialize_document).
#include <cstdint>
#include <cstring>
#include <string>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "core/io/gltf/gltf_document.h"

namespace styleerd {

namespace {

uint32_t u32_at(const std::string& bytes, size_t at) {
  uint32_t v = 0;
  std::memcpy(&v, bytes.data() + at, 4);
  return v;
}

// A model with a default-only node and scene (tinygltf writes each as `null`) and a buffer.
gltf::Model model_with_empty_elements() {
  gltf::Model model;
  model.asset.version = "2.0";
  model.nodes.resize(2);
  model.nodes[0].name = "root";
  model.nodes[0].children = {1};
  model.scenes.resize(2);
  model.scenes[0].nodes = {0};
  model.buffers.resize(1);
  model.buffers[0].data = {1, 2, 3, 4, 5};
  return model;
}

}  // namespace

TEST_CASE("serialize_document: default-only elements become {}, in .gltf and .glb", "[gltf]") {
  const gltf::Model model = model_with_empty_elements();
  SECTION(".gltf") {
    Result<std::string> text = gltf::serialize_document(model, false, "out.gltf");
    REQUIRE(text.ok());
    const nlohmann::json doc = nlohmann::json::parse(*text);
    CHECK(doc["nodes"][1] == nlohmann::json::object());
    CHECK(doc["scenes"][1] == nlohmann::json::object());
    CHECK(doc["nodes"][0]["name"] == "root");
  }
  SECTION(".glb: the chunk and total lengths follow the new JSON, the BIN chunk is kept") {
    Result<std::string> glb = gltf::serialize_document(model, true, "out.glb");
    REQUIRE(glb.ok());
    REQUIRE(glb->size() >= 20);
    CHECK(glb->compare(0, 4, "glTF") == 0);
    CHECK(u32_at(*glb, 8) == glb->size());
    const uint32_t json_size = u32_at(*glb, 12);
    CHECK(json_size % 4 == 0);
    REQUIRE(20 + json_size + 8 <= glb->size());
    const nlohmann::json doc = nlohmann::json::parse(glb->substr(20, json_size));
    CHECK(doc["nodes"][1] == nlohmann::json::object());
    CHECK(doc["scenes"][1] == nlohmann::json::object());
    // BIN chunk: length (padded to 4), type "BIN\0", the five bytes.
    const size_t bin = 20 + json_size;
    CHECK(u32_at(*glb, bin) == 8);
    CHECK(glb->compare(bin + 4, 4, std::string("BIN\0", 4)) == 0);
    CHECK(glb->compare(bin + 8, 5, std::string("\x01\x02\x03\x04\x05", 5)) == 0);
  }
}

TEST_CASE("serialize_document: named elements are written as they are", "[gltf]") {
  gltf::Model model = model_with_empty_elements();
  model.nodes[1].name = "tip";
  model.scenes[1].name = "second";
  Result<std::string> text = gltf::serialize_document(model, false, "out.gltf");
  REQUIRE(text.ok());
  const nlohmann::json doc = nlohmann::json::parse(*text);
  CHECK(doc["nodes"][1]["name"] == "tip");
  CHECK(doc["scenes"][1]["name"] == "second");
  CHECK(text->find("null") == std::string::npos);
}

}  // namespace styleerd
