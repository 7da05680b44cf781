#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "core/io/atomic_file.h"
#include "core/io/motion_file.h"
#include "core/model/model_file.h"
#include "tests/app/cli/run_cli.h"
#include "tests/core/model/model_skeleton_fixture.h"
#include "tests/test_paths.h"

using styleerd::test::run_styleerd;
using styleerd::test::temp_dir;

namespace {

namespace fs = std::filesystem;

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// A tiny model trained by `styleerd train` on four fixture takes (its folder is also the
// neutral folder), and two clips of a new style.
struct Tiny {
  fs::path data, model;
  std::vector<std::string> clips;
};

Tiny tiny(const std::string& tag) {
  Tiny t;
  t.data = temp_dir(tag + "-data");
  const char* takes[][2] = {
      {"walk", "normal"}, {"walk", "proud"}, {"run", "normal"}, {"run", "proud"}};
  int id = 1;
  for (const auto& take : takes) {
    const styleerd::Clip clip = styleerd::test::walking_fixture(40, 0.2f * id);
    const std::string file =
        std::string("dataset-2_") + take[0] + "_" + take[1] + "_00" + std::to_string(id++) + ".bvh";
    REQUIRE(styleerd::write_motion(clip, (t.data / file).string()).ok());
  }
  t.model = temp_dir(tag + "-model") / "tiny.model";
  const auto trained =
      run_styleerd({"train", "--data", t.data.string(), "--out", t.model.string(), "--epochs", "1",
                    "--classifier-epochs", "1", "--batch", "4", "--quiet"});
  INFO(trained.output);
  REQUIRE(trained.exit_code == 0);
  const fs::path clips = temp_dir(tag + "-clips");
  for (int k = 0; k < 2; ++k) {
    t.clips.push_back((clips / ("sneak_" + std::to_string(k) + ".bvh")).string());
    REQUIRE(
        styleerd::write_motion(styleerd::test::walking_fixture(36 + 4 * k, 0.3f), t.clips[k]).ok());
  }
  return t;
}

std::vector<std::string> teach_args(const Tiny& t, const fs::path& out) {
  std::vector<std::string> args = {"teach", "--name", "sneaky"};
  args.insert(args.end(), t.clips.begin(), t.clips.end());
  for (const std::string& a :
       {std::string("--model"), t.model.string(), std::string("--neutral"), t.data.string(),
        std::string("-o"), out.string(), std::string("--steps"), std::string("3"),
        std::string("--batch"), std::string("4"), std::string("--quiet")}) {
    args.push_back(a);
  }
  return args;
}

}  // namespace

TEST_CASE("styleerd teach: usage errors exit 2 and name the flag and the value", "[cli]") {
  auto refused = [](const std::vector<std::string>& args, const std::string& message) {
    const auto run = run_styleerd(args);
    INFO(run.output);
    CHECK(run.exit_code == 2);
    CHECK_THAT(run.output, Catch::Contains(message));
    // The usage line and where the flags are described follow every refusal.
    CHECK_THAT(run.output, Catch::Contains("usage: styleerd teach [options] CLIP...") &&
                               Catch::Contains("'styleerd teach --help' describes every flag."));
  };
  const std::vector<std::string> ok = {"teach", "--name", "x", "a.bvh", "-o", "x.model"};
  auto with = [&ok](std::vector<std::string> extra) {
    std::vector<std::string> args = ok;
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
  };
  refused({"teach", "a.bvh", "-o", "x.model"}, "styleerd teach: --name is required");
  refused({"teach", "--name", "x", "a.bvh"}, "styleerd teach: --output is required");
  refused({"teach", "--name", "x", "-o", "x.model"}, "styleerd teach: CLIP is required");
  refused(with({"--stepz"}), "styleerd teach: The following argument was not expected: --stepz");
  refused(with({"--steps"}), "styleerd teach: --steps needs a value");
  refused({"teach", "--name", "x", "a.bvh", "-o"}, "styleerd teach: --output needs a value");
  refused(with({"--steps", "0"}), "styleerd teach: --steps: 0 not in [1, 1000000]");
  refused(with({"--steps", "many"}), "--steps: 'many' is not a whole number");
  refused(with({"--steps", "2.5"}), "--steps: '2.5' is not a whole number");
  refused(with({"--batch", "1"}), "--batch: 1 not in [2, 1000000]");
  refused(with({"--neutral-takes", "0"}), "--neutral-takes: 0 not in [1, 1000000]");
  refused(with({"--threads", "0"}), "--threads: 0 not in [1, 1024]");
  refused(with({"--time-limit-min", "-1"}), "--time-limit-min: -1 not in [0, 1000000]");
  refused(with({"--lr-g", "1"}), "--lr-g: 1 not in (0, 1)");
  refused(with({"--lr-d", "0"}), "--lr-d: 0 not in (0, 1)");
  refused(with({"--lr-d", "fast"}), "--lr-d: 'fast' is not a number");
  for (const char* flag : {"--w-adv", "--w-rec", "--w-per", "--w-content", "--w-mismatch"}) {
    refused(with({flag, "1001"}), std::string(flag) + ": 1001 not in [0, 1000]");
  }
  refused(with({"--quiet=maybe"}), "--quiet");

  const auto help = run_styleerd({"teach", "--help"});
  CHECK(help.exit_code == 0);
  CHECK_THAT(help.output, Catch::StartsWith("usage: styleerd teach [options] CLIP...\n"));
  for (const char* flag : {"--name NAME", "--model MODEL", "--neutral DIR", "-o,--output NEW.model",
                           "--time-limit-min M", "--keep-closest", "--no-checkpoint"}) {
    CHECK_THAT(help.output, Catch::Contains(flag));
  }
  // Each flag's range and default come from its one declaration.
  CHECK_THAT(help.output, Catch::Contains("(a whole number in [1, 1000000]; default 400)"));
  CHECK_THAT(help.output, Catch::Contains("(in [0, 1000]; default 4)"));
}

