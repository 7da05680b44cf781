// Training configs for `styleerd train --config FILE`: one JSON file that holds a whole
// training recipe, so that one command (with a fixed seed) rebuilds a model.
//
//   {
//     "description": "free text, ignored",
//     "data": "../../../shared/data/bandai2/train",
//     "seed": 1, "batch": 64, "classifier-epochs": 40, "ema": 0.999,
//     "stages": [
//       {"until_epoch": 100},
//       {"until_epoch": 300, "w-mismatch": 4, "lr-g": 2e-4}
//     ]
//   }
//
// Every key other than "description" and "stages" is a flag of `styleerd train`, spelled as on
// the command line without the dashes: a number or a string for a flag that takes a value,
// true or false for a switch. Paths ("data", "out", "resume") are relative to the config
// file's folder. "stages" (optional) is a curriculum: each stage trains the generator until
// its epoch with the top-level flags plus its own, continuing from the stage before. Flags on
// the command line override the file's, in every stage.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "core/motion/result.h"

namespace styleerd::cli {

struct TrainStage {
  int until_epoch = 0;            // the generator epoch this stage trains to
  std::vector<std::string> args;  // its own flags, as command-line words
};

struct TrainConfig {
  std::vector<std::string> args;   // the top-level flags, as command-line words
  std::vector<TrainStage> stages;  // empty: one run with the top-level flags
};

// Reads FILE; `train_flags` is the app on which `styleerd train` declares its flags: a key is
// one of them, a switch when the flag takes no value. Errors name the file and the key. The
// values are checked when the words are parsed by the same declarations.
Result<TrainConfig> read_train_config(const std::string& path, const CLI::App& train_flags);

}  // namespace styleerd::cli
