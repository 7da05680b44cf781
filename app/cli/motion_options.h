// Options shared by the subcommands that read motion files.
#pragma once

#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "app/cli/cli_args.h"
#include "core/io/length_unit.h"
#include "core/io/motion_file.h"

namespace styleerd::cli {

// Applies `--unit U` (cm, m, mm, inch or metres per unit) to options. On a bad unit sets
// *error, unless an earlier error is already there.
inline void apply_unit_option(const Args& args, ReadOptions* options, std::string* error) {
  std::optional<std::string> unit = args.value("unit");
  if (!unit || !error->empty()) return;
  Result<float> metres = parse_length_unit(*unit);
  if (metres) {
    options->metres_per_unit = *metres;
  } else {
    *error = "--unit: " + metres.error();
  }
}

// Says on stderr what the reader forgave in the file (ReadOptions::warnings).
inline void print_read_warnings(const std::vector<std::string>& warnings, const char* command) {
  for (const std::string& w : warnings) {
    std::fprintf(stderr, "styleerd %s: warning: %s\n", command, w.c_str());
  }
}

// For a file with no motion to work on: "PATH: no animation (...)", else "". A glTF file
// without animations reads as its rest pose, one frame.
inline std::string missing_animation(const Clip& clip, const std::string& path) {
  if (clip.source.format == SourceFormat::kGltf && clip.source.gltf_animation < 0) {
    return path + ": no animation (the file holds a skeleton without motion)";
  }
  return "";
}

}  // namespace styleerd::cli
