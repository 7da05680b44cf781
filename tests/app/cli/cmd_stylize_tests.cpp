// styleerd stylize and styleerd bench, run as the real binary. The cases that stylize need a
// trained model: $STYLEERD_MODEL or assets/models/styleerd_default.model; without one they
// skip with a message.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/io/motion_file.h"
#include "core/motion/forward_kinematics.h"
#include "tests/app/cli/run_cli.h"
#include "tests/app/cli/test_model.h"
#include "tests/core/io/joint_distance.h"
#include "tests/core/motion/humanoid_fixtures.h"
#include "tests/core/motion/humanoid_rigs.h"
#include "tests/test_paths.h"

using namespace styleerd;
using styleerd::test::model_for_tests;
using styleerd::test::run_styleerd;
using styleerd::test::temp_dir;

namespace {

// A CMU-like walk-ish clip written as BVH (fingers included), 30 fps.
std::string write_input(const std::filesystem::path& dir) {
  Clip clip = test::swinging_clip(test::cmu_like_skeleton(), 40);
  clip.name = "walker";
  const std::string path = (dir / "walker.bvh").string();
  REQUIRE(write_motion(clip, path).ok());
  return path;
}

// `in` stylized to elderly as a neutral walk with `flags`, written to `out` and read back.
Clip stylized_walk(const std::string& in, const std::string& out, const std::string& model,
                   const std::vector<std::string>& flags) {
  std::vector<std::string> args = {"stylize",       in,        "-o",        out,
                                   "--style",       "elderly", "--model",   model,
                                   "--input-style", "normal",  "--content", "walk"};
  args.insert(args.end(), flags.begin(), flags.end());
  const auto run = run_styleerd(args);
  INFO(run.output);
  REQUIRE(run.exit_code == 0);
  Result<Clip> clip = read_motion(out);
  REQUIRE(clip.ok());
  return *clip;
}

}  // namespace

TEST_CASE("styleerd stylize: usage errors exit 2 and say what is wrong") {
  auto run = run_styleerd({"stylize", "--help"});
  CHECK(run.exit_code == 0);
  CHECK_THAT(run.output, Catch::Contains("--alpha-curve"));

  run = run_styleerd({"stylize", "in.bvh", "--style", "elderly"});
  CHECK(run.exit_code == 2);
  CHECK_THAT(run.output, Catch::Contains("styleerd stylize: --output is required"));

  run = run_styleerd({"stylize", "in.bvh", "-o", "out.bvh"});
  CHECK(run.exit_code == 2);
  CHECK_THAT(run.output, Catch::Contains("styleerd stylize: --style is required"));

  run = run_styleerd({"stylize", "-o", "out.bvh", "--style", "x"});
  CHECK(run.exit_code == 2);
  CHECK_THAT(run.output, Catch::Contains("styleerd stylize: IN is required"));

  run = run_styleerd({"stylize", "in.bvh", "-o", "out.bvh", "--style", "x", "--bogus"});
  CHECK(run.exit_code == 2);
  CHECK_THAT(run.output, Catch::Contains("The following argument was not expected: --bogus"));

  run = run_styleerd({"stylize", "in.bvh", "-o", "out.bvh", "--style", "x", "--alpha", "much"});
  CHECK(run.exit_code == 2);
  CHECK_THAT(run.output, Catch::Contains("styleerd stylize: --alpha: 'much' is not a number"));

  run = run_styleerd({"stylize", "in.bvh", "-o", "out.bvh", "--style", "x", "--mix", "a:2"});
  CHECK(run.exit_code == 2);
  CHECK_THAT(run.output, Catch::Contains("--mix: the weight 2 is not in [0, 1]"));

  run = run_styleerd({"stylize", "in.bvh", "-o", "out.bvh", "--style", "x", "--mix", "a:x"});
  CHECK(run.exit_code == 2);
  CHECK_THAT(run.output, Catch::Contains("--mix: 'x' is not a number"));

  run = run_styleerd({"stylize", "in.bvh", "-o", "out.bvh", "--style", "x", "--residual", "1"});
  CHECK(run.exit_code == 2);
  CHECK_THAT(run.output,
             Catch::Contains("styleerd stylize: --residual: '1' is not fade, full or off"));

  run = run_styleerd(
      {"stylize", "in.bvh", "-o", "out.bvh", "--style", "x", "--min-knee-bend", "200"});
  CHECK(run.exit_code == 2);
  CHECK_THAT(run.output, Catch::Contains("styleerd stylize: --min-knee-bend: 200 not in [0, 180]"));

  // The lock's settings without the lock, and the two holds at once, are refused.
  for (const char* lock_flag :
       {"--feet-follow-input", "--lock-whole-contact", "--lock-own-stance"}) {
    run = run_styleerd(
        {"stylize", "in.bvh", "-o", "out.bvh", "--style", "x", "--no-foot-lock", lock_flag});
    CHECK(run.exit_code == 2);
    CHECK_THAT(run.output, Catch::Contains("styleerd stylize: --no-foot-lock excludes ") &&
                               Catch::Contains(lock_flag));
  }
  run = run_styleerd({"stylize", "in.bvh", "-o", "out.bvh", "--style", "x", "--lock-own-stance",
                      "--lock-whole-contact"});
  CHECK(run.exit_code == 2);
  CHECK_THAT(run.output, Catch::Contains("--lock-own-stance excludes --lock-whole-contact"));

  run = run_styleerd({"stylize", "in.bvh", "-o"});
  CHECK(run.exit_code == 2);
  CHECK_THAT(run.output, Catch::Contains("styleerd stylize: --output needs a value"));
}

