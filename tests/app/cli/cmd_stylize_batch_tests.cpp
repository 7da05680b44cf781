// styleerd stylize with several inputs or a folder (the batch form), run as the real binary:
// outputs named after the inputs, one line per file and a summary, refusals before any work,
// and a bad file among good ones reported (exit 1) while the good ones are written.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "core/io/motion_file.h"
#include "tests/app/cli/run_cli.h"
#include "tests/app/cli/test_model.h"
#include "tests/core/motion/humanoid_fixtures.h"
#include "tests/test_paths.h"

using namespace styleerd;
using styleerd::test::model_for_tests;
using styleerd::test::run_styleerd;
using styleerd::test::temp_dir;
namespace fs = std::filesystem;

namespace {

std::string write_walker(const fs::path& dir, const std::string& name, int frames = 40) {
  Clip clip = test::swinging_clip(test::cmu_like_skeleton(), frames);
  clip.name = "walker";
  const std::string path = (dir / name).string();
  REQUIRE(write_motion(clip, path).ok());
  return path;
}

}  // namespace

TEST_CASE("styleerd stylize batch: flags that belong to one form are refused in the other") {
  const fs::path dir = temp_dir("cli-batch-usage");
  const std::string a = write_walker(dir, "a.bvh");
  const std::string b = write_walker(dir, "b.bvh");
  auto run = run_styleerd(
      {"stylize", a, "-o", (dir / "o.bvh").string(), "--style", "elderly", "--ext", "glb"});
  CHECK(run.exit_code == 2);
  CHECK_THAT(run.output, Catch::Contains("--ext applies to a batch"));
  run = run_styleerd({"stylize", a, b, "-o", (dir / "out").string(), "--style", "elderly",
                      "--save-map", (dir / "m.json").string()});
  CHECK(run.exit_code == 2);
  CHECK_THAT(run.output, Catch::Contains("--save-map"));
  run = run_styleerd(
      {"stylize", a, b, "-o", (dir / "out").string(), "--style", "elderly", "--jobs", "0"});
  CHECK(run.exit_code == 2);
  CHECK_THAT(run.output, Catch::Contains("--jobs: 0 not in [1, 1024]"));
  run = run_styleerd(
      {"stylize", a, b, "-o", (dir / "out").string(), "--style", "elderly", "--ext", "fbx"});
  CHECK(run.exit_code == 2);
  CHECK_THAT(run.output, Catch::Contains("--ext") && Catch::Contains("fbx"));
  CHECK_FALSE(fs::exists(dir / "out"));
}

TEST_CASE("styleerd stylize batch: refusals name the files and write nothing") {
  const fs::path dir = temp_dir("cli-batch-refusals");
  const std::string a = write_walker(dir, "a.bvh");
  fs::create_directories(dir / "other");
  const std::string a2 = write_walker(dir / "other", "a.bvh");
  const std::string model = model_for_tests();

  // OUT_DIR is an existing file.
  auto run = run_styleerd({"stylize", a, a2, "-o", a, "--style", "elderly", "--model", model});
  CHECK(run.exit_code == 1);
  CHECK_THAT(run.output, Catch::Contains(a + ": exists and is not a folder"));
  // Two inputs, one output name.
  run = run_styleerd(
      {"stylize", a, a2, "-o", (dir / "out").string(), "--style", "elderly", "--model", model});
  CHECK(run.exit_code == 1);
  CHECK_THAT(run.output,
             Catch::Contains(a) && Catch::Contains(a2) && Catch::Contains("would both write"));
  // The output would be the input (a folder stylized into itself).
  run = run_styleerd(
      {"stylize", dir.string(), "-o", dir.string(), "--style", "elderly", "--model", model});
  CHECK(run.exit_code == 1);
  CHECK_THAT(run.output, Catch::Contains("is the input"));
  // A missing input.
  run = run_styleerd({"stylize", a, (dir / "gone.bvh").string(), "-o", (dir / "out").string(),
                      "--style", "elderly", "--model", model});
  CHECK(run.exit_code == 1);
  CHECK_THAT(run.output, Catch::Contains("gone.bvh: no such file or folder"));
  CHECK_FALSE(fs::exists(dir / "out"));
  CHECK(test::file_names(dir) == std::vector<std::string>{"a.bvh", "other"});
}

