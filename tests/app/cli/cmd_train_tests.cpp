#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "core/io/motion_file.h"
#include "core/model/model_file.h"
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
  CHECK_THAT(bad_batch.output, Catch::Contains("--batch: 1 not in [2, 1000000]"));

  const auto bad_lr = run_styleerd({"train", "--data", "a", "--out", "b", "--lr-g", "3"});
  CHECK(bad_lr.exit_code == 2);
  CHECK_THAT(bad_lr.output, Catch::Contains("--lr-g: 3 not in (0, 1)"));

  for (const char* flag : {"--w-adv", "--w-per", "--w-mismatch", "--w-mismatch-content",
                           "--w-content", "--w-style", "--w-accel", "--w-jerk"}) {
    const auto bad_weight = run_styleerd({"train", "--data", "a", "--out", "b", flag, "-1"});
    CHECK(bad_weight.exit_code == 2);
    CHECK_THAT(bad_weight.output, Catch::Contains(std::string(flag) + ": -1 not in [0, 100]"));
  }

  const auto missing = run_styleerd({"train", "--data", "/nonexistent/takes", "--out", "m.model"});
  CHECK(missing.exit_code == 1);
  CHECK_THAT(missing.output, Catch::Contains("/nonexistent/takes: not a folder"));
}

TEST_CASE("styleerd train --help lists the options") {
  const auto help = run_styleerd({"train", "--help"});
  CHECK(help.exit_code == 0);
  for (const char* flag : {"--epochs",
                           "--time-limit-min",
                           "--batch",
                           "--seed",
                           "--resume",
                           "--no-adv",
                           "--no-per",
                           "--no-attention",
                           "--no-init-states",
                           "--rec-only",
                           "--classifier-epochs",
                           "--w-mismatch",
                           "--w-mismatch-content",
                           "--w-content",
                           "--w-content-pose",
                           "--ema",
                           "--w-style",
                           "--config",
                           "--stop-after-batches",
                           "--w-accel",
                           "--w-jerk"}) {
    CHECK_THAT(help.output, Catch::Contains(flag));
  }
}

namespace fs = std::filesystem;

// Three fixture takes in a folder, for quick runs.
fs::path fixture_takes(const std::string& name) {
  const fs::path data = temp_dir(name);
  const char* takes[][2] = {{"walk", "normal"}, {"walk", "proud"}, {"run", "normal"}};
  int id = 1;
  for (const auto& take : takes) {
    styleerd::Clip clip = styleerd::test::walking_fixture(40, 0.2f * id);
    const std::string file =
        std::string("dataset-2_") + take[0] + "_" + take[1] + "_00" + std::to_string(id++) + ".bvh";
    REQUIRE(styleerd::write_motion(clip, (data / file).string()).ok());
  }
  return data;
}

TEST_CASE("styleerd train writes a model, a loss log and a checkpoint") {
  const fs::path data = fixture_takes("cli-train-data");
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

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}

std::string weights_of(const fs::path& model) {
  styleerd::Result<styleerd::ModelFile> file = styleerd::read_model_file(model.string());
  REQUIRE(file.ok());
  return file->weights;
}

TEST_CASE("styleerd train --config: a staged recipe, interrupted and resumed, ends the same") {
  const fs::path data = fixture_takes("cli-config-data");
  const fs::path dir = temp_dir("cli-config");
  // Paths in the config are relative to its folder.
  const fs::path rel = fs::relative(data, dir);
  write_text(dir / "small.train.json", R"({
    "description": "two stages: the paper's objective, then mismatched pairs",
    "data": ")" + rel.string() + R"(",
    "batch": 4, "seed": 3, "classifier-epochs": 1, "threads": 1, "ema": 0.9, "quiet": true,
    "stages": [
      {"until_epoch": 1},
      {"until_epoch": 3, "w-mismatch": 1, "lr-g": 0.0002}
    ]
  })");
  const fs::path config = dir / "small.train.json";
  const auto whole =
      run_styleerd({"train", "--config", config.string(), "--out", (dir / "whole.model").string()});
  INFO(whole.output);
  REQUIRE(whole.exit_code == 0);
  CHECK_THAT(whole.output, Catch::Contains("3 generator epochs"));

  // Stopped inside the second stage's first epoch (2 batches an epoch), then resumed.
  const std::string split = (dir / "split.model").string();
  const auto first = run_styleerd(
      {"train", "--config", config.string(), "--out", split, "--stop-after-batches", "3"});
  INFO(first.output);
  REQUIRE(first.exit_code == 0);
  CHECK_THAT(first.output, Catch::Contains("stopped in stage 2 of 2"));
  const auto rest = run_styleerd(
      {"train", "--config", config.string(), "--out", split, "--resume", split + ".ckpt"});
  INFO(rest.output);
  REQUIRE(rest.exit_code == 0);
  CHECK_THAT(rest.output, Catch::Contains("3 generator epochs"));
  CHECK(weights_of(dir / "whole.model") == weights_of(split));

  // Resumed past its last stage, the recipe trains nothing and says so.
  const auto finished = run_styleerd(
      {"train", "--config", config.string(), "--out", split, "--resume", split + ".ckpt"});
  CHECK(finished.exit_code == 0);
  CHECK_THAT(finished.output,
             Catch::Contains("nothing to train") && Catch::Contains("3 generator epochs"));
  CHECK(weights_of(dir / "whole.model") == weights_of(split));

  // A flag on the command line wins over the file's: another seed, other weights.
  const auto reseeded = run_styleerd({"train", "--config", config.string(), "--out",
                                      (dir / "seed.model").string(), "--seed", "4"});
  REQUIRE(reseeded.exit_code == 0);
  CHECK(weights_of(dir / "whole.model") != weights_of(dir / "seed.model"));

  // The model's notes hold the command and the config.
  styleerd::Result<styleerd::ModelFile> model =
      styleerd::read_model_file((dir / "whole.model").string());
  REQUIRE(model.ok());
  CHECK_THAT(model->notes, Catch::Contains("--config") && Catch::Contains("until_epoch"));
}