TEST_CASE("styleerd stylize and bench: a missing model file is named") {
  auto run = run_styleerd(
      {"stylize", "in.bvh", "-o", "out.bvh", "--style", "x", "--model", "/nonexistent/m.model"});
  CHECK(run.exit_code == 1);
  CHECK_THAT(run.output, Catch::Contains("/nonexistent/m.model"));

  run = run_styleerd({"bench", "--model", "/nonexistent/m.model"});
  CHECK(run.exit_code == 1);
  CHECK_THAT(run.output, Catch::Contains("/nonexistent/m.model"));

  run = run_styleerd({"bench", "--repeats", "0"});
  CHECK(run.exit_code == 2);
  CHECK_THAT(run.output, Catch::Contains("--repeats: 0 not in [1, 1000]"));
  run = run_styleerd({"bench", "extra"});
  CHECK(run.exit_code == 2);
  CHECK_THAT(run.output, Catch::Contains("not expected: extra"));
  run = run_styleerd({"bench", "--help"});
  CHECK(run.exit_code == 0);
  CHECK_THAT(run.output, Catch::Contains("slider"));
}

TEST_CASE("styleerd bench runs on its synthetic clip with the default model") {
  // The synthetic clip stands in the data's mean pose: on the model's own rest pose (bandai2
  // lies on its side) the humanoid check refused it and bench measured nothing.
  const auto run = run_styleerd({"bench", "--repeats", "1"});
  CHECK(run.exit_code == 0);
  CHECK_THAT(run.output, !Catch::Contains("not a humanoid biped"));
  CHECK_THAT(run.output, Catch::Contains("online, per frame (300-frame stream)"));
  CHECK_THAT(run.output, Catch::Contains("whole clip, ms"));
  // The slider change as the editor runs it, not only the stylizer's own path.
  CHECK_THAT(run.output, Catch::Contains("the editor's and stylize's run"));
  CHECK_THAT(run.output, Catch::Contains("peak memory"));
}

TEST_CASE("styleerd stylize: bad labels, mix, curve and map files") {
  SKIP_WITHOUT_MODEL();
  const auto dir = temp_dir("cli-stylize-errors");
  const std::string in = write_input(dir);
  const std::string out = (dir / "out.bvh").string();
  const std::string model = model_for_tests();

  auto run = run_styleerd({"stylize", in, "-o", out, "--style", "nosuch", "--model", model});
  CHECK(run.exit_code == 2);
  CHECK_THAT(run.output, Catch::Contains("nosuch") && Catch::Contains("normal"));

  run = run_styleerd(
      {"stylize", in, "-o", out, "--style", "normal", "--mix", "normal", "--model", model});
  CHECK(run.exit_code == 2);
  CHECK_THAT(run.output, Catch::Contains("STYLE:WEIGHT"));

  run = run_styleerd(
      {"stylize", in, "-o", out, "--style", "normal", "--content", "juggle", "--model", model});
  CHECK(run.exit_code == 2);
  CHECK_THAT(run.output, Catch::Contains("juggle"));

  const std::string curve = (dir / "curve.txt").string();
  std::ofstream(curve) << "0 0\n1 x\n";
  run = run_styleerd(
      {"stylize", in, "-o", out, "--style", "normal", "--alpha-curve", curve, "--model", model});
  CHECK(run.exit_code == 1);
  CHECK_THAT(run.output, Catch::Contains("curve.txt:2"));

  const std::string map = (dir / "map.json").string();
  std::ofstream(map) << "{\"joints\": {\"Hips\": \"NoSuchJoint\"}}";
  run =
      run_styleerd({"stylize", in, "-o", out, "--style", "normal", "--map", map, "--model", model});
  CHECK(run.exit_code == 1);
  CHECK_THAT(run.output, Catch::Contains("NoSuchJoint"));
  CHECK_FALSE(std::filesystem::exists(out));
}

