#include <catch2/catch.hpp>
#include <filesystem>

#include "tests/app/cli/run_cli.h"
#include "tests/app/cli/test_model.h"
#include "tests/test_paths.h"

using styleerd::test::run_styleerd;

namespace {

// Every refusal names the flag (and the value), exits 2 and ends with the usage line; no
// evaluation starts (nothing is loaded: the judges' and model's paths are never reached).
void refused(const std::vector<std::string>& args, const std::string& message) {
  const auto run = run_styleerd(args);
  INFO(run.output);
  CHECK(run.exit_code == 2);
  CHECK_THAT(run.output, Catch::Contains(message));
  CHECK_THAT(run.output, Catch::Contains("usage: styleerd eval [options]") &&
                             Catch::Contains("'styleerd eval --help' describes every flag."));
  CHECK_THAT(run.output, !Catch::Contains("judges:"));
}

}  // namespace

TEST_CASE("styleerd eval: usage errors exit 2 and name the flag and the value", "[cli]") {
  refused({"eval", "--frobnicate"},
          "styleerd eval: The following argument was not expected: "
          "--frobnicate");
  refused({"eval", "extra"}, "The following argument was not expected: extra");
  refused({"eval", "--data"}, "styleerd eval: --data needs a value");
  refused({"eval", "--judge-epochs", "0"}, "styleerd eval: --judge-epochs: 0 not in [1, 100000]");
  refused({"eval", "--judge-minutes", "0"}, "--judge-minutes: 0 not in (0, 1000000]");
  refused({"eval", "--threads", "two"}, "--threads: 'two' is not a whole number");
  refused({"eval", "--seed", "-1"}, "--seed: -1 not in [0, 4294967295]");
  refused({"eval", "--max-per-group", "1e3"}, "--max-per-group: '1e3' is not a whole number");
  refused({"eval", "--no-foot-lock=maybe"}, "--no-foot-lock");
  refused({"eval", "--residual", "none"},
          "styleerd eval: --residual: 'none' is not fade, full or off");
  refused({"eval", "--min-knee-bend", "-5"}, "styleerd eval: --min-knee-bend: -5 not in [0, 180]");
  refused({"eval", "--mix-share", "1"}, "styleerd eval: --mix-share: 1 not in (0, 1)");
  // The stylizer's own path has no feet to follow; the lock's settings need the lock.
  refused({"eval", "--stylizer-path", "--feet-follow-input"},
          "styleerd eval: --feet-follow-input excludes --stylizer-path");
  refused({"eval", "--no-foot-lock", "--feet-follow-input"}, "--no-foot-lock excludes");
  refused({"eval", "--no-foot-lock", "--lock-whole-contact"}, "--no-foot-lock excludes");
}

TEST_CASE("styleerd eval --taught: its flags come together and are refused alone", "[cli]") {
  // --taught needs the taught model and the real takes to judge it by.
  refused({"eval", "--taught", "angry", "--taught-takes", "takes"},
          "styleerd eval: --taught requires --model");
  refused({"eval", "--taught", "angry", "--model", "m.model"},
          "styleerd eval: --taught requires --taught-takes");
  // The taught evaluation's own flags mean nothing without it.
  refused({"eval", "--taught-takes", "takes"}, "styleerd eval: --taught-takes requires --taught");
  refused({"eval", "--teaching-contents", "walk"},
          "styleerd eval: --teaching-contents requires --taught");
  refused({"eval", "--input-contents", "walk"},
          "styleerd eval: --input-contents requires --taught");
  refused({"eval", "--model", "m.model", "--taught-takes", "takes", "--taught"},
          "styleerd eval: --taught needs a value");
  refused({"eval", "--taught", "angry", "--model", "m.model", "--taught-takes"},
          "styleerd eval: --taught-takes needs a value");
}

TEST_CASE("styleerd eval --help describes the taught evaluation's flags", "[cli]") {
  const auto help = run_styleerd({"eval", "--help"});
  REQUIRE(help.exit_code == 0);
  CHECK_THAT(help.output, Catch::StartsWith("usage: styleerd eval [options]\n"));
  CHECK_THAT(help.output, Catch::Contains("a taught style:\n  --taught STYLE "));
  CHECK_THAT(help.output, Catch::Contains("  --taught-takes DIR "));
  CHECK_THAT(help.output, Catch::Contains("no take of\n"));
  CHECK_THAT(help.output, Catch::Contains("them trains the judge (default walk,run)\n"));
  CHECK_THAT(help.output, Catch::Contains("(empty: every content) (default walk,run)\n"));
  CHECK_THAT(help.output, Catch::Contains("  --judge-epochs N "));
}

