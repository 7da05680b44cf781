// The editor's Teach new style without a window: name checks, the default output path, the
// child's command line, progress lines, finding styleerd-train, and the child run end to end
// with a stand-in for styleerd-train (a shell script that prints progress lines, writes its
// -o file, fails or waits to be stopped, as the environment says): a success moves the part
// file to the output, a failure says the command's reason, a cancel and a failure leave no
// file, a stop keeps the best so far, and nothing ever replaces an existing file.
#include "app/studio/teach_job.h"

#include <sys/stat.h>

#include <catch2/catch.hpp>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "tests/test_paths.h"

using namespace styleerd;
using namespace styleerd::studio;
namespace fs = std::filesystem;

namespace {

void write_file(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// The stand-in: FAKE_TEACH=ok (default) prints every step and writes -o; fail prints the
// command's error and exits 1; nowrite exits 0 writing nothing; slow writes -o and its
// checkpoint at once (as the command's checkpoints do) and prints a step every 50 ms until
// SIGINT (then exits 0 as after the last step) or SIGTERM. FAKE_TEACH_ARGS names a file that
// gets the arguments, one a line.
fs::path fake_tools(const fs::path& dir) {
  const fs::path tools = dir / "styleerd-train";
  write_file(tools, R"sh(#!/bin/sh
out=""; steps=3
[ -n "$FAKE_TEACH_ARGS" ] && printf '%s\n' "$@" > "$FAKE_TEACH_ARGS"
while [ $# -gt 0 ]; do
  case "$1" in -o) out=$2; shift ;; --steps) steps=$2; shift ;; esac
  shift
done
case "${FAKE_TEACH:-ok}" in
  fail) echo "teach: loading"; echo "styleerd teach: clip.bvh: not a humanoid biped" >&2; exit 1 ;;
  nowrite) exit 0 ;;
  slow)
    trap 'echo "teach: cancelled at step $i; keeping the best so far"; printf best > "$out"; exit 0' INT
    printf part > "$out"; printf ckpt > "$out.ckpt.model"
    i=0
    while :; do i=$((i+1)); echo "progress $i 1000"; sleep 0.05; done ;;
  *)
    echo "teach: 1 clips (31 windows)"
    i=1
    while [ $i -le $steps ]; do echo "progress $i $steps"; i=$((i+1)); done
    echo "taught style 'sneaky' from 1 clips"
    printf model > "$out" ;;
esac
)sh");
  fs::permissions(tools, fs::perms::owner_all);
  return tools;
}

struct Setup {
  fs::path dir, out_dir, tools, clip;
  TeachRequest request;
};

Setup setup(const std::string& tag) {
  Setup s;
  s.dir = styleerd::test::temp_dir(tag);
  s.out_dir = s.dir / "models";
  fs::create_directories(s.out_dir);
  s.tools = fake_tools(s.dir);
  s.clip = s.dir / "sneak.bvh";
  write_file(s.clip, "HIERARCHY\n");
  write_file(s.out_dir / "mine.model", "the user's model");
  s.request.tools = s.tools.string();
  s.request.name = "sneaky";
  s.request.clips = {s.clip.string()};
  s.request.model_path = (s.out_dir / "mine.model").string();
  s.request.out_path = (s.out_dir / "mine_sneaky.model").string();
  s.request.steps = 3;
  return s;
}