TEST_CASE("styleerd stylize writes the result on the input skeleton, and online agrees") {
  SKIP_WITHOUT_MODEL();
  const auto dir = temp_dir("cli-stylize");
  const std::string in = write_input(dir);
  const std::string model = model_for_tests();
  const std::string whole = (dir / "whole.bvh").string();
  const std::string online = (dir / "online.bvh").string();
  const std::string map = (dir / "used_map.json").string();
  auto run = run_styleerd({"stylize", in, "-o", whole, "--style", "elderly", "--alpha", "0.8",
                           "--save-map", map, "--model", model});
  REQUIRE(run.exit_code == 0);
  // The feet report: the slide on the held frames, or that no foot was held.
  CHECK_THAT(run.output, Catch::Contains("foot slide while planted (cm/s, ") ||
                             Catch::Contains("foot lock: no foot held"));
  run = run_styleerd({"stylize", in, "-o", online, "--style", "elderly", "--alpha", "0.8",
                      "--online", "--model", model});
  REQUIRE(run.exit_code == 0);

  Result<Clip> input = read_motion(in);
  Result<Clip> a = read_motion(whole);
  Result<Clip> b = read_motion(online);
  REQUIRE(input.ok());
  REQUIRE(a.ok());
  REQUIRE(b.ok());
  CHECK(a->skeleton.names == input->skeleton.names);
  CHECK(a->num_frames() == input->num_frames());
  CHECK(a->validate().empty());
  // Both modes give the same motion (up to the BVH text's rounding, well below 1 mm).
  CHECK(test::max_joint_distance_m(*a, *b) < 1e-3f);
  // The finger helper has no model counterpart and keeps its input rotation.
  const int finger = input->skeleton.find("LeftFingerBase");
  for (int f = 0; f < a->num_frames(); ++f) {
    CHECK(std::abs(glm::dot(a->rotations(f)[finger], input->rotations(f)[finger])) > 0.9999f);
  }
  // The saved joint map loads back and reproduces the same result.
  const std::string again = (dir / "again.bvh").string();
  run = run_styleerd({"stylize", in, "-o", again, "--style", "elderly", "--alpha", "0.8", "--map",
                      map, "--model", model});
  REQUIRE(run.exit_code == 0);
  Result<Clip> c = read_motion(again);
  REQUIRE(c.ok());
  CHECK(test::max_joint_distance_m(*a, *c) < 1e-6f);
}

TEST_CASE("styleerd stylize: --model-rest and --no-hinges give the old mapping of a foreign rig") {
  SKIP_WITHOUT_MODEL();
  const auto dir = temp_dir("cli-stylize-mapping");
  const std::string in = write_input(dir);  // a CMU-like rig: not on the model's joints
  const std::string model = model_for_tests();
  auto stylize = [&](const std::string& name, const std::vector<std::string>& flags) {
    return stylized_walk(in, (dir / name).string(), model, flags);
  };
  const Clip by_default = stylize("default.bvh", {});
  const Clip model_rest = stylize("model_rest.bvh", {"--model-rest"});
  const Clip no_hinges = stylize("no_hinges.bvh", {"--no-hinges"});
  const Clip again = stylize("again.bvh", {});
  CHECK(test::max_joint_distance_m(by_default, again) < 1e-6f);
  CHECK(test::max_joint_distance_m(by_default, model_rest) > 1e-3f);
  CHECK(test::max_joint_distance_m(by_default, no_hinges) > 1e-4f);
  CHECK(run_styleerd({"stylize", "--help"}).output.find("--model-rest") != std::string::npos);
}

