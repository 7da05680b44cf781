// Tests of core/io/gltf/gltf_writer.cpp (GltfWriter), with the Khronos validator and real files of
// other tools.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <catch2/catch.hpp>

#include "core/io/bvh_reader.h"
#include "core/io/bvh_writer.h"
#include "tests/core/io/gltf/gltf_test_support.h"
#include "tests/core/io/round_trip.h"

namespace styleerd {

namespace fs = std::filesystem;
using namespace test;

// ---------------------------------------------------------------------------------------
// Invalid input first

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

TEST_CASE("glTF writer: a name that is not UTF-8 is refused, naming the file it came from",
          "[gltf][untrusted]") {
  const fs::path dir = temp_dir("gltf-writer-utf8");
  const std::string out = (dir / "out.glb").string();
  Clip clip = read_ok(fixture("skinned.gltf"));
  clip.skeleton.names[1] =
      "H\xe9"
      "ad";  // Latin-1 from an old BVH exporter
  const Status status = GltfWriter::write_file(clip, out);
  CHECK_THAT(status.error(), Catch::StartsWith(fixture("skinned.gltf") + ": clip '"));
  CHECK_THAT(status.error(),
             Catch::EndsWith("joint name 'H\\xe9ad' is not valid UTF-8, which glTF requires (" +
                             out + " not written)"));
  CHECK_FALSE(fs::exists(out));
}

// ---------------------------------------------------------------------------------------
// Values

// Found by fuzz_gltf: tinygltf writes a node with no property at all (here a joint with no
// name, transform or children, and a node that is not a joint) and a scene without nodes as
// `null`, which glTF forbids and the reader refused ("`nodes' does not contain an JSON
// object"), so `convert` wrote a file it could not read back.
TEST_CASE("glTF writer: elements with only default values are written as {} and read back",
          "[gltf][untrusted]") {
  const fs::path dir = temp_dir("gltf-writer-empty-elements");
  const std::string in = (dir / "in.gltf").string();
  REQUIRE(write_file_atomically(in,
                                R"({"asset": {"version": "2.0"}, "scene": 0,
    "scenes": [{"nodes": [0]}, {}],
    "nodes": [{"name": "root", "children": [1, 2]}, {"name": "tip", "translation": [0, 1, 0]},
              {}, {"bufferView": 1, "type": "VEC4"}]})")
              .ok());
  const Clip clip = read_ok(in);
  REQUIRE(clip.num_joints() == 3);
  CHECK(clip.skeleton.names[2] == "node_2");
  for (const char* name : {"out.glb", "out.gltf"}) {
    INFO(name);
    const std::string out = (dir / name).string();
    REQUIRE(GltfWriter::write_file(clip, out).ok());
    const nlohmann::json doc = document_json(out);
    REQUIRE(doc["nodes"].size() == 4);
    for (const nlohmann::json& node : doc["nodes"]) CHECK(node.is_object());
    CHECK(doc["scenes"][1] == nlohmann::json::object());
    const Clip again = read_ok(out);
    CHECK(round_trip_difference(clip, again).empty());
  }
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
  // Held in a variable: a range-for over a member of a temporary would dangle.
  const nlohmann::json fresh_doc = document_json(fresh);
  for (const nlohmann::json& channel : fresh_doc["animations"][0]["channels"]) {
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