TEST_CASE("styleerd teach: bad inputs exit 1 naming the file and leave -o alone", "[cli]") {
  const Tiny t = tiny("cli-teach-bad");
  const fs::path dir = temp_dir("cli-teach-bad-out");
  const fs::path out = dir / "taught.model";
  REQUIRE(styleerd::write_file_atomically(out.string(), "keep me").ok());

  std::vector<std::string> missing = teach_args(t, out);
  missing[3] = (dir / "no_such_clip.bvh").string();
  const auto no_clip = run_styleerd(missing);
  CHECK(no_clip.exit_code == 1);
  CHECK_THAT(no_clip.output,
             Catch::Contains("no_such_clip.bvh") && Catch::Contains("no such file"));

  const fs::path broken = dir / "broken.bvh";
  std::ofstream(broken) << "HIERARCHY\nROOT Hips\n{\n";
  std::vector<std::string> unreadable = teach_args(t, out);
  unreadable[3] = broken.string();
  const auto bad_clip = run_styleerd(unreadable);
  CHECK(bad_clip.exit_code == 1);
  CHECK_THAT(bad_clip.output, Catch::Contains("broken.bvh"));

  std::vector<std::string> known = teach_args(t, out);
  known[2] = "proud";
  const auto existing = run_styleerd(known);
  CHECK(existing.exit_code == 1);
  CHECK_THAT(existing.output, Catch::Contains("already has a style 'proud'"));

  std::vector<std::string> no_neutral = teach_args(t, out);
  no_neutral[8] = (dir / "no_such_folder").string();
  const auto neutral = run_styleerd(no_neutral);
  CHECK(neutral.exit_code == 1);
  CHECK_THAT(neutral.output, Catch::Contains("no_such_folder") && Catch::Contains("not a folder"));

  const auto folder_out = run_styleerd(teach_args(t, dir));
  CHECK(folder_out.exit_code == 1);
  CHECK_THAT(folder_out.output, Catch::Contains("is a folder"));
  const auto nowhere = run_styleerd(teach_args(t, dir / "missing" / "m.model"));
  CHECK(nowhere.exit_code == 1);
  CHECK_THAT(nowhere.output, Catch::Contains("does not exist"));

  CHECK(read_text(out) == "keep me");
}

TEST_CASE("styleerd teach: the taught model stylizes to the new style and shows it in info",
          "[cli]") {
  const Tiny t = tiny("cli-teach");
  const fs::path out = temp_dir("cli-teach-out") / "taught.model";
  std::vector<std::string> args = teach_args(t, out);
  args.push_back("--progress-lines");  // what the editor reads, one line a step, with --quiet
  const auto run = run_styleerd(args);
  INFO(run.output);
  REQUIRE(run.exit_code == 0);
  CHECK_THAT(run.output, Catch::Contains("taught style 'sneaky' from 2 clips") &&
                             Catch::Contains("starting from proud's branch"));
  CHECK_THAT(run.output, Catch::Contains("progress 1 3\n") && Catch::Contains("progress 2 3\n") &&
                             Catch::Contains("progress 3 3\n"));
  CHECK_THAT(run.output, !Catch::Contains("progress 4 3"));
  const auto info = run_styleerd({"info", out.string()});
  CHECK(info.exit_code == 0);
  CHECK_THAT(info.output, Catch::Contains("styles:     3: normal, proud, sneaky"));
  CHECK_THAT(info.output, Catch::Contains("styleerd teach --name sneaky"));
  const fs::path stylized = temp_dir("cli-teach-stylized") / "out.bvh";
  const auto stylize = run_styleerd({"stylize", t.clips[0], "--model", out.string(), "--style",
                                     "sneaky", "-o", stylized.string()});
  INFO(stylize.output);
  CHECK(stylize.exit_code == 0);
  CHECK(fs::exists(stylized));
}
