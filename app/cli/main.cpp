// styleerd: the editor's work without a window.
#include <cstdio>
#include <string>
#include <vector>

#include "app/cli/commands.h"

namespace {

struct Command {
  const char* name;
  int (*run)(const std::vector<std::string>&);
  const char* summary;
};

// Every subcommand, once.
constexpr Command kCommands[] = {
    {"info", styleerd::cli::run_info, "show what a motion file holds"},
    {"convert", styleerd::cli::run_convert, "convert between BVH, glTF and GLB"},
    {"stylize", styleerd::cli::run_stylize, "stylize a motion file with a Style-ERD model"},
    {"map", styleerd::cli::run_map, "show how a file's skeleton maps onto the model's"},
    {"bench", styleerd::cli::run_bench, "measure the stylizer's speed on this machine"},
    {"eval", styleerd::cli::run_eval, "evaluate a Style-ERD model (FMD, style/content accuracy)"},
    {"train", styleerd::cli::run_train, "train a Style-ERD model on a folder of BVH files"},
};

void print_usage(std::FILE* out) {
  std::fprintf(out, "usage: styleerd COMMAND [options]\n\ncommands:\n");
  for (const Command& c : kCommands) std::fprintf(out, "  %-10s %s\n", c.name, c.summary);
  std::fprintf(out, "\n'styleerd COMMAND --help' describes a command.\n");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    print_usage(stderr);
    return 2;
  }
  const std::string name = argv[1];
  if (name == "--help" || name == "-h" || name == "help") {
    print_usage(stdout);
    return 0;
  }
  const std::vector<std::string> args(argv + 2, argv + argc);
  for (const Command& c : kCommands) {
    if (name == c.name) return c.run(args);
  }
  std::fprintf(stderr, "styleerd: unknown command '%s'\n\n", name.c_str());
  print_usage(stderr);
  return 2;
}
