// Helpers shared by the glTF reader and writer tests: fixtures, reading, the written JSON and
// the Khronos validator (tools/validate_gltf.mjs).
// Fixtures: tests/data/gltf/, written by tests/data/gltf/make_fixtures.py (its docstring
// describes the animations the expected values in the tests come from).
#pragma once

#include <sys/wait.h>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <glm/gtc/quaternion.hpp>
#include <nlohmann/json.hpp>

#include "core/io/atomic_file.h"
#include "core/io/gltf/gltf_reader.h"
#include "core/io/gltf/gltf_writer.h"
#include "core/motion/forward_kinematics.h"
#include "tests/core/io/joint_distance.h"
#include "tests/test_paths.h"

namespace styleerd::test {

// Sampled values against hand-computed ones (float keys, float kinematics).
inline constexpr float kTolerance = 1e-5f;
// write -> read keeps every joint's world position within this, in the source's file units.
inline constexpr float kRoundTripUnits = 1e-3f;

inline std::string fixture(const std::string& name) { return test_data("gltf/" + name); }

inline Clip read_ok(const std::string& path, const ReadOptions& options = {}) {
  Result<Clip> clip = GltfReader::read_file(path, options);
  INFO(clip.error());
  REQUIRE(clip.ok());
  return std::move(clip).value();
}

inline std::string read_error(const std::string& path, const ReadOptions& options = {}) {
  Result<Clip> clip = GltfReader::read_file(path, options);
  REQUIRE_FALSE(clip.ok());
  return clip.error();
}

inline glm::vec3 world_position(const Clip& clip, int frame, const std::string& joint) {
  std::vector<glm::vec3> positions(clip.num_joints());
  std::vector<glm::quat> rotations(clip.num_joints());
  forward_kinematics(clip, frame, positions, rotations);
  const int j = clip.skeleton.find(joint);
  REQUIRE(j >= 0);
  return positions[j];
}

inline float same_rotation(const glm::quat& a, const glm::quat& b) {
  return std::abs(glm::dot(a, b));
}

// The JSON of a written .gltf, or the JSON chunk of a .glb.
inline nlohmann::json document_json(const std::string& path) {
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

inline bool validator_available() {
  const std::filesystem::path package =
      styleerd::test::source_dir() / "tools/node_modules/gltf-validator";
  return std::filesystem::is_directory(package) &&
         std::system("command -v node > /dev/null 2>&1") == 0;
}

inline ValidatorRun run_validator(const std::string& path) {
  ValidatorRun run;
  if (!validator_available()) return run;
  run.available = true;
  const std::string command = "node '" +
                              (styleerd::test::source_dir() / "tools/validate_gltf.mjs").string() +
                              "' '" + path + "' 2>&1";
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

inline void check_validates(const std::string& path) {
  const ValidatorRun run = run_validator(path);
  REQUIRE(run.available);
  INFO(run.output);
  CHECK(run.output.find(": 0 errors,") != std::string::npos);
  CHECK(run.exit_code == 0);
}

// Writes the clip as .gltf and .glb, checks both with the validator when present, reads them
// back at the clip's rate and checks world positions.
inline void check_gltf_round_trip(const Clip& clip, const std::string& tag) {
  const std::filesystem::path dir = temp_dir("gltf-" + tag);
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

}  // namespace styleerd::test