TEST_CASE(
    "styleerd stylize: --feet-follow-input and --lock-whole-contact change how feet are held") {
  SKIP_WITHOUT_MODEL();
  const auto dir = temp_dir("cli-stylize-feet");
  // A walk that plants its feet, on a Mixamo rig.
  Clip walk = test::walk_clip(test::build_rig(test::conventions().front().spec), 150);
  const std::string in = (dir / "walk.bvh").string();
  REQUIRE(write_motion(walk, in).ok());
  const std::string model = model_for_tests();
  auto stylize = [&](const std::string& name, const std::vector<std::string>& flags) {
    return stylized_walk(in, (dir / name).string(), model, flags);
  };
  const Clip by_default = stylize("default.bvh", {});
  const Clip own_stance = stylize("own_stance.bvh", {"--lock-own-stance"});  // the default
  // The report counts the frames a foot was held in.
  const auto report = run_styleerd({"stylize", in, "-o", (dir / "report.bvh").string(), "--style",
                                    "elderly", "--model", model, "--lock-whole-contact"});
  CHECK_THAT(report.output,
             Catch::Matches("(.|\\n)*foot slide while planted \\(cm/s, [1-9][0-9]* of "
                            "150 frames\\)(.|\\n)*"));
  const Clip whole = stylize("whole.bvh", {"--lock-whole-contact"});
  const Clip followed = stylize("followed.bvh", {"--feet-follow-input"});
  CHECK(test::max_joint_distance_m(by_default, own_stance) < 1e-6f);
  CHECK(test::max_joint_distance_m(by_default, whole) > 1e-4f);
  CHECK(test::max_joint_distance_m(by_default, followed) > 1e-3f);
  const std::string help = run_styleerd({"stylize", "--help"}).output;
  CHECK_THAT(help,
             Catch::Contains("--feet-follow-input") && Catch::Contains("--lock-whole-contact"));
}

