#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "core/io/motion_file.h"
#include "tests/app/cli/run_cli.h"
#include "tests/core/motion/humanoid_rigs.h"
#include "tests/test_paths.h"

using styleerd::test::run_styleerd;
using styleerd::test::temp_dir;
using styleerd::test::test_data;

TEST_CASE("styleerd info: a missing file exits 1 naming it", "[cli]") {
  const std::string path = test_data("bvh/no_such_file.bvh");
  const auto run = run_styleerd({"info", path});
  CHECK(run.exit_code == 1);
  CHECK_THAT(run.output, Catch::Contains(path));
}

TEST_CASE("styleerd info: a malformed file exits 1 with file and line", "[cli]") {
  const std::filesystem::path path = temp_dir("cli-info-malformed") / "broken.bvh";
  std::ofstream(path)
      << "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 3 Xposition "
         "Yposition Zposition\n}\nMOTION\nFrames: 2\nFrame Time: 0.04\n0 0 0\n1 1\n";
  const auto run = run_styleerd({"info", path.string()});
  CHECK(run.exit_code == 1);
  CHECK_THAT(run.output, Catch::Contains(path.string() + ":11: frame 1 has 2 values, expected 3"));
}

TEST_CASE("styleerd info: usage errors exit 2", "[cli]") {
  CHECK(run_styleerd({"info"}).exit_code == 2);
  const auto unit = run_styleerd({"info", test_data("bvh/six_channels.bvh"), "--unit", "furlong"});
  CHECK(unit.exit_code == 2);
  CHECK_THAT(unit.output, Catch::Contains("--unit: unit 'furlong' is not one of"));
}

TEST_CASE("styleerd info: joints, frames, fps, duration, height and unit of a BVH", "[cli]") {
  const auto run = run_styleerd({"info", test_data("bvh/six_channels.bvh"), "--unit", "cm"});
  REQUIRE(run.exit_code == 0);
  CHECK_THAT(run.output, Catch::Contains("joints:     4\n"));
  CHECK_THAT(run.output, Catch::Contains("frames:     2\n"));
  CHECK_THAT(run.output, Catch::Contains("fps:        30\n"));
  CHECK_THAT(run.output, Catch::Contains("duration:   0.033 s\n"));
  // Hips at 1 m, head 0.35 m above (frame 0); rest pose from 0 to 0.35 m.
  CHECK_THAT(run.output, Catch::Contains("height:     0.350 m (frame 0), 0.350 m (rest pose)\n"));
  CHECK_THAT(run.output, Catch::Contains("unit:       cm (0.01 m per file unit)\n"));
  // The same file read as metres is a hundred times taller.
  const auto metres = run_styleerd({"info", test_data("bvh/six_channels.bvh"), "--unit=m"});
  REQUIRE(metres.exit_code == 0);
  CHECK_THAT(metres.output, Catch::Contains("height:     35.000 m (frame 0)"));
}

TEST_CASE("styleerd info: a Z-up rig's height is along Z, and it says so", "[cli]") {
  const std::filesystem::path dir = temp_dir("cli-info-z-up");
  const std::string z_up = (dir / "unreal.bvh").string();
  const std::string y_up = (dir / "mixamo.bvh").string();
  using namespace styleerd;
  REQUIRE(write_motion(test::walk_clip(test::build_rig(test::unreal_spec()), 10), z_up).ok());
  REQUIRE(write_motion(test::walk_clip(test::build_rig(test::mixamo_spec("")), 10), y_up).ok());
  const auto z = run_styleerd({"info", z_up});
  REQUIRE(z.exit_code == 0);
  // The made-up body is 1.65 m from feet to head at rest (tests/core/motion/humanoid_rigs.h).
  CHECK_THAT(z.output, Catch::Contains("(rest pose), Z up\n"));
  CHECK_THAT(z.output, Catch::Contains("1.650 m (rest pose)"));
  const auto y = run_styleerd({"info", y_up});
  REQUIRE(y.exit_code == 0);
  CHECK_THAT(y.output, !Catch::Contains("Z up"));
}