TEST_CASE("styleerd train --config: bad configs exit 2 and name the file and the key") {
  const fs::path dir = temp_dir("cli-config-bad");
  auto refused = [&](const std::string& text, const std::string& expected) {
    const fs::path config = dir / "bad.train.json";
    write_text(config, text);
    const auto run = run_styleerd({"train", "--config", config.string(), "--out",
                                   (dir / "m.model").string(), "--data", dir.string()});
    INFO(text << "\n" << run.output);
    CHECK(run.exit_code == 2);
    CHECK_THAT(run.output, Catch::Contains("bad.train.json") && Catch::Contains(expected));
    CHECK_FALSE(fs::exists(dir / "m.model"));
  };
  refused(R"({"epochz": 3})", "unknown key \"epochz\"");
  refused(R"({"epochs": [3]})", "\"epochs\" must be a number or a string");
  refused(R"({"quiet": 1})", "\"quiet\" is a switch");
  refused(R"({"batch": 1})", "--batch: 1 not in [2, 1000000]");
  refused(R"({"epochs": "many"})", "--epochs: 'many' is not a whole number");
  refused(R"({"help": true})", "\"help\" cannot be set");
  refused(R"({"config": "x.json"})", "\"config\" cannot be set");
  refused(R"([1, 2])", "a JSON object");
  refused(R"({"seed": 1,)", "not a JSON training config");
  refused(R"({"epochs": 4, "stages": [{"until_epoch": 2}]})", "\"epochs\" and \"stages\"");
  refused(R"({"stages": []})", "one or more stages");
  refused(R"({"stages": [{"w-adv": 1}]})", "stage 1 needs \"until_epoch\"");
  refused(R"({"stages": [{"until_epoch": 3}, {"until_epoch": 2}]})",
          "stage 2: until_epoch 2 must be above");
  refused(R"({"stages": [{"until_epoch": 2, "data": "x"}]})", "belongs to the whole config");
  refused(R"({"stages": [{"until_epoch": 2, "w-style": -1}]})", "--w-style: -1 not in [0, 100]");
  refused(std::string(5000, '[') + std::string(5000, ']'), "nest");

  // A value that starts with '-' is the key's value, not a flag: the run gets as far as the data.
  write_text(dir / "dash.json", R"({"neutral": "-x"})");
  const auto dash = run_styleerd({"train", "--config", (dir / "dash.json").string(), "--out",
                                  (dir / "m.model").string(), "--data", "/nonexistent/takes"});
  CHECK(dash.exit_code == 1);
  CHECK_THAT(dash.output, Catch::Contains("/nonexistent/takes: not a folder"));

  const auto missing =
      run_styleerd({"train", "--config", (dir / "none.json").string(), "--out", "m.model"});
  CHECK(missing.exit_code == 2);
  CHECK_THAT(missing.output, Catch::Contains("none.json"));

  write_text(dir / "staged.json", R"({"stages": [{"until_epoch": 2}]})");
  const auto epochs_too = run_styleerd({"train", "--config", (dir / "staged.json").string(),
                                        "--out", "m.model", "--data", "d", "--epochs", "5"});
  CHECK(epochs_too.exit_code == 2);
  CHECK_THAT(epochs_too.output, Catch::Contains("its stages set the epochs"));
}

}  // namespace
