// Tests of core/io/gltf/gltf_reader.cpp (GltfReader).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <sys/stat.h>

#include <catch2/catch.hpp>

#include "core/io/input_limits.h"

#include "tests/core/io/gltf/gltf_test_support.h"

namespace styleerd {

namespace fs = std::filesystem;
using namespace test;

// ---------------------------------------------------------------------------------------
// Invalid input first

TEST_CASE("glTF reader: malformed files are errors naming the file and the problem", "[gltf]") {
  struct Case {
    const char* file;
    const char* problem;
  };
  const Case cases[] = {
      {"truncated.glb", "truncated GLB: the header says"},
      {"bad_json.gltf", "not a valid glTF file"},
      {"accessor_beyond_buffer.gltf", "accessor out of range"},
      {"bad_sampler.gltf", "channel 1 uses sampler 7, which does not exist"},
      {"unsupported_interpolation.gltf", "unsupported interpolation 'QUADRATIC'"},
      {"no_nodes.gltf", "the file has no nodes"},
      {"node_cycle.gltf", "cycle"},
      {"no_such_file.gltf", "cannot open"},
  };
  for (const Case& c : cases) {
    const std::string path = fixture(c.file);
    const std::string error = read_error(path);
    INFO(error);
    CHECK(error.rfind(path + ": ", 0) == 0);
    CHECK(error.find(c.problem) != std::string::npos);
  }
  // Listing the animations parses the document but reads no animation data.
  for (const char* file :
       {"truncated.glb", "bad_json.gltf", "no_nodes.gltf", "no_such_file.gltf"}) {
    const std::string path = fixture(file);
    Result<std::vector<std::string>> names = GltfReader::animation_names(path);
    REQUIRE_FALSE(names.ok());
    CHECK(names.error().rfind(path + ": ", 0) == 0);
  }
}

TEST_CASE("glTF reader: every truncation of a GLB is an error, never a crash", "[gltf]") {
  Result<std::string> bytes = read_file_bytes(fixture("skinned.glb"));
  REQUIRE(bytes.ok());
  const fs::path dir = temp_dir("gltf-truncations");
  for (size_t size = 0; size < bytes->size(); size += 37) {
    const std::string path = (dir / ("cut_" + std::to_string(size) + ".glb")).string();
    REQUIRE(write_file_atomically(path, std::string_view(*bytes).substr(0, size)).ok());
    const std::string error = read_error(path);
    INFO(error);
    CHECK(error.rfind(path + ": ", 0) == 0);
  }
  // A text file named .glb.
  const std::string text = (dir / "text.glb").string();
  REQUIRE(write_file_atomically(text, "{\"asset\": {\"version\": \"2.0\"}}").ok());
  CHECK(read_error(text).find("not a GLB file") != std::string::npos);
}

TEST_CASE("glTF reader: out-of-range indices, counts and offsets are errors, never a crash",
          "[gltf]") {
  Result<std::string> text = read_file_bytes(fixture("skinned.gltf"));
  REQUIRE(text.ok());
  const nlohmann::json original = nlohmann::json::parse(*text);
  // Each mutation breaks one reference or size; the reader must either cope or say what is
  // wrong, and whatever it reads must also write (the write-back path checks ranges too).
  std::vector<std::pair<std::string, nlohmann::json>> mutations;
  for (size_t i = 0; i < original["accessors"].size(); ++i) {
    const std::string a = "/accessors/" + std::to_string(i);
    mutations.push_back({a + "/count", 1000000000});
    mutations.push_back({a + "/byteOffset", 1000000});
    mutations.push_back({a + "/bufferView", 99});
    mutations.push_back({a + "/type", "MAT4"});
    mutations.push_back({a + "/componentType", 5125});
  }
  for (size_t i = 0; i < original["bufferViews"].size(); ++i) {
    const std::string v = "/bufferViews/" + std::to_string(i);
    mutations.push_back({v + "/byteOffset", 1000000});
    mutations.push_back({v + "/byteLength", 1000000});
    mutations.push_back({v + "/buffer", 3});
  }
  mutations.push_back({"/skins/0/joints/1", 99});
  mutations.push_back({"/skins/0/inverseBindMatrices", 99});
  mutations.push_back({"/nodes/0/children/0", 99});
  mutations.push_back({"/nodes/2/children/0", 1});
  mutations.push_back({"/nodes/4/skin", 5});
  mutations.push_back({"/nodes/1/rotation", nlohmann::json::array({0, 0, 0, 0})});
  mutations.push_back({"/nodes/1/translation", nlohmann::json::array({1, 2})});
  mutations.push_back({"/meshes/0/primitives/0/attributes/POSITION", 99});
  mutations.push_back({"/animations/0/channels/0/target/node", 99});
  mutations.push_back({"/animations/0/samplers/0/input", 99});
  mutations.push_back({"/animations/0/samplers/0/output", 0});
  mutations.push_back({"/buffers/0/byteLength", 1000000});
  const fs::path dir = temp_dir("gltf-mutations");
  int errors = 0;
  for (size_t m = 0; m < mutations.size(); ++m) {
    nlohmann::json doc = original;
    doc[nlohmann::json::json_pointer(mutations[m].first)] = mutations[m].second;
    const std::string path = (dir / ("mutation_" + std::to_string(m) + ".gltf")).string();
    REQUIRE(write_file_atomically(path, doc.dump()).ok());
    INFO(mutations[m].first << " = " << mutations[m].second.dump());
    Result<Clip> clip = GltfReader::read_file(path);
    if (!clip.ok()) {
      INFO(clip.error());
      CHECK(clip.error().rfind(path + ": ", 0) == 0);
      ++errors;
      continue;
    }
    const std::string out = (dir / ("mutation_" + std::to_string(m) + "_out.glb")).string();
    const Status written = GltfWriter::write_file(*clip, out);
    if (!written.ok()) CHECK(written.error().rfind(out + ": ", 0) == 0);
  }
  // Most of them break data the reader needs.
  CHECK(errors > static_cast<int>(mutations.size()) / 2);
}

TEST_CASE("glTF reader: bad options are errors", "[gltf]") {
  ReadOptions missing_animation;
  missing_animation.animation_index = 2;
  CHECK(read_error(fixture("skinned.gltf"), missing_animation)
            .find("animation 2 does not exist (the file has 2)") != std::string::npos);
  ReadOptions negative_rate;
  negative_rate.sample_fps = -30.0;
  CHECK(read_error(fixture("skinned.gltf"), negative_rate).find("sample rate") !=
        std::string::npos);
}

// ---------------------------------------------------------------------------------------
// Untrusted files (issue 16): nothing read outside the glTF's folder, no crash, no hang

namespace {

constexpr const char* kSecret = "TOP SECRET 1234567";

// Two nodes, and one image and/or buffer naming `uri`.
std::string gltf_naming(const std::string& image_uri, const std::string& buffer_uri = "") {
  nlohmann::json doc = {
      {"asset", {{"version", "2.0"}}},
      {"nodes",
       {{{"name", "hips"}, {"children", {1}}}, {{"name", "spine"}, {"translation", {0, 0.5, 0}}}}},
      {"scenes", {{{"nodes", {0}}}}},
      {"scene", 0}};
  if (!image_uri.empty()) {
    doc["images"] = {{{"uri", image_uri}}, {{"uri", "data:image/png;base64,iVBORw0KGgo="}}};
    doc["textures"] = {{{"source", 0}}, {{"source", 1}}};
    doc["materials"] = {{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 1}}}}}}};
  }
  if (!buffer_uri.empty()) doc["buffers"] = {{{"uri", buffer_uri}, {"byteLength", 18}}};
  return doc.dump();
}

