// styleerd map, run as the real binary, on rigs written here (tests/core/motion/humanoid_rigs.h)
// and, when present, on the shared interchange files.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "core/io/atomic_file.h"
#include "core/io/joint_map_file.h"
#include "core/io/motion_file.h"
#include "tests/app/cli/run_cli.h"
#include "tests/app/cli/test_model.h"
#include "tests/core/motion/humanoid_rigs.h"
#include "tests/test_paths.h"

using namespace styleerd;
using styleerd::test::model_for_tests;
using styleerd::test::run_styleerd;
using styleerd::test::temp_dir;

namespace {

std::string write_clip(const Clip& clip, const std::filesystem::path& dir,
                       const std::string& name) {
  const std::string path = (dir / name).string();
  REQUIRE(write_motion(clip, path).ok());
  return path;
}

std::string write_rig(const test::RigSpec& spec, const std::filesystem::path& dir,
                      const std::string& name) {
  return write_clip(test::walk_clip(test::build_rig(spec), 10), dir, name);
}

Clip still_clip(const Skeleton& s, int frames) {
  Clip clip;
  clip.name = "still";
  clip.skeleton = s;
  clip.fps = 30;
  clip.resize(frames);
  for (int f = 0; f < frames; ++f) clip.root_translations[f] = s.rest_offsets[0];
  return clip;
}

}  // namespace

TEST_CASE("styleerd map: usage errors exit 2, a missing file exits 1 naming it") {
  CHECK(run_styleerd({"map"}).exit_code == 2);
  CHECK(run_styleerd({"map", "a.bvh", "b.bvh"}).exit_code == 2);
  CHECK(run_styleerd({"map", "a.bvh", "--bogus"}).exit_code == 2);
  SKIP_WITHOUT_MODEL();
  const auto run = run_styleerd({"map", "/nonexistent/in.bvh", "--model", model_for_tests()});
  CHECK(run.exit_code == 1);
  CHECK_THAT(run.output, Catch::Contains("/nonexistent/in.bvh"));
}

TEST_CASE("styleerd map refuses a quadruped and writes no map") {
  SKIP_WITHOUT_MODEL();
  const auto dir = temp_dir("cli-map-quadruped");
  const std::string in = write_clip(still_clip(test::quadruped_skeleton(false), 4), dir, "fox.bvh");
  const std::string map = (dir / "fox.json").string();
  const auto run = run_styleerd({"map", in, "--save-map", map, "--model", model_for_tests()});
  CHECK(run.exit_code == 1);
  CHECK_THAT(run.output, Catch::Contains("not a humanoid biped: its legs are at"));
  CHECK_FALSE(std::filesystem::exists(map));
  // stylize refuses it the same way and writes nothing.
  const std::string out = (dir / "out.bvh").string();
  const auto stylize =
      run_styleerd({"stylize", in, "-o", out, "--style", "elderly", "--model", model_for_tests()});
  CHECK(stylize.exit_code == 1);
  CHECK_THAT(stylize.output, Catch::Contains("not a humanoid biped"));
  CHECK_FALSE(std::filesystem::exists(out));
}

