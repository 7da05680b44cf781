// Tests of core/io/gltf_file.cpp (GltfReader, GltfWriter) and of tools/validate_gltf.mjs.
// Fixtures: tests/data/gltf/, written by tests/data/gltf/make_fixtures.py (its docstring
// describes the animations the expected values below come from).
#include <sys/wait.h>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <catch2/catch.hpp>
#include <glm/gtc/quaternion.hpp>
#include <nlohmann/json.hpp>

#include "core/io/atomic_file.h"
#include "core/io/bvh_reader.h"
#include "core/io/bvh_writer.h"
#include "core/io/gltf_reader.h"
#include "core/io/gltf_writer.h"
#include "core/motion/forward_kinematics.h"
#include "tests/core/io/joint_distance.h"
#include "tests/test_paths.h"

namespace styleerd {
namespace {

namespace fs = std::filesystem;
using test::shared_data;
using test::temp_dir;
using test::test_data;

// Sampled values against hand-computed ones (float keys, float kinematics).
constexpr float kTolerance = 1e-5f;
// write -> read keeps every joint's world position within this, in the source's file units.
constexpr float kRoundTripUnits = 1e-3f;

std::string fixture(const std::string& name) { return test_data("gltf/" + name); }

Clip read_ok(const std::string& path, const ReadOptions& options = {}) {
  Result<Clip> clip = GltfReader::read_file(path, options);
  INFO(clip.error());
  REQUIRE(clip.ok());
  return std::move(clip).value();
}

std::string read_error(const std::string& path, const ReadOptions& options = {}) {
  Result<Clip> clip = GltfReader::read_file(path, options);
  REQUIRE_FALSE(clip.ok());
  return clip.error();
}

glm::vec3 world_position(const Clip& clip, int frame, const std::string& joint) {
  std::vector<glm::vec3> positions(clip.num_joints());
  std::vector<glm::quat> rotations(clip.num_joints());
  forward_kinematics(clip, frame, positions, rotations);
  const int j = clip.skeleton.find(joint);
  REQUIRE(j >= 0);
  return positions[j];
}

float same_rotation(const glm::quat& a, const glm::quat& b) { return std::abs(glm::dot(a, b)); }

using test::max_joint_distance_units;

// The JSON of a written .gltf, or the JSON chunk of a .glb.
nlohmann::json document_json(const std::string& path) {
  Result<std::string> bytes = read_file_bytes(path);
  REQUIRE(bytes.ok());
  std::string text = *bytes;
  if (text.compare(0, 4, "glTF") == 0) {
    REQUIRE(text.size() >= 20);
    uint32_t length = 0;
    std::memcpy(&length, text.data() + 12, 4);
    REQUIRE(20 + static_cast<size_t>(length) <= text.size());
    text = text.substr(20, length);
  }
  return nlohmann::json::parse(text);
}

// The Khronos validator through tools/validate_gltf.mjs, when Node.js and the npm package
// are installed (scripts/setup installs them).
struct ValidatorRun {
  bool available = false;
  int exit_code = -1;
  std::string output;
};

bool validator_available() {
  const fs::path package = fs::path(STYLEERD_SOURCE_DIR) / "tools/node_modules/gltf-validator";
  return fs::is_directory(package) && std::system("command -v node > /dev/null 2>&1") == 0;
}

ValidatorRun run_validator(const std::string& path) {
  ValidatorRun run;
  if (!validator_available()) return run;
  run.available = true;
  const std::string command =
      "node '" + std::string(STYLEERD_SOURCE_DIR) + "/tools/validate_gltf.mjs' '" + path + "' 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  REQUIRE(pipe != nullptr);
  std::array<char, 4096> buffer;
  for (size_t n; (n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0;) {
    run.output.append(buffer.data(), n);
  }
  const int status = pclose(pipe);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

#define SKIP_WITHOUT_VALIDATOR()                                                \
  do {                                                                          \
    if (!validator_available()) {                                               \
      WARN(                                                                     \
          "skipped: node or tools/node_modules/gltf-validator is missing (run " \
          "scripts/setup, or npm install in tools/)");                          \
      return;                                                                   \
    }                                                                           \
  } while (0)

void check_validates(const std::string& path) {
  const ValidatorRun run = run_validator(path);
  REQUIRE(run.available);
  INFO(run.output);
  CHECK(run.output.find(": 0 errors,") != std::string::npos);
  CHECK(run.exit_code == 0);
}

// Writes the clip as .gltf and .glb, checks both with the validator when present, reads them
// back at the clip's rate and checks world positions.
void check_gltf_round_trip(const Clip& clip, const std::string& tag) {
  const fs::path dir = temp_dir("gltf-" + tag);
  for (const char* ext : {".gltf", ".glb"}) {
    const std::string out = (dir / ("out" + std::string(ext))).string();
    INFO(out);
    const Status written = GltfWriter::write_file(clip, out);
    INFO(written.error());
    REQUIRE(written.ok());
    if (validator_available()) {
      check_validates(out);
    } else {
      WARN("validator not run on " << out << ": node or tools/node_modules/gltf-validator missing");
    }
    ReadOptions options;
    options.sample_fps = clip.fps;
    const Clip again = read_ok(out, options);
    CHECK(again.skeleton.names == clip.skeleton.names);
    CHECK(again.skeleton.parents == clip.skeleton.parents);
    CHECK(again.fps == clip.fps);
    CHECK(max_joint_distance_units(clip, again) < kRoundTripUnits);
  }
}

}  // namespace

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

TEST_CASE("glTF writer: invalid clips and paths are errors naming the file", "[gltf]") {
  const Clip clip = read_ok(fixture("skinned.gltf"));
  const fs::path dir = temp_dir("gltf-writer-errors");

  const std::string wrong_ext = (dir / "out.fbx").string();
  CHECK(GltfWriter::write_file(clip, wrong_ext).error().find(".gltf or .glb") != std::string::npos);

  const std::string out = (dir / "out.gltf").string();
  CHECK(GltfWriter::write_file(std::span<const Clip>(), out).error() ==
        out + ": nothing to write (no clips)");

  Clip empty = clip;
  empty.resize(0);
  CHECK(GltfWriter::write_file(empty, out).error().find("has no frames") != std::string::npos);

  Clip broken = clip;
  broken.local_rotations[0] = glm::quat(0, 0, 0, 0);
  CHECK(GltfWriter::write_file(broken, out).error().find("not a unit quaternion") !=
        std::string::npos);

  Clip other = clip;
  other.skeleton.names[2] = "neck";
  const std::vector<Clip> two = {clip, other};
  CHECK(GltfWriter::write_file(two, out).error().find("another skeleton") != std::string::npos);

  const std::string no_folder = (dir / "missing" / "out.glb").string();
  CHECK(GltfWriter::write_file(clip, no_folder).error().find("does not exist") !=
        std::string::npos);
  CHECK_FALSE(fs::exists(out));
}

TEST_CASE("glTF writer: a failed write leaves an existing file untouched", "[gltf]") {
  const fs::path dir = temp_dir("gltf-writer-atomic");
  const std::string out = (dir / "keep.glb").string();
  REQUIRE(write_file_atomically(out, "previous").ok());
  Clip empty = read_ok(fixture("skinned.gltf"));
  empty.resize(0);
  CHECK_FALSE(GltfWriter::write_file(empty, out).ok());
  CHECK(*read_file_bytes(out) == "previous");
  CHECK(std::distance(fs::directory_iterator(dir), fs::directory_iterator()) == 1);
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

TEST_CASE("glTF writer: write -> read keeps joints, skin, meshes and materials", "[gltf]") {
  for (int animation : {0, 1}) {
    ReadOptions options;
    options.animation_index = animation;
    const Clip clip = read_ok(fixture("skinned.gltf"), options);
    check_gltf_round_trip(clip, "skinned-" + std::to_string(animation));
  }
  const Clip clip = read_ok(fixture("skinned.gltf"));
  const fs::path dir = temp_dir("gltf-write-back");
  for (const char* name : {"back.gltf", "back.glb"}) {
    const std::string out = (dir / name).string();
    REQUIRE(GltfWriter::write_file(clip, out).ok());
    const nlohmann::json doc = document_json(out);
    CHECK(doc["meshes"].size() == 1);
    CHECK(doc["materials"].size() == 1);
    CHECK(doc["skins"].size() == 1);
    CHECK(doc["nodes"][4]["skin"] == 0);  // the skinned triangle stays skinned
    CHECK(doc["nodes"][4]["mesh"] == 0);
    CHECK(doc["animations"].size() == 1);  // the source's animations are replaced by the clip
    CHECK(doc["buffers"].size() == 1);
    // Keys at t = k / fps from 0.
    const int input = doc["animations"][0]["samplers"][0]["input"];
    CHECK(doc["accessors"][input]["count"] == 31);
    CHECK(doc["accessors"][input]["min"][0] == 0.0);
    CHECK(std::abs(doc["accessors"][input]["max"][0].get<double>() - 1.0) < 1e-6);
  }
}

TEST_CASE("glTF writer: a write-back keeps morph weights and props the clip does not carry",
          "[gltf]") {
  const Clip clip = read_ok(fixture("morph_prop.gltf"));
  REQUIRE(clip.num_joints() == 2);  // hips, spine: body and lamp are not joints
  const fs::path dir = temp_dir("gltf-morph-prop");
  for (const char* name : {"back.gltf", "back.glb"}) {
    const std::string out = (dir / name).string();
    REQUIRE(GltfWriter::write_file(clip, out).ok());
    const nlohmann::json doc = document_json(out);
    REQUIRE(doc["animations"].size() == 1);
    const nlohmann::json& animation = doc["animations"][0];
    int weights = 0, lamp = 0;
    for (const nlohmann::json& channel : animation["channels"]) {
      const int node = channel["target"]["node"];
      const std::string path = channel["target"]["path"];
      const nlohmann::json& sampler = animation["samplers"][channel["sampler"].get<int>()];
      const nlohmann::json& input = doc["accessors"][sampler["input"].get<int>()];
      const nlohmann::json& output = doc["accessors"][sampler["output"].get<int>()];
      if (path == "weights") {
        ++weights;
        CHECK(doc["nodes"][node]["name"] == "body");
        CHECK(input["count"] == 3);  // the source's own keys, not resampled
        CHECK(output["count"] == 3);
        CHECK(std::abs(input["max"][0].get<double>() - 1.0) < 1e-6);
      } else if (doc["nodes"][node]["name"] == "lamp") {
        ++lamp;
        CHECK(path == "translation");
        CHECK(input["count"] == 2);
        CHECK(output["type"] == "VEC3");
      } else {
        // Everything else animates a joint.
        CHECK((doc["nodes"][node]["name"] == "hips" || doc["nodes"][node]["name"] == "spine"));
      }
    }
    CHECK(weights == 1);
    CHECK(lamp == 1);
    CHECK(doc["meshes"][0]["primitives"][0]["targets"].size() == 1);
    // Read again: the joints still move as before.
    const Clip again = read_ok(out);
    CHECK(again.num_frames() == clip.num_frames());
    CHECK(max_joint_distance_units(clip, again) < 1e-5);
    if (validator_available()) {
      const ValidatorRun run = run_validator(out);
      INFO(run.output);
      CHECK(run.output.find(": 0 errors,") != std::string::npos);
    }
  }
  // A clip from elsewhere (a BVH, or retargeted) carries none of them: written fresh.
  Clip other = clip;
  other.source = ClipSource{};
  const std::string fresh = (dir / "fresh.gltf").string();
  REQUIRE(GltfWriter::write_file(other, fresh).ok());
  for (const nlohmann::json& channel : document_json(fresh)["animations"][0]["channels"]) {
    CHECK(channel["target"]["path"] != "weights");
  }
}

TEST_CASE("glTF reader and writer: metres_per_unit scales lengths and is undone on write-back",
          "[gltf]") {
  ReadOptions centimetres;
  centimetres.metres_per_unit = 0.01f;
  const Clip clip = read_ok(fixture("skinned.gltf"), centimetres);
  CHECK(clip.source.metres_per_unit == 0.01f);
  CHECK(glm::length(world_position(clip, 0, "hips") - glm::vec3(0.01f, 0, 0.01f)) < kTolerance);
  CHECK(glm::length(world_position(clip, 15, "head") - glm::vec3(0.02f, 0, 0.015f)) < kTolerance);
  const fs::path dir = temp_dir("gltf-units");
  const std::string out = (dir / "cm.gltf").string();
  REQUIRE(GltfWriter::write_file(clip, out).ok());
  // Written in the file's unit again, so the meshes still fit the joints.
  const nlohmann::json doc = document_json(out);
  const nlohmann::json& spine = doc["nodes"][2]["translation"];
  CHECK(std::abs(spine[1].get<double>() - 0.5) < 1e-6);
  const Clip again = read_ok(out, centimetres);
  CHECK(max_joint_distance_units(clip, again) < kRoundTripUnits);
}

TEST_CASE("glTF writer: clips from elsewhere get nodes, a skin and one animation each", "[gltf]") {
  Clip walk;
  walk.name = "walk";
  walk.fps = 24.0;
  walk.skeleton.add_joint("pelvis", kNoParent, {0, 0.9f, 0});
  walk.skeleton.add_joint("thigh", 0, {0.1f, -0.05f, 0}, glm::angleAxis(0.3f, glm::vec3(0, 0, 1)));
  walk.skeleton.add_joint("shin", 1, {0, -0.45f, 0}, glm::quat(1, 0, 0, 0), glm::vec3(1.2f));
  walk.local_translations.assign(10 * 3, glm::vec3(0));
  walk.resize(10);
  for (int f = 0; f < 10; ++f) {
    walk.root_translations[f] = {0.05f * f, 0.9f, 0};
    walk.rotations(f)[1] = glm::angleAxis(0.1f * f, glm::vec3(1, 0, 0));
    walk.rotations(f)[2] = glm::angleAxis(-0.2f * f, glm::vec3(1, 0, 0));
    walk.local_translations[f * 3 + 0] = walk.root_translations[f];
    walk.local_translations[f * 3 + 1] = {0.1f, -0.05f, 0.01f * f};  // animated offset
    walk.local_translations[f * 3 + 2] = {0, -0.45f, 0};
  }
  REQUIRE(walk.validate().empty());
  Clip turn = walk;
  turn.name = "turn";
  turn.resize(5);
  for (int f = 0; f < 5; ++f) {
    turn.rotations(f)[0] = glm::angleAxis(0.5f * f, glm::vec3(0, 1, 0));
  }
  check_gltf_round_trip(walk, "fresh");

  const fs::path dir = temp_dir("gltf-fresh-two");
  const std::string out = (dir / "two.gltf").string();
  const std::vector<Clip> clips = {walk, turn};
  REQUIRE(GltfWriter::write_file(clips, out).ok());
  Result<std::vector<std::string>> names = GltfReader::animation_names(out);
  REQUIRE(names.ok());
  CHECK(*names == std::vector<std::string>{"walk", "turn"});
  // The frame rate is stored with each animation, so the default read keeps 24 fps.
  const Clip walk_again = read_ok(out);
  CHECK(walk_again.fps == 24.0);
  CHECK(max_joint_distance_units(walk, walk_again) < kRoundTripUnits);
  ReadOptions second;
  second.animation_index = 1;
  const Clip turn_again = read_ok(out, second);
  CHECK(turn_again.num_frames() == 5);
  CHECK(max_joint_distance_units(turn, turn_again) < kRoundTripUnits);
  const nlohmann::json doc = document_json(out);
  CHECK(doc["skins"].size() == 1);
  CHECK(doc["skins"][0]["joints"].size() == 3);
  CHECK(doc["accessors"][doc["skins"][0]["inverseBindMatrices"].get<int>()]["count"] == 3);
  if (validator_available()) check_validates(out);
}

// ---------------------------------------------------------------------------------------
// The Khronos validator

TEST_CASE("validate_gltf.mjs: accepts our fixtures and rejects broken files", "[gltf][validator]") {
  SKIP_WITHOUT_VALIDATOR();
  check_validates(fixture("skinned.gltf"));
  check_validates(fixture("skinned.glb"));
  const ValidatorRun bad = run_validator(fixture("accessor_beyond_buffer.gltf"));
  INFO(bad.output);
  CHECK(bad.exit_code == 1);
  CHECK(bad.output.find(": 0 errors,") == std::string::npos);
  const ValidatorRun missing = run_validator(fixture("no_such_file.glb"));
  CHECK(missing.exit_code == 2);
}

// ---------------------------------------------------------------------------------------
// Real files of other tools

TEST_CASE("glTF: the interchange glTF files survive import -> export -> import", "[gltf][shared]") {
  SKIP_WITHOUT_SHARED_DATA("interchange");
  const struct {
    const char* file;
    int joints;
  } files[] = {{"CesiumMan.gltf", 19}, {"RiggedSimple.gltf", 2}, {"RiggedFigure.gltf", 19}};
  for (const auto& f : files) {
    const std::string path = (shared_data() / "interchange" / f.file).string();
    INFO(path);
    const Clip clip = read_ok(path);
    CHECK(clip.num_joints() == f.joints);
    CHECK(clip.num_frames() > 1);
    check_gltf_round_trip(clip, fs::path(f.file).stem().string());
    // Written back skinned: meshes, materials, images and the skin come along.
    const fs::path dir = temp_dir("gltf-interchange-doc");
    const std::string out = (dir / "back.glb").string();
    REQUIRE(GltfWriter::write_file(clip, out).ok());
    const nlohmann::json source = document_json(path);
    const nlohmann::json written = document_json(out);
    for (const char* key : {"meshes", "materials", "skins", "images", "textures"}) {
      INFO(key);
      CHECK(written.value(key, nlohmann::json::array()).size() ==
            source.value(key, nlohmann::json::array()).size());
    }
  }
}

TEST_CASE("glTF: the interchange BVH files survive BVH -> glTF/GLB -> read", "[gltf][shared]") {
  SKIP_WITHOUT_SHARED_DATA("interchange");
  for (const char* file : {"neutral_01_000.bvh", "old_13_000.bvh", "strutting_01_000.bvh",
                           "131_01.bvh", "m21_walk.bvh"}) {
    const std::string path = (shared_data() / "interchange" / file).string();
    INFO(path);
    Result<Clip> clip = BvhReader::read_file(path);
    INFO(clip.error());
    REQUIRE(clip.ok());
    check_gltf_round_trip(*clip, fs::path(file).stem().string());
  }
}

TEST_CASE("glTF: the interchange glTF files survive glTF -> BVH -> glTF", "[gltf][shared]") {
  SKIP_WITHOUT_SHARED_DATA("interchange");
  for (const char* file : {"CesiumMan.gltf", "RiggedSimple.gltf", "RiggedFigure.gltf"}) {
    const std::string path = (shared_data() / "interchange" / file).string();
    INFO(path);
    const Clip clip = read_ok(path);
    const fs::path dir = temp_dir("gltf-to-bvh");
    const std::string bvh = (dir / "out.bvh").string();
    const Status written = BvhWriter::write_file(clip, bvh);
    INFO(written.error());
    REQUIRE(written.ok());
    ReadOptions options;
    options.metres_per_unit = clip.source.metres_per_unit;
    Result<Clip> again = BvhReader::read_file(bvh, options);
    INFO(again.error());
    REQUIRE(again.ok());
    CHECK(max_joint_distance_units(clip, *again) < kRoundTripUnits);
  }
}

TEST_CASE("glTF: a bandai2 BVH -> GLB -> validator -> BVH matches the original", "[gltf][shared]") {
  SKIP_WITHOUT_SHARED_DATA("bandai2");
  const std::string path =
      (shared_data() / "bandai2/test/dataset-2_raise-up-both-hands_active_003.bvh").string();
  Result<Clip> original = BvhReader::read_file(path);
  INFO(original.error());
  REQUIRE(original.ok());
  const fs::path dir = temp_dir("gltf-bandai2");
  const std::string glb = (dir / "take.glb").string();
  REQUIRE(GltfWriter::write_file(*original, glb).ok());
  if (validator_available()) check_validates(glb);
  const Clip from_glb = read_ok(glb);  // 30 fps is stored in the file
  CHECK(from_glb.num_frames() == original->num_frames());
  const std::string bvh = (dir / "take.bvh").string();
  REQUIRE(BvhWriter::write_file(from_glb, bvh).ok());
  // glTF is metres, so the BVH written from it is in metres too.
  ReadOptions options;
  options.metres_per_unit = from_glb.source.metres_per_unit;
  Result<Clip> again = BvhReader::read_file(bvh, options);
  INFO(again.error());
  REQUIRE(again.ok());
  CHECK(again->num_frames() == original->num_frames());
  CHECK(max_joint_distance_units(*original, *again) < kRoundTripUnits);
}

}  // namespace styleerd
