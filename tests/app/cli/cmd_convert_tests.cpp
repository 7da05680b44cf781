#include <sys/stat.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/io/bvh_reader.h"
#include "core/io/motion_file.h"
#include "core/motion/forward_kinematics.h"
#include "core/motion/mirror.h"
#include "tests/app/cli/run_cli.h"
#include "tests/app/cli/test_model.h"
#include "tests/core/motion/humanoid_fixtures.h"
#include "tests/core/motion/mirror_check.h"
#include "tests/test_paths.h"

using namespace styleerd;
using styleerd::test::run_styleerd;
using styleerd::test::shared_data;
using styleerd::test::temp_dir;
using styleerd::test::test_data;

namespace {

// Largest world-position distance between same-named joints, in the first clip's file unit.
float max_distance_units(const Clip& a, const Clip& b) {
  REQUIRE(a.num_frames() == b.num_frames());
  REQUIRE(a.num_joints() == b.num_joints());
  const std::vector<glm::vec3> pa = world_positions_all_frames(a);
  const std::vector<glm::vec3> pb = world_positions_all_frames(b);
  const int n = a.num_joints();
  float worst = 0.0f;
  for (int j = 0; j < n; ++j) {
    const int k = b.skeleton.find(a.skeleton.names[j]);
    REQUIRE(k >= 0);
    for (int f = 0; f < a.num_frames(); ++f) {
      worst = std::max(worst, glm::length(pa[static_cast<size_t>(f) * n + j] -
                                          pb[static_cast<size_t>(f) * n + k]));
    }
  }
  return worst / a.source.metres_per_unit;
}

void check_bvh_round_trip(const std::string& in, const std::string& tag) {
  const std::filesystem::path out = temp_dir(tag) / "out.bvh";
  const auto run = run_styleerd({"convert", in, out.string()});
  INFO(run.output);
  REQUIRE(run.exit_code == 0);
  Result<Clip> original = BvhReader::read_file(in);
  Result<Clip> converted = BvhReader::read_file(out.string());
  REQUIRE(original.ok());
  REQUIRE(converted.ok());
  CHECK(converted->source.metres_per_unit == original->source.metres_per_unit);
  CHECK(converted->fps == original->fps);
  CHECK(max_distance_units(*original, *converted) < 1e-3f);
}

// Largest distance (metres) of a mirrored clip's joints from the reflection (x -> -x) of its
// source's partner joints (partners by mirror_partners).
float mirror_error_m(const Clip& source, const Clip& mirrored) {
  REQUIRE(source.num_frames() == mirrored.num_frames());
  Result<std::vector<int>> partners = mirror_partners(source.skeleton);
  REQUIRE(partners.ok());
  return test::worst_mirror_error(source, mirrored, *partners);
}

// convert --mirror IN OUT, then OUT read back and its error against IN, metres.
float mirrored_by_cli(const std::string& in, const std::string& tag, const std::string& says) {
  const std::filesystem::path out = temp_dir(tag) / "mirrored.bvh";
  const auto run = run_styleerd({"convert", "--mirror", in, out.string()});
  INFO(run.output);
  REQUIRE(run.exit_code == 0);
  CHECK_THAT(run.output, Catch::Contains(says));
  Result<Clip> source = read_motion(in);
  Result<Clip> mirrored = read_motion(out.string());
  REQUIRE(source.ok());
  REQUIRE(mirrored.ok());
  CHECK(mirrored->fps == source->fps);
  return mirror_error_m(*source, *mirrored);
}

}  // namespace

TEST_CASE("styleerd convert --mirror: a rig's motion, left for right", "[cli]") {
  const std::filesystem::path dir = temp_dir("cli-convert-mirror");
  const std::string in = (dir / "mixamo.bvh").string();
  REQUIRE(write_motion(test::swinging_clip(test::mixamo_like_skeleton(), 20), in).ok());
  CHECK(mirrored_by_cli(in, "cli-convert-mirror-out", "mirrored from its rest pose") < 1e-3f);
  // Twice is the input again.
  const std::string once = (dir / "once.bvh").string(), twice = (dir / "twice.bvh").string();
  REQUIRE(run_styleerd({"convert", "--mirror", in, once}).exit_code == 0);
  REQUIRE(run_styleerd({"convert", "--mirror", once, twice}).exit_code == 0);
  Result<Clip> a = read_motion(in), b = read_motion(twice);
  REQUIRE(a.ok());
  REQUIRE(b.ok());
  CHECK(max_distance_units(*a, *b) < 1e-3f);
}