// Polls until the run ends (fails the test after 30 s); the last progress.
TeachJob::Progress wait_end(TeachJob& job) {
  const auto t0 = std::chrono::steady_clock::now();
  while (job.progress().running) {
    REQUIRE(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(30));
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  job.join();
  return job.progress();
}

void wait_step(TeachJob& job, int step) {
  const auto t0 = std::chrono::steady_clock::now();
  while (job.progress().step < step) {
    REQUIRE(job.progress().running);
    REQUIRE(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(30));
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

// The environment variable for one test.
struct ScopedEnv {
  std::string name;
  ScopedEnv(const std::string& n, const std::string& value) : name(n) {
    ::setenv(n.c_str(), value.c_str(), 1);
  }
  ~ScopedEnv() { ::unsetenv(name.c_str()); }
};

}  // namespace

TEST_CASE("style_name_problem refuses empty, long, odd and duplicate names", "[studio][teach]") {
  const std::vector<std::string> styles = {"active", "elderly", "normal"};
  CHECK(style_name_problem("", styles) == "Give the new style a name");
  CHECK_THAT(style_name_problem(std::string(33, 'a'), styles),
             Catch::Contains("longer than 32 characters"));
  CHECK(style_name_problem(std::string(32, 'a'), styles).empty());
  for (const char* bad : {"two words", "a/b", "x.y", "sad!", "caf\xc3\xa9"}) {
    INFO(bad);
    CHECK_THAT(style_name_problem(bad, styles),
               Catch::Contains("only letters, digits, '-' and '_'"));
  }
  CHECK_THAT(style_name_problem("a b", styles), Catch::Contains("(not ' ')"));
  CHECK(style_name_problem("elderly", styles) == "The model already has a style 'elderly'");
  CHECK(style_name_problem("Elderly", styles) == "The model already has a style 'elderly'");
  CHECK(style_name_problem("sneaky-2_b", styles).empty());
}

TEST_CASE("taught_model_path and teach_part_path sit beside the model", "[studio][teach]") {
  CHECK(taught_model_path("/m/styleerd_default.model", "angry") ==
        "/m/styleerd_default_angry.model");
  CHECK(taught_model_path("rel/x.model", "a-b") == "rel/x_a-b.model");
  CHECK(teach_part_path("/m/x_angry.model") == "/m/.x_angry.model.teaching");
}

TEST_CASE("teach_command: the child's arguments", "[studio][teach]") {
  TeachRequest r;
  r.tools = "/bin/styleerd-train";
  r.name = "angry";
  r.clips = {"/data/a.bvh", "/data/b b.glb"};
  r.model_path = "/m/base.model";
  r.out_path = "/out/base_angry.model";
  r.steps = 50;
  CHECK(teach_command(r) == std::vector<std::string>{
                                "/bin/styleerd-train", "teach", "--name", "angry", "--model",
                                "/m/base.model", "-o", "/out/.base_angry.model.teaching", "--steps",
                                "50", "--progress-lines", "/data/a.bvh", "/data/b b.glb"});
  r.neutral_dir = "/neutral";
  r.neutral_takes = 8;
  r.clips = {"-odd.bvh"};  // a relative clip becomes absolute: never read as a flag
  const std::vector<std::string> argv = teach_command(r);
  REQUIRE(argv.size() == 16);
  CHECK(std::vector<std::string>(argv.begin() + 10, argv.begin() + 14) ==
        std::vector<std::string>{"--neutral", "/neutral", "--neutral-takes", "8"});
  CHECK(argv[14] == "--progress-lines");
  CHECK(argv[15] == (fs::current_path() / "-odd.bvh").string());
}

TEST_CASE("parse_progress_line reads 'progress STEP STEPS' and nothing else", "[studio][teach]") {
  const std::optional<TeachStep> p = parse_progress_line("progress 12 400");
  REQUIRE(p);
  CHECK(p->step == 12);
  CHECK(p->steps == 400);
  CHECK(parse_progress_line("progress 0 5"));
  CHECK(parse_progress_line("progress 5 5"));
  for (const char* bad :
       {"", "progress", "progress 3", "progress 6 5", "progress -1 5", "progress 1 0",
        "progress 1 5 x", "progress a 5", "teach sneaky: step 1/3  33%", "Progress 1 5"}) {
    INFO(bad);
    CHECK_FALSE(parse_progress_line(bad));
  }
}

TEST_CASE("find_offline_tools: $STYLEERD_TRAIN, beside the editor, the build tree's app/cli",
          "[studio][teach]") {
  const fs::path dir = styleerd::test::temp_dir("teach-find");
  fs::create_directories(dir / "build/app/studio");
  fs::create_directories(dir / "build/app/cli");
  const fs::path editor = dir / "build/app/studio/styleerd-studio";
  write_file(editor, "");
  {
    const ScopedEnv path("PATH", "/nonexistent");
    CHECK(find_offline_tools(editor.string()).empty());
    const fs::path in_cli = fake_tools(dir / "build/app/cli");
    CHECK(find_offline_tools(editor.string()) == in_cli.string());
    const fs::path beside = fake_tools(dir / "build/app/studio");
    CHECK(find_offline_tools(editor.string()) == beside.string());
    fs::remove(beside);
    fs::remove(in_cli);
  }
  {
    fs::create_directories(dir / "bin");
    const fs::path on_path = fake_tools(dir / "bin");
    const ScopedEnv path("PATH", "/nonexistent:" + (dir / "bin").string());
    CHECK(find_offline_tools(editor.string()) == on_path.string());
  }
  const fs::path other = fake_tools(dir);
  {
    const ScopedEnv env("STYLEERD_TRAIN", other.string());
    CHECK(find_offline_tools(editor.string()) == other.string());
  }
  fs::permissions(other, fs::perms::owner_read | fs::perms::owner_write);
  const ScopedEnv env("STYLEERD_TRAIN", other.string());
  CHECK(find_offline_tools(editor.string()).empty());  // named, but not executable
}

TEST_CASE("TeachJob: a run moves the taught model to the output and leaves nothing else",
          "[studio][teach]") {
  Setup s = setup("teach-ok");
  const fs::path args_file = s.dir / "args.txt";
  const ScopedEnv args("FAKE_TEACH_ARGS", args_file.string());
  TeachJob job;
  REQUIRE(job.start(s.request).ok());
  const TeachJob::Progress p = wait_end(job);
  CHECK(p.finished);
  CHECK(p.ok);
  CHECK_FALSE(p.cancelled);
  CHECK_FALSE(p.stopped);
  CHECK(p.error.empty());
  CHECK(p.step == 3);
  CHECK(p.steps == 3);
  CHECK(p.first_step_seconds > 0);
  CHECK(p.first_step_seconds <= p.seconds);
  CHECK(p.status == "taught style 'sneaky' from 1 clips");
  CHECK(job.messages() == std::vector<std::string>{"teach: 1 clips (31 windows)",
                                                   "taught style 'sneaky' from 1 clips"});
  CHECK(job.messages().empty());
  CHECK(test::file_bytes(s.request.out_path) == "model");
  CHECK(test::file_bytes(s.out_dir / "mine.model") == "the user's model");
  CHECK(styleerd::test::file_names(s.out_dir) ==
        std::vector<std::string>{"mine.model", "mine_sneaky.model"});
  // The child got the command line teach_command builds.
  std::vector<std::string> got;
  std::istringstream lines(test::file_bytes(args_file));
  for (std::string line; std::getline(lines, line);) got.push_back(line);
  const std::vector<std::string> want = teach_command(s.request);
  CHECK(got == std::vector<std::string>(want.begin() + 1, want.end()));
}

TEST_CASE("TeachJob: a failed run gives the command's reason and leaves no file",
          "[studio][teach]") {
  Setup s = setup("teach-fail");
  TeachJob job;
  {
    const ScopedEnv mode("FAKE_TEACH", "fail");
    REQUIRE(job.start(s.request).ok());
    const TeachJob::Progress p = wait_end(job);
    CHECK(p.finished);
    CHECK_FALSE(p.ok);
    CHECK_FALSE(p.cancelled);
    CHECK(p.error == "clip.bvh: not a humanoid biped");
    CHECK(styleerd::test::file_names(s.out_dir) == std::vector<std::string>{"mine.model"});
  }
  {
    // Success without a model written is a failure too.
    const ScopedEnv mode("FAKE_TEACH", "nowrite");
    REQUIRE(job.start(s.request).ok());
    const TeachJob::Progress p = wait_end(job);
    CHECK_FALSE(p.ok);
    CHECK_THAT(p.error, Catch::Contains("ended without writing"));
    CHECK(styleerd::test::file_names(s.out_dir) == std::vector<std::string>{"mine.model"});
  }
}

TEST_CASE("TeachJob: cancel stops the child and keeps nothing, stop keeps the best so far",
          "[studio][teach]") {
  Setup s = setup("teach-cancel");
  const ScopedEnv mode("FAKE_TEACH", "slow");
  TeachJob job;
  REQUIRE(job.start(s.request).ok());
  wait_step(job, 2);
  CHECK(job.progress().steps == 1000);
  CHECK(job.progress().running);
  // While it runs, the part file and its checkpoint are hidden names, not the output.
  CHECK_FALSE(fs::exists(s.request.out_path));
  CHECK(fs::exists(teach_part_path(s.request.out_path)));
  CHECK_FALSE(job.start(s.request).ok());  // one run at a time
  job.cancel();
  TeachJob::Progress p = wait_end(job);
  CHECK(p.finished);
  CHECK(p.cancelled);
  CHECK_FALSE(p.ok);
  CHECK(p.error.empty());
  CHECK(styleerd::test::file_names(s.out_dir) == std::vector<std::string>{"mine.model"});
  CHECK(test::file_bytes(s.out_dir / "mine.model") == "the user's model");

  REQUIRE(job.start(s.request).ok());
  wait_step(job, 2);
  job.stop_and_keep();
  p = wait_end(job);
  CHECK(p.ok);
  CHECK(p.stopped);
  CHECK_FALSE(p.cancelled);
  CHECK_THAT(p.status, Catch::Contains("keeping the best so far"));
  CHECK(test::file_bytes(s.request.out_path) == "best");
  CHECK(styleerd::test::file_names(s.out_dir) ==
        std::vector<std::string>{"mine.model", "mine_sneaky.model"});
}

TEST_CASE("TeachJob: the editor's end cancels a run", "[studio][teach]") {
  Setup s = setup("teach-destroy");
  const ScopedEnv mode("FAKE_TEACH", "slow");
  {
    TeachJob job;
    REQUIRE(job.start(s.request).ok());
    wait_step(job, 1);
  }
  CHECK(styleerd::test::file_names(s.out_dir) == std::vector<std::string>{"mine.model"});
}

TEST_CASE("TeachJob: refusals start nothing and touch no file", "[studio][teach]") {
  Setup s = setup("teach-refuse");
  TeachJob job;
  auto refused = [&](TeachRequest r) {
    const Status status = job.start(std::move(r));
    CHECK_FALSE(job.progress().running);
    return status.ok() ? std::string("(started)") : status.error();
  };
  TeachRequest r = s.request;
  r.out_path = s.request.model_path;  // the user's model
  CHECK_THAT(refused(r), Catch::Contains("mine.model exists; choose another name or file"));
  CHECK(test::file_bytes(s.out_dir / "mine.model") == "the user's model");
  r = s.request;
  r.out_path = (s.dir / "missing" / "x.model").string();
  CHECK_THAT(refused(r), Catch::Contains("missing does not exist"));
  r = s.request;
  r.clips = {};
  CHECK(refused(r) == "no clips of the new style chosen");
  r.clips.assign(21, s.clip.string());
  CHECK(refused(r) == "21 clips chosen; a style is taught from 1 to 20");
  r.clips = {(s.dir / "gone.bvh").string()};
  CHECK(refused(r) == (s.dir / "gone.bvh").string() + ": no such file");
  r = s.request;
  r.name = "a b";
  CHECK_THAT(refused(r), Catch::Contains("only letters"));
  r = s.request;
  r.tools = (s.dir / "sneak.bvh").string();  // not executable
  CHECK_THAT(refused(r), Catch::Contains("is not an executable file"));
  r.tools = "";
  CHECK_THAT(refused(r), Catch::Contains("needs the LibTorch tools (styleerd-train)"));
  r = s.request;
  r.steps = 0;
  CHECK(refused(r) == "the number of steps must be at least 1");
  CHECK(styleerd::test::file_names(s.out_dir) == std::vector<std::string>{"mine.model"});
}

TEST_CASE("TeachJob::Progress::seconds_left: the rate after the first step", "[studio][teach]") {
  TeachJob::Progress p;
  p.steps = 10;
  p.step = 1;
  p.seconds = 30.0;
  p.first_step_seconds = 30.0;
  CHECK(p.seconds_left() < 0);  // loading took the first 30 s: no rate yet
  p.step = 3;
  p.seconds = 34.0;  // 2 s a step since step 1
  CHECK(p.seconds_left() == Approx(14.0).margin(1e-9));
  p.step = 10;
  p.seconds = 48.0;
  CHECK(p.seconds_left() == Approx(0.0).margin(1e-9));
}