TEST_CASE("styleerd info --joints lists every joint with its parent", "[cli]") {
  const auto run = run_styleerd({"info", test_data("bvh/names_end_sites.bvh"), "--joints"});
  REQUIRE(run.exit_code == 0);
  CHECK_THAT(run.output, Catch::Contains("fps:        24\n"));
  CHECK_THAT(run.output, Catch::Matches(R"([\s\S]*\n +0 Root +parent -\n[\s\S]*)"));
  CHECK_THAT(run.output,
             Catch::Matches(R"([\s\S]*\n +2 Left Up Leg\.001 +parent mixamorig:Hips\n[\s\S]*)"));
  CHECK_THAT(run.output, Catch::Matches(R"([\s\S]*\n +4 Spine +parent mixamorig:Hips\n[\s\S]*)"));
}

TEST_CASE("styleerd info: more motion lines than Frames: are read, with a warning", "[cli]") {
  const std::filesystem::path path = temp_dir("cli-info-extra-frames") / "extra.bvh";
  std::ofstream(path) << "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 3 Xposition "
                         "Yposition Zposition\n  End Site\n  {\n    OFFSET 0 170 0\n  }\n}\n"
                         "MOTION\nFrames: 2\nFrame Time: 0.04\n0 0 0\n1 1 1\n2 2 2\n";
  const auto run = run_styleerd({"info", path.string()});
  INFO(run.output);
  CHECK(run.exit_code == 0);
  CHECK_THAT(run.output, Catch::Contains("frames:     3\n"));
  CHECK_THAT(run.output, Catch::Contains("warning: " + path.string() +
                                         ":12: Frames: says 2 but the data holds 3 frames; "
                                         "read all 3"));
}

TEST_CASE("styleerd info: a 1.7 m actor in inches is guessed as inches", "[cli]") {
  const std::filesystem::path path = temp_dir("cli-info-inches") / "inches.bvh";
  std::ofstream(path) << "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 3 Xposition "
                         "Yposition Zposition\n  End Site\n  {\n    OFFSET 0 67 0\n  }\n}\n"
                         "MOTION\nFrames: 1\nFrame Time: 0.04\n0 0 0\n";
  const auto run = run_styleerd({"info", path.string()});
  INFO(run.output);
  CHECK(run.exit_code == 0);
  CHECK_THAT(run.output, Catch::Contains("unit:       inch (0.0254 m per file unit)"));
}

TEST_CASE("styleerd info: a model file's version, styles, contents and skeleton", "[cli]") {
  const std::string model =
      (styleerd::test::source_dir() / "assets/models/styleerd_default.model").string();
  const auto run = run_styleerd({"info", model});
  INFO(run.output);
  CHECK(run.exit_code == 0);
  CHECK_THAT(run.output, Catch::Contains("format version 2"));
  CHECK_THAT(run.output, Catch::Contains("styles:     7: active, elderly, exhausted, feminine, "
                                         "masculine, normal, youthful (neutral: normal)"));
  CHECK_THAT(run.output, Catch::Contains("contents:   10: raise-up-both-hands"));
  CHECK_THAT(run.output, Catch::Contains("joints:     21"));

  // A newer format than this build reads, and a truncated file: refused, naming the file.
  std::ifstream in(model, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  REQUIRE(bytes.size() > 100);
  const std::filesystem::path dir = temp_dir("cli-info-model");
  std::string newer = bytes;
  newer[8] = 3;  // the little-endian version after the 8-byte magic
  std::ofstream(dir / "newer.model", std::ios::binary) << newer;
  const auto refused = run_styleerd({"info", (dir / "newer.model").string()});
  CHECK(refused.exit_code == 1);
  CHECK_THAT(refused.output, Catch::Contains("newer.model") &&
                                 Catch::Contains("format version 3, this program reads versions"));
  std::ofstream(dir / "cut.model", std::ios::binary) << bytes.substr(0, 100);
  const auto cut = run_styleerd({"info", (dir / "cut.model").string()});
  CHECK(cut.exit_code == 1);
  CHECK_THAT(cut.output, Catch::Contains("cut.model"));
}