TEST_CASE("styleerd convert --mirror: a skeleton without two sides is refused", "[cli]") {
  const std::filesystem::path out = temp_dir("cli-convert-mirror-bad") / "out.bvh";
  std::ofstream(out) << "precious";
  const std::string in = test_data("bvh/six_channels.bvh");
  const auto run = run_styleerd({"convert", "--mirror", in, out.string()});
  CHECK(run.exit_code == 1);
  CHECK_THAT(run.output, Catch::Contains(in) && Catch::Contains("cannot mirror") &&
                             Catch::Contains("no joint has a left or right partner"));
  std::ifstream kept(out);
  std::string text;
  std::getline(kept, text);
  CHECK(text == "precious");
}

TEST_CASE("styleerd convert --mirror: other tools' rigs and the model's own", "[cli][shared]") {
  SKIP_WITHOUT_SHARED_DATA("interchange");
  // Real rigs are a little lopsided (CMU's hips, Xia's head a few mm to one side), so their
  // mirrors land within a few cm of the exact reflection.
  for (const char* file : {"131_01.bvh", "neutral_01_000.bvh", "m21_walk.bvh"}) {
    INFO(file);
    CHECK(mirrored_by_cli((shared_data() / "interchange" / file).string(), "cli-mirror-shared",
                          "mirrored from its rest pose") < 0.04f);
  }
  // CesiumMan's arm joints are numbered differently on each side: paired by where they hang.
  const std::string cesium = (shared_data() / "interchange/CesiumMan.gltf").string();
  const std::string cesium_out = (temp_dir("cli-mirror-cesium") / "out.glb").string();
  const auto run = run_styleerd({"convert", "--mirror", cesium, cesium_out});
  INFO(run.output);
  REQUIRE(run.exit_code == 0);
  Result<Clip> cesium_in = read_motion(cesium), cesium_mirrored = read_motion(cesium_out);
  REQUIRE(cesium_in.ok());
  REQUIRE(cesium_mirrored.ok());
  CHECK(mirror_error_m(*cesium_in, *cesium_mirrored) < 1e-3f);
  // bandai2 lies on its side at rest: mirrored from the pose its data stands in.
  SKIP_WITHOUT_SHARED_DATA("bandai2");
  if (!std::filesystem::is_regular_file(test::model_for_tests())) return;
  CHECK(mirrored_by_cli(
            (shared_data() / "bandai2/train/dataset-2_raise-up-left-hand_normal_001.bvh").string(),
            "cli-mirror-bandai2", "mirrored from the model's standing pose") < 5e-3f);
}

TEST_CASE("styleerd convert: a failed convert leaves an existing OUT untouched", "[cli]") {
  const std::filesystem::path dir = temp_dir("cli-convert-fail");
  const std::filesystem::path out = dir / "out.bvh";
  std::ofstream(out) << "precious";
  const std::filesystem::path broken = dir / "broken.bvh";
  std::ofstream(broken) << "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n";
  const auto run = run_styleerd({"convert", broken.string(), out.string()});
  CHECK(run.exit_code == 1);
  CHECK_THAT(run.output, Catch::Contains(broken.string() + ":4: unexpected end of file"));
  CHECK(test::file_bytes(out) == "precious");
  const auto missing = run_styleerd({"convert", (dir / "missing.bvh").string(), out.string()});
  CHECK(missing.exit_code == 1);
  CHECK_THAT(missing.output, Catch::Contains("missing.bvh"));
  CHECK(test::file_bytes(out) == "precious");
  const auto bad_type =
      run_styleerd({"convert", test_data("bvh/six_channels.bvh"), (dir / "out.txt").string()});
  CHECK(bad_type.exit_code == 1);
  CHECK_THAT(bad_type.output, Catch::Contains("unknown file type '.txt'"));
  CHECK(std::distance(std::filesystem::directory_iterator(dir), {}) == 2);
}

TEST_CASE("styleerd convert: usage errors exit 2", "[cli]") {
  CHECK(run_styleerd({"convert", "only-one.bvh"}).exit_code == 2);
  CHECK(run_styleerd({"convert", "a.bvh", "b.bvh", "--unit", "0"}).exit_code == 2);
}

TEST_CASE("styleerd convert: BVH -> BVH round trips a fixture", "[cli]") {
  check_bvh_round_trip(test_data("bvh/pose_zyx.bvh"), "cli-convert-fixture");
}