// A folder "case/" holding the glTF, beside a secret file outside it.
struct Sandbox {
  fs::path root, folder, secret;
  explicit Sandbox(const std::string& tag)
      : root(temp_dir(tag)), folder(root / "case"), secret(root / "secret.bin") {
    fs::create_directories(folder);
    std::ofstream(secret) << kSecret;
  }
  std::string write(const std::string& name, const std::string& text) const {
    const std::string path = (folder / name).string();
    REQUIRE(write_file_atomically(path, text).ok());
    return path;
  }
};

bool contains_secret(const std::string& path) {
  Result<std::string> bytes = read_file_bytes(path);
  REQUIRE(bytes.ok());
  return bytes->find(kSecret) != std::string::npos;
}

}  // namespace

TEST_CASE("glTF reader: a buffer outside the glTF's folder is an error that reveals nothing",
          "[gltf][untrusted]") {
  const Sandbox box("gltf-outside-buffer");
  fs::create_symlink(box.secret, box.folder / "link.bin");
  struct Case {
    std::string uri, problem;
  };
  const Case cases[] = {
      {"../secret.bin", "leads outside the glTF's folder"},
      {"..%2Fsecret.bin", "leads outside the glTF's folder"},  // decoded by tinygltf first
      {"sub/../../secret.bin", "leads outside the glTF's folder"},
      {box.secret.string(), "is an absolute path"},
      {"file://" + box.secret.string(), "has a URI scheme"},
      {"link.bin", "leads outside the glTF's folder"},  // a symlink out of the folder
      {"~/secret.bin", "File not found"},               // no '~' expansion
  };
  for (const Case& c : cases) {
    const std::string path = box.write("x.gltf", gltf_naming("", c.uri));
    const std::string error = read_error(path);
    INFO(c.uri << " -> " << error);
    CHECK(error.rfind(path + ": ", 0) == 0);
    CHECK(error.find(c.problem) != std::string::npos);
    CHECK(error.find("18") == std::string::npos);  // not even the outside file's size
  }
  // Shell words are not expanded (tinygltf's default path expansion uses wordexp).
  const fs::path marker = box.root / "expanded";
  const std::string shell = box.write(
      "shell.gltf",
      gltf_naming("", "$(touch " + marker.string() + ")`touch " + marker.string() + "`.bin"));
  CHECK_FALSE(GltfReader::read_file(shell).ok());
  CHECK_FALSE(fs::exists(marker));
  // Inside the folder, through a symlink that stays inside, it is read.
  fs::create_directories(box.folder / "data");
  std::ofstream(box.folder / "data" / "inside.bin") << kSecret;
  fs::create_symlink(box.folder / "data" / "inside.bin", box.folder / "inside_link.bin");
  for (const char* uri : {"data/inside.bin", "inside_link.bin", "data/../data/inside.bin"}) {
    INFO(uri);
    read_ok(box.write("in.gltf", gltf_naming("", uri)));
  }
}