TEST_CASE(
    "styleerd stylize: says how far the input is from the training data, and warns when far") {
  SKIP_WITHOUT_MODEL();
  const auto dir = temp_dir("cli-stylize-distance");
  const std::string in = write_input(dir);
  const std::string model = model_for_tests();
  const std::string out = (dir / "out.bvh").string();
  const std::string map = (dir / "map.json").string();
  auto run = run_styleerd(
      {"stylize", in, "-o", out, "--style", "elderly", "--save-map", map, "--model", model});
  REQUIRE(run.exit_code == 0);
  CHECK_THAT(run.output, Catch::Contains("standard deviations from the training data in "
                                         "rotations") &&
                             Catch::Contains("farthest joint "));
  CHECK_THAT(run.output, !Catch::Contains("far from the training data as the model sees it"));
  // The legs' sides swapped in the map: the hips turn half a turn against the chest.
  std::ifstream file(map);
  std::string text((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  file.close();
  for (const char* part : {"UpperLeg", "LowerLeg", "Foot", "Toes"}) {
    const std::string left = std::string("\"") + part + "_L\"",
                      right = std::string("\"") + part + "_R\"";
    const size_t l = text.find(left), r = text.find(right);
    REQUIRE(l != std::string::npos);
    REQUIRE(r != std::string::npos);
    text.replace(r, right.size(), left);
    text.replace(l, left.size(), right);
  }
  const std::string swapped = (dir / "swapped.json").string();
  std::ofstream(swapped) << text;
  run = run_styleerd(
      {"stylize", in, "-o", out, "--style", "elderly", "--map", swapped, "--model", model});
  REQUIRE(run.exit_code == 0);
  CHECK_THAT(run.output, Catch::Contains("warning: the input is far from the training data as "
                                         "the model sees it") &&
                             Catch::Contains("check the joint map"));
}

TEST_CASE("styleerd stylize: the input's labels come from the flags, the file name or the judges") {
  SKIP_WITHOUT_MODEL();
  namespace fs = std::filesystem;
  const auto dir = temp_dir("cli-stylize-labels");
  const std::string walker = write_input(dir);
  const std::string model = model_for_tests();
  const std::string out = (dir / "out.bvh").string();
  // A Bandai-style name carries both labels.
  const fs::path named = dir / "dataset-2_run_elderly_001.bvh";
  fs::copy_file(walker, named, fs::copy_options::overwrite_existing);
  auto run =
      run_styleerd({"stylize", named.string(), "-o", out, "--style", "normal", "--model", model});
  REQUIRE(run.exit_code == 0);
  CHECK_THAT(run.output,
             Catch::Contains("input labels: style elderly (file name), content run (file name)"));
  // Flags win over the file name.
  run = run_styleerd({"stylize", named.string(), "-o", out, "--style", "normal", "--input-style",
                      "masculine", "--content", "walk", "--model", model});
  REQUIRE(run.exit_code == 0);
  CHECK_THAT(run.output,
             Catch::Contains("input labels: style masculine (given), content walk (given)"));
  CHECK_THAT(run.output, !Catch::Contains("through neutral"));  // to neutral: one pass
  // A styled input to another style goes through neutral, unless told not to.
  run =
      run_styleerd({"stylize", named.string(), "-o", out, "--style", "feminine", "--model", model});
  REQUIRE(run.exit_code == 0);
  CHECK_THAT(run.output, Catch::Contains("feminine from elderly (run) through neutral"));
  run = run_styleerd({"stylize", named.string(), "-o", out, "--style", "feminine",
                      "--direct-style-to-style", "--lock-own-stance", "--model", model});
  REQUIRE(run.exit_code == 0);
  CHECK_THAT(run.output, Catch::Contains("feminine from elderly (run), alpha 1"));
  // A name without labels: the label detector beside the model reads them (a label it is
  // uncertain of is shown as a guess, the default kept), or the defaults apply and the command
  // says how to set them.
  run = run_styleerd({"stylize", walker, "-o", out, "--style", "elderly", "--model", model});
  REQUIRE(run.exit_code == 0);
  if (fs::is_regular_file(fs::path(model).parent_path() / "motion_judges.txt")) {
    CHECK_THAT(run.output, Catch::Contains("input labels: style ") &&
                               (Catch::Contains("% confidence over ") ||
                                Catch::Contains("(default (the detector is uncertain: ")));
  } else {
    CHECK_THAT(run.output, Catch::Contains("(default; pass --input-style to set it)") &&
                               Catch::Contains("(default; pass --content to set it)"));
  }
  // A model folder without a detector: the defaults, said so.
  const fs::path lone = dir / "lone";
  fs::create_directories(lone);
  fs::copy_file(model, lone / "m.model", fs::copy_options::overwrite_existing);
  run = run_styleerd(
      {"stylize", walker, "-o", out, "--style", "elderly", "--model", (lone / "m.model").string()});
  REQUIRE(run.exit_code == 0);
  CHECK_THAT(run.output, Catch::Contains("style normal (default; pass --input-style to set it)") &&
                             Catch::Contains("content walk (default; pass --content to set it)"));
}

TEST_CASE("styleerd stylize writes every input frame at the input's rate, 24 to 120 fps") {
  SKIP_WITHOUT_MODEL();
  const auto dir = temp_dir("cli-stylize-rates");
  for (const double fps : {24.0, 25.0, 30.0, 50.0, 60.0, 100.0, 120.0}) {
    // 2.71 s: not a whole number of model frames, where the last 1-3 frames used to be lost.
    const int frames = static_cast<int>(2.71 * fps) + 1;
    INFO(fps << " fps, " << frames << " frames");
    Clip clip = test::swinging_clip(test::cmu_like_skeleton(), frames, fps);
    clip.name = "walker";
    const std::string in = (dir / "walker.bvh").string();
    REQUIRE(write_motion(clip, in).ok());
    const std::string out = (dir / "out.bvh").string();
    auto run = run_styleerd({"stylize", in, "-o", out, "--style", "elderly", "--content", "walk",
                             "--input-style", "normal", "--model", model_for_tests()});
    REQUIRE(run.exit_code == 0);
    CHECK_THAT(run.output, Catch::Contains(std::to_string(frames) + " frames at "));
    Result<Clip> back = read_motion(out);
    REQUIRE(back.ok());
    CHECK(back->num_frames() == frames);
    CHECK(back->fps == Approx(fps));
  }
}