TEST_CASE(
    "styleerd eval --taught: a style the model lacks and a missing takes folder exit 1 "
    "naming them",
    "[cli]") {
  SKIP_WITHOUT_MODEL();
  const std::string judges = (styleerd::test::source_dir() / "assets/models/judges.model").string();
  if (!std::filesystem::is_regular_file(judges)) {
    WARN("skipped: no judges at " << judges);
    return;
  }
  const std::string model = styleerd::test::model_for_tests();
  const auto unknown =
      run_styleerd({"eval", "--model", model, "--judges", judges, "--taught", "no-such-style",
                    "--taught-takes", "/nonexistent/takes", "--quiet"});
  INFO(unknown.output);
  CHECK(unknown.exit_code == 1);
  CHECK_THAT(unknown.output,
             Catch::Contains("styleerd eval: " + model + " has no style 'no-such-style'"));
  // A style the model has: the takes folder is read next, and its absence is named.
  const auto no_takes =
      run_styleerd({"eval", "--model", model, "--judges", judges, "--taught", "elderly",
                    "--taught-takes", "/nonexistent/takes", "--quiet"});
  INFO(no_takes.output);
  CHECK(no_takes.exit_code == 1);
  CHECK_THAT(no_takes.output, Catch::Contains("/nonexistent/takes: not a folder"));
}

TEST_CASE(
    "styleerd eval judges the transfers as `stylize` makes them, or by the stylizer's own path",
    "[cli]") {
  SKIP_WITHOUT_MODEL();
  SKIP_WITHOUT_SHARED_DATA("bandai2/val");
  namespace fs = std::filesystem;
  const fs::path judges = styleerd::test::source_dir() / "assets/models/judges.model";
  const fs::path motion = styleerd::test::source_dir() / "assets/models/motion_judges.txt";
  if (!fs::is_regular_file(judges) || !fs::is_regular_file(motion)) {
    WARN("skipped: no judges in assets/models");
    return;
  }
  // Two neutral and two elderly val/ takes, copied to a folder of their own (not committed).
  const fs::path dir = styleerd::test::temp_dir("cli-eval-paths");
  const fs::path val = styleerd::test::shared_data() / "bandai2/val";
  for (const char* name : {"dataset-2_walk_normal_008.bvh", "dataset-2_run_normal_008.bvh",
                           "dataset-2_walk_elderly_008.bvh", "dataset-2_run_elderly_008.bvh"}) {
    fs::copy_file(val / name, dir / name, fs::copy_options::overwrite_existing);
  }
  auto eval = [&](std::vector<std::string> flags) {
    std::vector<std::string> args = {"eval",
                                     "--data",
                                     dir.string(),
                                     "--model",
                                     styleerd::test::model_for_tests(),
                                     "--judges",
                                     judges.string(),
                                     "--motion-judges",
                                     motion.string(),
                                     "--quiet"};
    args.insert(args.end(), flags.begin(), flags.end());
    const auto run = run_styleerd(args);
    INFO(run.output);
    REQUIRE(run.exit_code == 0);
    // The tables, without the line that names the command, or the sentences with the time
    // the evaluation took.
    const size_t tables = run.output.find("### Headline");
    REQUIRE(tables != std::string::npos);
    std::string rest = run.output.substr(tables);
    for (size_t at = rest.find("Evaluation took"); at != std::string::npos;
         at = rest.find("Evaluation took", at)) {
      rest.erase(at, rest.find('.', at) - at);
    }
    return std::make_pair(run.output.substr(0, tables), rest);
  };
  const auto by_default = eval({});
  const auto stylizer_path = eval({"--stylizer-path"});
  const auto followed = eval({"--feet-follow-input"});
  CHECK_THAT(by_default.first, Catch::Contains("on the input's skeleton (stylize's path)"));
  CHECK_THAT(stylizer_path.first, Catch::Contains("on the model skeleton (the stylizer's path)"));
  CHECK_THAT(followed.first, Catch::Contains("feet following the input's"));
  CHECK(by_default.second != stylizer_path.second);
  CHECK(by_default.second != followed.second);
  CHECK(by_default.second == eval({}).second);
}