TEST_CASE("glTF reader and writer: an image outside the folder is left out with a warning",
          "[gltf][untrusted]") {
  const Sandbox box("gltf-outside-image");
  for (const std::string& uri :
       {std::string("../secret.bin"), std::string("../../../../../../..") + box.secret.string(),
        box.secret.string(), "file://" + box.secret.string()}) {
    INFO(uri);
    const std::string path = box.write("traversal.gltf", gltf_naming(uri));
    std::vector<std::string> warnings;
    ReadOptions options;
    options.warnings = &warnings;
    const Clip clip = read_ok(path, options);
    REQUIRE(warnings.size() == 1);
    CHECK(warnings[0].rfind(path + ": image 0 left out: uri '", 0) == 0);
    for (const char* name : {"out.glb", "out.gltf"}) {
      const std::string out = (box.root / name).string();
      REQUIRE(GltfWriter::write_file(clip, out).ok());
      CHECK_FALSE(contains_secret(out));
      const nlohmann::json doc = document_json(out);
      CHECK(doc["images"].size() == 1);  // the data: image stays
      CHECK(doc["textures"][0].count("source") == 0);
      CHECK(doc["textures"][1]["source"] == 0);
      if (validator_available()) check_validates(out);
    }
  }
  // An image inside the folder is kept, bytes and all.
  std::ofstream(box.folder / "skin.png") << "\x89PNG" << kSecret;
  std::vector<std::string> warnings;
  ReadOptions options;
  options.warnings = &warnings;
  const Clip inside = read_ok(box.write("inside.gltf", gltf_naming("skin.png")), options);
  CHECK(warnings.empty());
  const std::string out = (box.root / "inside.glb").string();
  REQUIRE(GltfWriter::write_file(inside, out).ok());
  CHECK(contains_secret(out));
}

