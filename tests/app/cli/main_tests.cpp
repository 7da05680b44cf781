// The `styleerd` command table: every subcommand listed in app/cli/main.cpp answers --help.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "tests/app/cli/run_cli.h"
#include "tests/test_paths.h"

using styleerd::test::run_styleerd;

namespace {

// Subcommand names as main.cpp's kCommands lists them: {"info", styleerd::cli::info_command, ...}.
std::vector<std::string> commands_in_main_cpp() {
  std::ifstream in(styleerd::test::source_dir() / "app/cli/main.cpp");
  std::ostringstream text;
  text << in.rdbuf();
  const std::string source = text.str();
  const std::regex entry(
      R"re(\{\s*"([a-z0-9-]+)"\s*,\s*(?:OFFLINE\()?styleerd::cli::[a-z_]+_command)re");
  std::vector<std::string> names;
  for (auto it = std::sregex_iterator(source.begin(), source.end(), entry);
       it != std::sregex_iterator(); ++it) {
    names.push_back((*it)[1]);
  }
  return names;
}

}  // namespace

TEST_CASE("styleerd: no command and an unknown command are usage errors", "[cli]") {
  const auto none = run_styleerd({});
  CHECK(none.exit_code == 2);
  CHECK_THAT(none.output, Catch::Contains("usage: styleerd [options] COMMAND"));
  const auto unknown = run_styleerd({"frobnicate"});
  CHECK(unknown.exit_code == 2);
  CHECK_THAT(unknown.output,
             Catch::Contains("unknown command 'frobnicate'") && Catch::Contains("  info "));
  const auto bad_top_flag = run_styleerd({"--frobnicate"});
  CHECK(bad_top_flag.exit_code == 2);
  CHECK_THAT(bad_top_flag.output, Catch::Contains("--frobnicate"));
  const auto bad_flag = run_styleerd({"info", "--no-such-flag"});
  CHECK(bad_flag.exit_code == 2);
  CHECK_THAT(bad_flag.output,
             Catch::Contains("styleerd info: The following argument was not expected: "
                             "--no-such-flag\nusage: styleerd info [options] FILE\n"));
}

TEST_CASE("styleerd: a flag's bad value is refused naming the flag and the value", "[cli]") {
  const std::string file = styleerd::test::test_data("bvh/six_channels.bvh");
  auto refused = [&](const std::vector<std::string>& args, const std::string& message) {
    const auto run = run_styleerd(args);
    INFO(run.output);
    CHECK(run.exit_code == 2);
    CHECK_THAT(run.output, Catch::Contains(message));
    CHECK_THAT(run.output, !Catch::Contains("joints:"));
  };
  refused({"info", file, "--fps"}, "styleerd info: --fps needs a value");
  refused({"info", file, "--fps", "abc"}, "styleerd info: --fps: 'abc' is not a number");
  refused({"info", file, "--fps", "10x"}, "--fps: '10x' is not a number");
  refused({"info", file, "--fps", "nan"}, "--fps: 'nan' is not a number");
  refused({"info", file, "--fps", "0"}, "--fps: 0 not in (0, 1000]");
  refused({"info", file, "--fps=2000"}, "--fps: 2000 not in (0, 1000]");
  refused({"info", file, "--animation", "2.5"}, "--animation: '2.5' is not a whole number");
  refused({"info", file, "--animation", "-1"}, "--animation: -1 not in [0, 1000000]");
  refused({"info", file, "--joints=maybe"}, "--joints");
  refused({"bench", "--repeats", "0"}, "styleerd bench: --repeats: 0 not in [1, 1000]");
  refused({"stylize", "in.bvh", "-o", "o.bvh", "--style", "x", "--alpha", "1.5"},
          "styleerd stylize: --alpha: 1.5 not in [0, 1]");
  // A value in range is taken, and the last of a flag given twice wins.
  const auto twice = run_styleerd({"info", file, "--unit", "furlong", "--unit", "cm"});
  CHECK(twice.exit_code == 2);  // every value given is checked
  const auto last = run_styleerd({"info", file, "--unit", "m", "--unit", "cm"});
  CHECK(last.exit_code == 0);
  CHECK_THAT(last.output, Catch::Contains("unit:       cm"));
}

TEST_CASE("styleerd: --help on every subcommand in main.cpp prints its usage", "[cli]") {
  const std::vector<std::string> commands = commands_in_main_cpp();
  REQUIRE(commands.size() >= 2);
  const auto help = run_styleerd({"--help"});
  CHECK(help.exit_code == 0);
  CHECK_THAT(help.output, Catch::StartsWith("usage: styleerd [options] COMMAND\n"));
  const auto help_word = run_styleerd({"help"});
  CHECK(help_word.exit_code == 0);
  CHECK(help_word.output == help.output);
  for (const std::string& name : commands) {
    INFO(name);
    CHECK_THAT(help.output, Catch::Contains("  " + name + " "));
    const auto run = run_styleerd({name, "--help"});
    CHECK(run.exit_code == 0);
    CHECK_THAT(run.output, Catch::StartsWith("usage: styleerd " + name));
  }
  // -h is the same flag: one command shows it.
  const auto short_flag = run_styleerd({commands.front(), "-h"});
  CHECK(short_flag.exit_code == 0);
  CHECK_THAT(short_flag.output, Catch::StartsWith("usage: styleerd " + commands.front()));
}

TEST_CASE("styleerd: the runtime under the LibTorch tools' name refuses instead of running itself",
          "[cli]") {
  // A user who copies `styleerd` as styleerd-train: an offline command must end with a
  // message, not exec the same binary forever.
  const std::filesystem::path dir = styleerd::test::temp_dir("cli-renamed-runtime");
  const std::filesystem::path copy = dir / "styleerd-train";
  std::filesystem::copy_file(STYLEERD_CLI_PATH, copy,
                             std::filesystem::copy_options::overwrite_existing);
  std::filesystem::permissions(copy, std::filesystem::perms::owner_all);
  const std::string command = "timeout 20 " + styleerd::test::shell_quote(copy.string()) +
                              " train --data /nonexistent --out /nonexistent/m.model 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  REQUIRE(pipe != nullptr);
  std::string output;
  char buffer[4096];
  for (size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) output.append(buffer, n);
  const int status = pclose(pipe);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 1);  // not 124, the timeout's
  CHECK_THAT(output, Catch::Contains("is the runtime styleerd under that name"));
}

TEST_CASE("styleerd: a command's help is generated from its flags' declarations", "[cli]") {
  const auto run = run_styleerd({"stylize", "--help"});
  REQUIRE(run.exit_code == 0);
  CHECK_THAT(run.output, Catch::StartsWith("usage: styleerd stylize [options] IN...\n"));
  // Each flag with its value's name, help, range and default, from the one declaration.
  CHECK_THAT(run.output,
             Catch::Matches(R"([\s\S]*\n  --alpha A +intensity, 0 = the input as it is \.\. 1 = )"
                            R"(full style \(in \[0, 1\]; default 1\)\n[\s\S]*)"));
  CHECK_THAT(run.output, Catch::Contains("  -o,--output OUT"));
  CHECK_THAT(run.output, Catch::Contains("  --mix S2:W "));
  CHECK_THAT(run.output, Catch::Contains("batch form only:\n"));
  const auto bench = run_styleerd({"bench", "--help"});
  CHECK_THAT(bench.output, Catch::Contains("(a whole number in [1, 1000]; default 9)"));
}
