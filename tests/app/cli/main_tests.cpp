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

// Subcommand names as main.cpp's kCommands lists them: {"info", styleerd::cli::run_info, ...}.
std::vector<std::string> commands_in_main_cpp() {
  std::ifstream in(styleerd::test::source_dir() / "app/cli/main.cpp");
  std::ostringstream text;
  text << in.rdbuf();
  const std::string source = text.str();
  const std::regex entry(R"re(\{\s*"([a-z0-9-]+)"\s*,\s*(?:OFFLINE\()?styleerd::cli::run_)re");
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
  CHECK_THAT(none.output, Catch::Contains("usage: styleerd COMMAND"));
  const auto unknown = run_styleerd({"frobnicate"});
  CHECK(unknown.exit_code == 2);
  CHECK_THAT(unknown.output, Catch::Contains("unknown command 'frobnicate'"));
  const auto bad_flag = run_styleerd({"info", "--no-such-flag"});
  CHECK(bad_flag.exit_code == 2);
  CHECK_THAT(bad_flag.output, Catch::Contains("unknown option --no-such-flag"));
}

TEST_CASE("styleerd: --help on every subcommand in main.cpp prints its usage", "[cli]") {
  const std::vector<std::string> commands = commands_in_main_cpp();
  REQUIRE(commands.size() >= 2);
  const auto help = run_styleerd({"--help"});
  CHECK(help.exit_code == 0);
  for (const std::string& name : commands) {
    INFO(name);
    CHECK_THAT(help.output, Catch::Contains("  " + name + " "));
    const auto run = run_styleerd({name, "--help"});
    CHECK(run.exit_code == 0);
    CHECK_THAT(run.output, Catch::StartsWith("usage: styleerd " + name));
  }
  // -h is the same flag (parsed once, in cli_args.cpp): one command shows it.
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