// Found by fuzz_gltf: finite keys of a CUBICSPLINE whose tangents, scaled by a long key
// interval, overflow a float gave an infinite translation; the clip was accepted, and the file
// our writer made from it did not read back ("value of key 1 is not finite").
TEST_CASE("glTF reader: a spline that overflows between finite keys is an error",
          "[gltf][untrusted]") {
  const fs::path dir = temp_dir("gltf-spline-overflow");
  // Times 0 and 10 s; per key: in-tangent, value, out-tangent (VEC3). 10 x 3e38 is infinite.
  const float data[] = {0, 10, 0, 0, 0, 0, 0, 0, 3e38f, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  {
    std::ofstream bin(dir / "spline.bin", std::ios::binary);
    bin.write(reinterpret_cast<const char*>(data), sizeof(data));
  }
  const std::string path = (dir / "spline.gltf").string();
  REQUIRE(write_file_atomically(path, R"({"asset": {"version": "2.0"},
    "nodes": [{"name": "root", "children": [1]}, {"name": "spine"}],
    "buffers": [{"byteLength": 80, "uri": "spline.bin"}],
    "bufferViews": [{"buffer": 0, "byteLength": 8}, {"buffer": 0, "byteOffset": 8, "byteLength": 72}],
    "accessors": [
      {"bufferView": 0, "componentType": 5126, "count": 2, "type": "SCALAR", "min": [0], "max": [10]},
      {"bufferView": 1, "componentType": 5126, "count": 6, "type": "VEC3"}],
    "animations": [{"samplers": [{"input": 0, "output": 1, "interpolation": "CUBICSPLINE"}],
      "channels": [{"sampler": 0, "target": {"node": 1, "path": "translation"}}]}]})")
              .ok());
  CHECK(read_error(path) == path + ": translation of joint 'spine' at frame 1 is not finite");
}

