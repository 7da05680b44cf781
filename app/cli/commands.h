// The `styleerd` subcommands, listed once in main.cpp's kCommands. Each declares its flags on
// its own CLI::App (every flag once, with its help, default and range: CLI11 generates the
// help and refuses bad values, exit code 2) and returns what runs it once they are parsed; the
// run returns the exit code (0 success, 1 failure, 2 bad usage found after parsing).
//
// Two binaries are built from them (docs/ARCHITECTURE.md): `styleerd`, the runtime, without
// LibTorch (info, convert, map, stylize, bench), and `styleerd-train`, the offline tools with
// LibTorch (every command, plus train, teach, eval and the --torch backend). `styleerd train`,
// `styleerd teach`, `styleerd eval` and a `--torch` flag are handed to styleerd-train beside
// it, so users type one command name.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/model/generator_backend.h"
#include "core/model/stylizer_model.h"
#include "core/motion/result.h"

namespace styleerd::cli {

// What the binary running a command can do beyond the runtime.
struct CliContext {
  // The LibTorch generator (torch_generator.h); null in the runtime binary.
  Result<std::unique_ptr<GeneratorBackend>> (*torch_generator)(const StylizerModel&) = nullptr;
};

// What runs a command after its flags are parsed; `args` are the words after the command's
// name, as typed (recorded in a trained model's notes).
using CommandRun = std::function<int(const std::vector<std::string>& args, const CliContext&)>;

CommandRun info_command(CLI::App& app);
CommandRun convert_command(CLI::App& app);
CommandRun stylize_command(CLI::App& app);
CommandRun map_command(CLI::App& app);
CommandRun bench_command(CLI::App& app);
CommandRun eval_command(CLI::App& app);
CommandRun train_command(CLI::App& app);
CommandRun teach_command(CLI::App& app);

}  // namespace styleerd::cli
