// The `styleerd` subcommands. Each takes the arguments after its name and returns the exit
// code (0 success, 1 failure, 2 bad usage). Listed once, in main.cpp's kCommands.
//
// Two binaries are built from them (docs/ARCHITECTURE.md): `styleerd`, the runtime, without
// LibTorch (info, convert, map, stylize, bench), and `styleerd-train`, the offline tools with
// LibTorch (every command, plus train, teach, eval and the --torch backend). `styleerd train`,
// `styleerd teach`, `styleerd eval` and a `--torch` flag are handed to styleerd-train beside
// it, so users type one command name.
#pragma once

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

int run_info(const std::vector<std::string>& args, const CliContext& context);
int run_convert(const std::vector<std::string>& args, const CliContext& context);
int run_stylize(const std::vector<std::string>& args, const CliContext& context);
int run_map(const std::vector<std::string>& args, const CliContext& context);
int run_bench(const std::vector<std::string>& args, const CliContext& context);
int run_eval(const std::vector<std::string>& args, const CliContext& context);
int run_train(const std::vector<std::string>& args, const CliContext& context);
int run_teach(const std::vector<std::string>& args, const CliContext& context);

}  // namespace styleerd::cli