TEST_CASE("glTF reader: finite values whose world positions leave the float range are an error",
          "[gltf][untrusted]") {
  const fs::path dir = temp_dir("gltf-world-overflow");
  // A root turned 45 degrees about x and a child 'spine' offset by `offset`; a grandchild
  // 'head' offset by `head` under a 'spine' scaled by `scale`.
  const auto file = [&](const std::string& name, const std::string& offset,
                        const std::string& scale, const std::string& head) {
    const std::string path = (dir / name).string();
    REQUIRE(write_file_atomically(path, R"({"asset": {"version": "2.0"}, "nodes": [
      {"name": "root", "rotation": [0.38268343, 0, 0, 0.92387953], "children": [1]},
      {"name": "spine", "translation": )" + offset +
                                            R"(, "scale": )" + scale + R"(, "children": [2]},
      {"name": "head", "translation": )" + head +
                                            "}]}")
                .ok());
    return path;
  };
  // Each number is a float, but turned by 45 degrees (0, 3e38, 3e38) is (0, 0, 4.2e38).
  const std::string turned = file("turned.gltf", "[0, 3e38, 3e38]", "[1, 1, 1]", "[0, 1, 0]");
  CHECK(read_error(turned) ==
        turned +
            ": world position of joint 'spine' at frame 0 is not finite (its translations "
            "or scales, with its parents', are too large)");
  // A scale of 1e20 on a child 1e20 away: 1e40 m.
  const std::string scaled = file("scaled.gltf", "[0, 1, 0]", "[1e20, 1e20, 1e20]", "[0, 1e20, 0]");
  CHECK(read_error(scaled).find(scaled + ": world position of joint 'head' at frame 0 is not "
                                         "finite") == 0);
  // Large but within the float range: read, and the positions are what they should be.
  const std::string large = file("large.gltf", "[0, 1e30, 1e30]", "[1, 1, 1]", "[0, 1, 0]");
  const Clip clip = read_ok(large);
  const glm::vec3 spine = world_position(clip, 0, "spine");
  CHECK(std::abs(spine.z / 1.41421356e30f - 1.0f) < 1e-5f);
  CHECK(std::abs(spine.y) < 1e25f);

  // The fuzz_gltf input that found it (kept as a seed): a CUBICSPLINE translation of 'spine'
  // with keys near FLT_MAX under the rotated 'Armature'. Its round trip gave NaN positions.
  const std::string seed =
      (source_dir() / "tests/fuzz/seeds/gltf/finding_world_overflow.glb").string();
  CHECK(read_error(seed) ==
        seed +
            ": world position of joint 'spine' at frame 0 is not finite (its translations or "
            "scales, with its parents', are too large)");
}

TEST_CASE("glTF reader: deep nesting, huge node counts and FIFOs are refused, never a crash",
          "[gltf][untrusted]") {
  const fs::path dir = temp_dir("gltf-limits");
  // extras nested 100k levels deep: refused before tinygltf recurses into them.
  std::string deep = R"({"asset":{"version":"2.0"},"nodes":[{"name":"a"}],"extras":)";
  deep += std::string(100'000, '[') + std::string(100'000, ']') + "}";
  const std::string deep_path = (dir / "deep.gltf").string();
  REQUIRE(write_file_atomically(deep_path, deep).ok());
  CHECK(read_error(deep_path).find("nested more than 128 levels deep") != std::string::npos);
  CHECK_FALSE(GltfReader::animation_names(deep_path).ok());
  // Brackets inside strings do not count.
  std::string brackets = R"({"asset":{"version":"2.0"},"nodes":[{"name":")";
  brackets += std::string(1000, '[') + R"("}]})";
  const std::string brackets_path = (dir / "brackets.gltf").string();
  REQUIRE(write_file_atomically(brackets_path, brackets).ok());
  CHECK(read_ok(brackets_path).skeleton.names[0] == std::string(1000, '['));

  // A chain of nodes: 10000 joints read (hashed names, linear layout), 10001 are refused.
  auto chain = [&](int n) {
    nlohmann::json nodes = nlohmann::json::array();
    for (int i = 0; i < n; ++i) {
      nlohmann::json node = {{"name", "j"}, {"translation", {0, 0.01, 0}}};  // one name for all
      if (i + 1 < n) node["children"] = {i + 1};
      nodes.push_back(node);
    }
    const std::string path = (dir / ("chain_" + std::to_string(n) + ".gltf")).string();
    REQUIRE(write_file_atomically(
                path, nlohmann::json{{"asset", {{"version", "2.0"}}}, {"nodes", nodes}}.dump())
                .ok());
    return path;
  };
  const Clip longest = read_ok(chain(kMaxJoints));
  CHECK(longest.num_joints() == kMaxJoints);
  CHECK(longest.skeleton.names[9999] == "j_9999");
  CHECK(read_error(chain(kMaxJoints + 1)).find("10001 joints, more than the 10000") !=
        std::string::npos);
  // A skin over a long chain: the layout is linear in the nodes too.
  {
    nlohmann::json doc = nlohmann::json::parse(*read_file_bytes(chain(kMaxJoints)));
    nlohmann::json joints = nlohmann::json::array();
    for (int i = 0; i < kMaxJoints; ++i) joints.push_back(kMaxJoints - 1 - i);
    doc["skins"] = {{{"joints", joints}}};
    const std::string path = (dir / "skinned_chain.gltf").string();
    REQUIRE(write_file_atomically(path, doc.dump()).ok());
    CHECK(read_ok(path).num_joints() == kMaxJoints);
  }

  const std::string fifo = (dir / "x.glb").string();
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  CHECK(read_error(fifo).find("is not a regular file") != std::string::npos);
  CHECK(GltfReader::animation_names(fifo).error().find("is not a regular file") !=
        std::string::npos);
}

