// The `styleerd` subcommands. Each takes the arguments after its name and returns the exit
// code (0 success, 1 failure, 2 bad usage). Listed once, in main.cpp's kCommands.
#pragma once

#include <string>
#include <vector>

namespace styleerd::cli {

int run_info(const std::vector<std::string>& args);
int run_convert(const std::vector<std::string>& args);
int run_stylize(const std::vector<std::string>& args);
int run_map(const std::vector<std::string>& args);
int run_bench(const std::vector<std::string>& args);
int run_eval(const std::vector<std::string>& args);
int run_train(const std::vector<std::string>& args);

}  // namespace styleerd::cli
