#include <catch2/catch.hpp>
#include <filesystem>

#include "core/io/motion_file.h"
#include "tests/app/cli/run_cli.h"
#include "tests/core/model/model_skeleton_fixture.h"
#include "tests/test_paths.h"

using styleerd::test::run_styleerd;
using styleerd::test::temp_dir;

namespace {

TEST_CASE("styleerd train: usage errors exit 2 and name the problem") {
  const auto no_out = run_styleerd({"train", "--data", "somewhere"});
  CHECK(no_out.exit_code == 2);
  CHECK_THAT(no_out.output, Catch::Contains("--data and --out are required"));

  const auto unknown = run_styleerd({"train", "--data", "a", "--out", "b", "--epochz", "3"});
  CHECK(unknown.exit_code == 2);
  CHECK_THAT(unknown.output, Catch::Contains("epochz"));

  const auto bad_batch = run_styleerd({"train", "--data", "a", "--out", "b", "--batch", "1"});
  CHECK(bad_batch.exit_code == 2);
  CHECK_THAT(bad_batch.output, Catch::Contains("--batch"));

  const auto bad_lr = run_styleerd({"train", "--data", "a", "--out", "b", "--lr-g", "3"});
  CHECK(bad_lr.exit_code == 2);
  CHECK_THAT(bad_lr.output, Catch::Contains("learning rates"));

  for (const char* flag :
       {"--w-adv", "--w-per", "--w-mismatch", "--w-mismatch-content", "--w-content"}) {
    const auto bad_weight = run_styleerd({"train", "--data", "a", "--out", "b", flag, "-1"});
    CHECK(bad_weight.exit_code == 2);
    CHECK_THAT(bad_weight.output, Catch::Contains(std::string(flag) + " must be in [0, 100]"));
  }

  const auto missing = run_styleerd({"train", "--data", "/nonexistent/takes", "--out", "m.model"});
  CHECK(missing.exit_code == 1);
  CHECK_THAT(missing.output, Catch::Contains("/nonexistent/takes: not a folder"));
}

TEST_CASE("styleerd train --help lists the options") {
  const auto help = run_styleerd({"train", "--help"});
  CHECK(help.exit_code == 0);
  for (const char* flag :
       {"--epochs", "--time-limit-min", "--batch", "--seed", "--resume", "--no-adv", "--no-per",
        "--no-attention", "--no-init-states", "--rec-only", "--classifier-epochs", "--w-mismatch",
        "--w-mismatch-content", "--w-content", "--w-content-pose", "--ema"}) {
    CHECK_THAT(help.output, Catch::Contains(flag));
  }
}

TEST_CASE("styleerd train writes a model, a loss log and a checkpoint") {
  namespace fs = std::filesystem;
  const fs::path data = temp_dir("cli-train-data");
  const char* takes[][2] = {{"walk", "normal"}, {"walk", "proud"}, {"run", "normal"}};
  int id = 1;
  for (const auto& take : takes) {
    styleerd::Clip clip = styleerd::test::walking_fixture(40, 0.2f * id);
    const std::string name =
        std::string("dataset-2_") + take[0] + "_" + take[1] + "_00" + std::to_string(id++) + ".bvh";
    REQUIRE(styleerd::write_motion(clip, (data / name).string()).ok());
  }
  const fs::path out = temp_dir("cli-train-out") / "m.model";
  const auto run =
      run_styleerd({"train", "--data", data.string(), "--out", out.string(), "--epochs", "1",
                    "--classifier-epochs", "1", "--batch", "4", "--quiet"});
  INFO(run.output);
  CHECK(run.exit_code == 0);
  CHECK_THAT(run.output, Catch::Contains("1 generator epochs"));
  CHECK(fs::exists(out));
  CHECK(fs::exists(out.string() + ".csv"));
  CHECK(fs::exists(fs::path(out.string() + ".ckpt") / "state.txt"));
}

}  // namespace