// ---------------------------------------------------------------------------------------
// Values

TEST_CASE("glTF reader: skeleton from the skin, animations listed by name", "[gltf]") {
  Result<std::vector<std::string>> names = GltfReader::animation_names(fixture("skinned.gltf"));
  REQUIRE(names.ok());
  CHECK(*names == std::vector<std::string>{"walk", "animation_1"});

  const Clip clip = read_ok(fixture("skinned.gltf"));
  CHECK(clip.name == "walk");
  CHECK(clip.skeleton.names == std::vector<std::string>{"hips", "spine", "head"});
  CHECK(clip.skeleton.parents == std::vector<int>{kNoParent, 0, 1});
  CHECK(clip.source.format == SourceFormat::kGltf);
  CHECK(clip.source.gltf_joint_nodes == std::vector<int>{1, 2, 3});
  CHECK(clip.source.gltf_document != nullptr);
  CHECK(clip.fps == 30.0);
  CHECK(clip.num_frames() == 31);        // 1 s at 30 fps, both ends
  CHECK(clip.has_local_translations());  // the spine's CUBICSPLINE translation
  CHECK(clip.validate().empty());
}

TEST_CASE("glTF reader: LINEAR, STEP and CUBICSPLINE channels sampled at 30 fps", "[gltf]") {
  const Clip clip = read_ok(fixture("skinned.gltf"));
  // Armature (above the skeleton, folded into hips): translation (1,0,0), 90 deg about +X,
  // which maps local (x, y, z) to (x + 1, -z, y).
  // Frame 0: hips (0,1,0), spine +(0,0.5,0), head +(0,0.25,0).
  CHECK(glm::length(world_position(clip, 0, "hips") - glm::vec3(1, 0, 1)) < kTolerance);
  CHECK(glm::length(world_position(clip, 0, "spine") - glm::vec3(1, 0, 1.5f)) < kTolerance);
  CHECK(glm::length(world_position(clip, 0, "head") - glm::vec3(1, 0, 1.75f)) < kTolerance);
  // Frame 12 (0.4 s): hips LINEAR x = 0.8; spine CUBICSPLINE x at u = 0.4:
  // h10 - h11 = (u^3 - 2u^2 + u) - (u^3 - u^2) = u - u^2 = 0.24; STEP rotation still identity.
  CHECK(glm::length(world_position(clip, 12, "hips") - glm::vec3(1.8f, 0, 1)) < kTolerance);
  CHECK(glm::length(world_position(clip, 12, "spine") - glm::vec3(2.04f, 0, 1.5f)) < kTolerance);
  CHECK(glm::length(world_position(clip, 12, "head") - glm::vec3(2.04f, 0, 1.75f)) < kTolerance);
  // Frame 15 (0.5 s): hips x = 1; spine x = 0.25 and its STEP key (90 deg about +Z) starts,
  // turning the head's offset (0,0.25,0) into (-0.25,0,0).
  CHECK(glm::length(world_position(clip, 15, "hips") - glm::vec3(2, 0, 1)) < kTolerance);
  CHECK(glm::length(world_position(clip, 15, "spine") - glm::vec3(2.25f, 0, 1.5f)) < kTolerance);
  CHECK(glm::length(world_position(clip, 15, "head") - glm::vec3(2, 0, 1.5f)) < kTolerance);
  // The head's second key is stored with a flipped sign; aligned, halfway is 45 deg about +Y
  // (not the long way round).
  const glm::quat head_half = clip.rotations(15)[2];
  CHECK(same_rotation(head_half, glm::angleAxis(glm::radians(45.0f), glm::vec3(0, 1, 0))) >
        1 - kTolerance);
  // Frame 30 (1 s): every channel at its last key.
  CHECK(glm::length(world_position(clip, 30, "hips") - glm::vec3(3, 0, 1)) < kTolerance);
  CHECK(glm::length(world_position(clip, 30, "spine") - glm::vec3(3, 0, 1.5f)) < kTolerance);
  // Rotations are unit and continuous in sign from frame to frame.
  for (int f = 1; f < clip.num_frames(); ++f) {
    for (int j = 0; j < clip.num_joints(); ++j) {
      CHECK(glm::dot(clip.rotations(f)[j], clip.rotations(f - 1)[j]) >= 0.0f);
    }
  }
}