TEST_CASE("styleerd stylize batch: a folder with one bad file among good ones") {
  SKIP_WITHOUT_MODEL();
  const fs::path dir = temp_dir("cli-batch-folder");
  const fs::path in = dir / "takes";
  fs::create_directories(in);
  write_walker(in, "walk_a.bvh", 40);
  write_walker(in, "walk_b.bvh", 50);
  write_walker(in, "walk_c.gltf", 45);
  std::ofstream(in / "broken.bvh") << "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0\n";
  std::ofstream(in / "notes.txt") << "not motion";
  const fs::path out = dir / "out";

  auto run = run_styleerd({"stylize", in.string(), "-o", out.string(), "--style", "elderly",
                           "--jobs", "2", "--model", model_for_tests()});
  INFO(run.output);
  CHECK(run.exit_code == 1);
  CHECK_THAT(run.output, Catch::Contains("failed " + (in / "broken.bvh").string() + ": ") &&
                             Catch::Contains("broken.bvh:"));
  for (const char* name : {"walk_a.bvh", "walk_b.bvh", "walk_c.gltf"}) {
    CHECK_THAT(run.output,
               Catch::Contains("ok     " + (in / name).string() + " -> " + (out / name).string()));
  }
  CHECK_THAT(run.output, Catch::Contains("3 written, 1 failed, ") &&
                             Catch::Contains(" takes/s (2 threads, whole clip, fast path)"));
  // Only the good ones are there: no partial file for the bad one.
  CHECK(test::file_names(out) ==
        std::vector<std::string>{"walk_a.bvh", "walk_b.bvh", "walk_c.gltf"});
  Result<Clip> b = read_motion((out / "walk_b.bvh").string());
  REQUIRE(b);
  CHECK(b->num_frames() == 50);

  // The same takes one thread at a time, as glb: the same motion, other names.
  fs::remove(in / "broken.bvh");
  const fs::path glb = dir / "glb";
  run = run_styleerd({"stylize", (in / "walk_b.bvh").string(), (in / "walk_a.bvh").string(), "-o",
                      glb.string(), "--style", "elderly", "--ext", "glb", "--jobs", "1", "--model",
                      model_for_tests()});
  CHECK(run.exit_code == 0);
  CHECK_THAT(run.output, Catch::Contains("2 written, 0 failed, ") &&
                             Catch::Contains("(1 thread, whole clip, fast path)"));
  CHECK(test::file_names(glb) == std::vector<std::string>{"walk_a.glb", "walk_b.glb"});
  Result<Clip> b_glb = read_motion((glb / "walk_b.glb").string());
  REQUIRE(b_glb);
  CHECK(b_glb->num_frames() == 50);
}

TEST_CASE(
    "styleerd stylize batch: one file into an existing folder, the same bytes as the single form") {
  SKIP_WITHOUT_MODEL();
  const fs::path dir = temp_dir("cli-batch-one");
  const std::string a = write_walker(dir, "a.bvh");
  fs::create_directories(dir / "out");
  auto run = run_styleerd({"stylize", a, "-o", (dir / "out").string(), "--style", "elderly",
                           "--model", model_for_tests()});
  CHECK(run.exit_code == 0);
  CHECK_THAT(run.output, Catch::Contains("1 written, 0 failed"));
  CHECK(fs::is_regular_file(dir / "out" / "a.bvh"));
  // Batch and single form write the same bytes for the same settings.
  const std::string single = (dir / "single.bvh").string();
  run = run_styleerd(
      {"stylize", a, "-o", single, "--style", "elderly", "--model", model_for_tests()});
  REQUIRE(run.exit_code == 0);
  // The feet report: the slide on the held frames, or that no foot was held.
  CHECK_THAT(run.output, Catch::Contains("foot slide while planted (cm/s, ") ||
                             Catch::Contains("foot lock: no foot held"));
  std::ifstream x(single, std::ios::binary), y(dir / "out" / "a.bvh", std::ios::binary);
  const std::string bx((std::istreambuf_iterator<char>(x)), {}),
      by((std::istreambuf_iterator<char>(y)), {});
  CHECK(bx == by);
}