TEST_CASE("styleerd map prints each model joint, its source joint and how it was chosen") {
  SKIP_WITHOUT_MODEL();
  const auto dir = temp_dir("cli-map-print");
  const std::string in = write_rig(test::neuron_spec(), dir, "neuron.bvh");
  const std::string map = (dir / "neuron.json").string();
  const auto run = run_styleerd({"map", in, "--save-map", map, "--model", model_for_tests()});
  INFO(run.output);
  REQUIRE(run.exit_code == 0);
  CHECK_THAT(run.output, Catch::Matches(R"((.|\n)*Hand_L +LeftHand +name\n(.|\n)*)"));
  CHECK_THAT(run.output,
             Catch::Matches(R"((.|\n)*Toes_L +\(ahead of LeftFoot\) +synthesized\n(.|\n)*)"));
  Result<JointMap> saved = read_joint_map(map);
  REQUIRE(saved.ok());
  CHECK(saved->model_to_source.at("UpperLeg_R") == "RightUpLeg");
  CHECK(saved->model_to_source.count("Toes_L") == 0);

  // The saved map, edited, overrides the matching.
  JointMap edited = *saved;
  edited.model_to_source["Chest"] = "Spine2";
  REQUIRE(write_joint_map(edited, map).ok());
  const auto given = run_styleerd({"map", in, "--map", map, "--model", model_for_tests()});
  REQUIRE(given.exit_code == 0);
  CHECK_THAT(given.output, Catch::Matches(R"((.|\n)*Chest +Spine2 +map file\n(.|\n)*)"));
  CHECK_THAT(given.output, !Catch::Contains("warning"));

  // A map the matcher takes but no body has: used, with a warning naming the joints.
  edited.model_to_source["Chest"] = "LeftShoulder";
  edited.model_to_source["Shoulder_L"] = "";  // synthesized
  REQUIRE(write_joint_map(edited, map).ok());
  const auto odd = run_styleerd({"map", in, "--map", map, "--model", model_for_tests()});
  INFO(odd.output);
  REQUIRE(odd.exit_code == 0);
  CHECK_THAT(odd.output, Catch::Contains("styleerd map: warning: Neck (") &&
                             Catch::Contains(") is not below Chest (LeftShoulder)"));
}

TEST_CASE("styleerd map says a Z-up rig is turned upright") {
  SKIP_WITHOUT_MODEL();
  const auto dir = temp_dir("cli-map-z-up");
  const std::string in = write_rig(test::reallusion_spec(false), dir, "cc3.bvh");
  const auto run = run_styleerd({"map", in, "--model", model_for_tests()});
  INFO(run.output);
  REQUIRE(run.exit_code == 0);
  CHECK_THAT(run.output, Catch::Contains("stands along Z"));
  CHECK_THAT(run.output, Catch::Matches(R"((.|\n)*Neck +CC_Base_NeckTwist01 +name\n(.|\n)*)"));
}

TEST_CASE("styleerd map maps every interchange file but the two-bone rig, warning of none") {
  SKIP_WITHOUT_SHARED_DATA("interchange");
  SKIP_WITHOUT_MODEL();
  const auto dir = test::shared_data() / "interchange";
  for (const char* name :
       {"131_01.bvh", "neutral_01_000.bvh", "old_13_000.bvh", "strutting_01_000.bvh",
        "m21_walk.bvh", "CesiumMan.gltf", "RiggedFigure.gltf"}) {
    INFO(name);
    const auto run = run_styleerd({"map", (dir / name).string(), "--model", model_for_tests()});
    INFO(run.output);
    CHECK(run.exit_code == 0);
    // The automatic mapping of a real rig is one a body has.
    CHECK_THAT(run.output, !Catch::Contains("is not below") && !Catch::Contains("drives both"));
  }
  const auto simple =
      run_styleerd({"map", (dir / "RiggedSimple.gltf").string(), "--model", model_for_tests()});
  CHECK(simple.exit_code == 1);
  CHECK_THAT(simple.output, Catch::Contains("not a humanoid biped: it has 2 joints"));
}

TEST_CASE("A glTF file without animation: map works, stylize says there is no animation") {
  SKIP_WITHOUT_MODEL();
  const auto dir = temp_dir("cli-map-no-animation");
  const std::string written = write_rig(test::mixamo_spec("mixamorig:"), dir, "animated.gltf");
  Result<std::string> text = read_file_bytes(written);
  REQUIRE(text.ok());
  nlohmann::json doc = nlohmann::json::parse(*text);
  REQUIRE(doc.contains("animations"));
  doc.erase("animations");
  const std::string in = (dir / "still.gltf").string();
  REQUIRE(write_file_atomically(in, doc.dump()).ok());
  const auto map = run_styleerd({"map", in, "--model", model_for_tests()});
  INFO(map.output);
  CHECK(map.exit_code == 0);
  const std::string out = (dir / "out.gltf").string();
  const auto run =
      run_styleerd({"stylize", in, "-o", out, "--style", "elderly", "--model", model_for_tests()});
  CHECK(run.exit_code == 1);
  CHECK_THAT(run.output, Catch::Contains(in + ": no animation"));
  CHECK_FALSE(std::filesystem::exists(out));
}