TEST_CASE("glTF reader: the second animation, and another sample rate", "[gltf]") {
  ReadOptions second;
  second.animation_index = 1;
  const Clip clip = read_ok(fixture("skinned.gltf"), second);
  CHECK(clip.name == "animation_1");
  CHECK(clip.num_frames() == 61);  // 2 s
  // Frame 30 (1 s): hips turned 45 deg about +Y, under the Armature's 90 deg about +X.
  const glm::quat expected = glm::angleAxis(glm::radians(90.0f), glm::vec3(1, 0, 0)) *
                             glm::angleAxis(glm::radians(45.0f), glm::vec3(0, 1, 0));
  CHECK(same_rotation(clip.rotations(30)[0], expected) > 1 - kTolerance);
  // Only the hips turn here, about their own +Y axis, along which spine and head sit.
  CHECK(glm::length(world_position(clip, 30, "hips") - glm::vec3(1, 0, 1)) < kTolerance);
  CHECK(glm::length(world_position(clip, 30, "spine") - glm::vec3(1, 0, 1.5f)) < kTolerance);
  CHECK(glm::length(world_position(clip, 30, "head") - glm::vec3(1, 0, 1.75f)) < kTolerance);

  ReadOptions ten_fps;
  ten_fps.sample_fps = 10.0;
  const Clip slow = read_ok(fixture("skinned.gltf"), ten_fps);
  CHECK(slow.fps == 10.0);
  CHECK(slow.num_frames() == 11);
  CHECK(glm::length(world_position(slow, 4, "hips") - glm::vec3(1.8f, 0, 1)) < kTolerance);
}

TEST_CASE("glTF reader: .glb and external .bin buffers read like embedded ones", "[gltf]") {
  const Clip embedded = read_ok(fixture("skinned.gltf"));
  for (const char* name : {"skinned.glb", "skinned_external.gltf"}) {
    INFO(name);
    const Clip other = read_ok(fixture(name));
    CHECK(other.skeleton.names == embedded.skeleton.names);
    CHECK(max_joint_distance_units(embedded, other) < kTolerance);
  }
}

TEST_CASE("glTF reader: without a skin the skeleton is the node tree", "[gltf]") {
  const Clip clip = read_ok(fixture("node_tree.gltf"));
  CHECK(clip.skeleton.names == std::vector<std::string>{"root", "child", "tip"});
  CHECK(clip.num_frames() == 31);
  // child turns 0 -> 90 deg about +X over 1 s; at 0.5 s the tip (0,1,0) below it is at
  // (0, cos 45, sin 45) from the child at (0,3,0).
  const float h = std::sqrt(0.5f);
  CHECK(glm::length(world_position(clip, 15, "tip") - glm::vec3(0, 3 + h, h)) < kTolerance);
  CHECK(glm::length(world_position(clip, 30, "tip") - glm::vec3(0, 3, 1)) < kTolerance);
}

}  // namespace styleerd