TEST_CASE("styleerd convert: BVH -> BVH round trips the shared BVH files", "[cli][shared]") {
  SKIP_WITHOUT_SHARED_DATA("interchange");
  SKIP_WITHOUT_SHARED_DATA("bandai2");
  for (const char* file : {"131_01.bvh", "neutral_01_000.bvh", "m21_walk.bvh"}) {
    check_bvh_round_trip((shared_data() / "interchange" / file).string(), "cli-convert-shared");
  }
  check_bvh_round_trip(
      (shared_data() / "bandai2" / "train" / "dataset-2_walk_normal_001.bvh").string(),
      "cli-convert-bandai2");
}

TEST_CASE("styleerd convert --unit: the output is in the input's unit", "[cli]") {
  const std::filesystem::path out = temp_dir("cli-convert-unit") / "out.bvh";
  const auto run =
      run_styleerd({"convert", test_data("bvh/six_channels.bvh"), out.string(), "--unit", "cm"});
  REQUIRE(run.exit_code == 0);
  CHECK_THAT(test::file_bytes(out), Catch::Contains("OFFSET 0.000000 10.000000 0.000000"));
}

TEST_CASE(
    "styleerd convert and info: untrusted files never read outside their folder, hang or "
    "drive the terminal",
    "[cli][untrusted]") {
  const std::filesystem::path dir = temp_dir("cli-untrusted");
  const std::filesystem::path folder = dir / "sent";
  std::filesystem::create_directories(folder);
  const std::string secret = "TOP SECRET 1234567";
  std::ofstream(dir / "secret.txt") << secret;
  // A glTF someone sent, whose image climbs out of its folder.
  const std::filesystem::path traversal = folder / "traversal.gltf";
  std::ofstream(traversal)
      << R"({"asset":{"version":"2.0"},"nodes":[{"name":"hips","children":[1]},)"
      << R"({"name":"spine","translation":[0,0.5,0]}],"scenes":[{"nodes":[0]}],"scene":0,)"
      << R"("images":[{"uri":"../../../../../../../../..)" << (dir / "secret.txt").string()
      << R"("}],"textures":[{"source":0}]})";
  const std::filesystem::path out = dir / "out.glb";
  const auto converted = run_styleerd({"convert", traversal.string(), out.string()});
  INFO(converted.output);
  CHECK(converted.exit_code == 0);
  CHECK_THAT(converted.output,
             Catch::Contains("warning: " + traversal.string() + ": image 0 left out"));
  CHECK(test::file_bytes(out).find(secret) == std::string::npos);

  // A FIFO named like a motion file: refused at once, not waited on.
  const std::filesystem::path fifo = dir / "x.bvh";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  for (const char* command : {"info", "convert"}) {
    std::vector<std::string> args = {command, fifo.string()};
    if (std::string(command) == "convert") args.push_back((dir / "y.bvh").string());
    const auto run = run_styleerd(args);
    CHECK(run.exit_code == 1);
    CHECK_THAT(run.output, Catch::Contains(fifo.string() + ": is not a regular file"));
  }

  // A joint name with terminal escapes: shown escaped by info --joints.
  const std::filesystem::path escapes = dir / "escapes.bvh";
  std::ofstream(escapes) << "HIERARCHY\nROOT Hips\x1b[2J\x1b]0;owned\x07\n{\n OFFSET 0 0 0\n"
                            " CHANNELS 3 Xposition Yposition Zposition\n}\nMOTION\nFrames: 1\n"
                            "Frame Time: 0.0333333\n0 90 0\n";
  const auto info = run_styleerd({"info", escapes.string(), "--joints"});
  CHECK(info.exit_code == 0);
  CHECK_THAT(info.output, Catch::Contains("Hips\\x1b[2J\\x1b]0;owned\\x07"));
  CHECK(info.output.find('\x1b') == std::string::npos);

  // Frame Time 1e9 used to abort stylize with std::length_error: now a message.
  const std::filesystem::path slow = dir / "slow.bvh";
  std::ofstream(slow) << "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 3 Xposition "
                         "Yposition Zposition\n}\nMOTION\nFrames: 2\nFrame Time: 1e9\n0 90 0\n"
                         "0 90 0\n";
  const auto slow_run = run_styleerd({"convert", slow.string(), (dir / "slow.glb").string()});
  CHECK(slow_run.exit_code == 1);
  CHECK_THAT(slow_run.output, Catch::Contains("Frame Time '1e9' must be a number of seconds"));
}
