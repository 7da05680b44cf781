// styleerd: the editor's work without a window. This file builds two binaries (commands.h):
// `styleerd`, the runtime without LibTorch, and `styleerd-train` (STYLEERD_TRAIN_BINARY),
// the offline tools with it. The runtime hands offline commands and --torch to
// styleerd-train beside it.
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "app/cli/commands.h"
#include "app/flags/flags.h"

#ifdef STYLEERD_TRAIN_BINARY
#include "core/model/torch_generator.h"
#include "core/model/torch_util.h"
#define OFFLINE(run) run
#else
#define OFFLINE(run) nullptr
#endif

namespace {

using styleerd::cli::CliContext;

struct Command {
  const char* name;
  // Declares the command's flags; null: an offline command, run by styleerd-train.
  styleerd::cli::CommandRun (*declare)(CLI::App&);
  const char* summary;
};

// Every subcommand, once.
constexpr Command kCommands[] = {
    {"info", styleerd::cli::info_command, "show what a motion file holds"},
    {"convert", styleerd::cli::convert_command, "convert between BVH, glTF and GLB"},
    {"stylize", styleerd::cli::stylize_command, "stylize a motion file with a Style-ERD model"},
    {"map", styleerd::cli::map_command, "show how a file's skeleton maps onto the model's"},
    {"bench", styleerd::cli::bench_command, "measure the stylizer's speed on this machine"},
    {"eval", OFFLINE(styleerd::cli::eval_command),
     "evaluate a Style-ERD model (FMD, style/content accuracy)"},
    {"train", OFFLINE(styleerd::cli::train_command),
     "train a Style-ERD model on a folder of BVH files"},
    {"teach", OFFLINE(styleerd::cli::teach_command),
     "add a style to a copy of a model, taught from a few clips"},
};

constexpr const char* kOfflineTools = "styleerd-train";

#ifdef STYLEERD_TRAIN_BINARY
// The LibTorch generator on one thread, as the stylizer runs.
styleerd::Result<std::unique_ptr<styleerd::GeneratorBackend>> torch_generator(
    const styleerd::StylizerModel& model) {
  styleerd::set_torch_threads(1);
  return styleerd::make_torch_generator(model);
}
#endif

// Runs the same command line with styleerd-train from this binary's folder.
int run_offline_tools(int argc, char** argv, const std::string& why) {
  std::error_code error;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", error);
  const std::filesystem::path tools = self.parent_path() / kOfflineTools;
  if (error || ::access(tools.c_str(), X_OK) != 0) {
    std::fprintf(stderr,
                 "styleerd: %s needs the LibTorch tools (%s), which are not installed beside "
                 "%s\n",
                 why.c_str(), kOfflineTools, error ? "this program" : self.c_str());
    return 1;
  }
  // The runtime copied or renamed to the tools' name would run itself forever.
  if (std::filesystem::equivalent(self, tools, error)) {
    std::fprintf(stderr,
                 "styleerd: %s needs the LibTorch tools (%s), but %s is the runtime styleerd "
                 "under that name; install the real %s from the build beside it\n",
                 why.c_str(), kOfflineTools, self.c_str(), kOfflineTools);
    return 1;
  }
  std::vector<char*> args(argv, argv + argc);
  const std::string tools_path = tools.string();
  args[0] = const_cast<char*>(tools_path.c_str());
  args.push_back(nullptr);
  ::execv(tools_path.c_str(), args.data());
  std::fprintf(stderr, "styleerd: cannot run %s: %s\n", tools_path.c_str(), std::strerror(errno));
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Stylizes motion capture with the Style-ERD model, without a window.", "styleerd"};
  styleerd::flags::use_house_style(app);
  app.require_subcommand(1);
  app.footer("'styleerd COMMAND --help' describes a command.");
  const Command* chosen = nullptr;
  styleerd::cli::CommandRun run;
  for (const Command& c : kCommands) {
    CLI::App* sub = app.add_subcommand(c.name, c.summary)->group("commands");
    styleerd::flags::use_house_style(*sub);
    if (argc > 1 && argv[1] == std::string(c.name)) {
      chosen = &c;
      if (c.declare != nullptr) run = c.declare(*sub);
    }
  }
  if (chosen != nullptr && chosen->declare == nullptr) {
    return run_offline_tools(argc, argv, "'styleerd " + std::string(chosen->name) + "'");
  }
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.size() == 1 && args[0] == "help") args[0] = "--help";
  if (chosen == nullptr && !args.empty() && !args[0].starts_with("-")) {
    std::fprintf(stderr, "styleerd: unknown command '%s'\n%s", args[0].c_str(), app.help().c_str());
    return 2;
  }
  CliContext context;
#ifdef STYLEERD_TRAIN_BINARY
  context.torch_generator = torch_generator;
#else
  for (const std::string& a : args) {
    if (a == "--") break;
    if (a == "--torch") return run_offline_tools(argc, argv, "--torch");
  }
#endif
  if (const int code = styleerd::flags::parse(app, args); code >= 0) return code;
  return run(std::vector<std::string>(args.begin() + 1, args.end()), context);
}
