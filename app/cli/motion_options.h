// Flags shared by several subcommands, and what the commands that read motion files share.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include "app/flags/flags.h"
#include "core/io/length_unit.h"
#include "core/io/motion_file.h"

namespace styleerd::cli {

// --animation I and --unit U, the flags of every command that reads motion files.
inline void add_read_flags(CLI::App& app, ReadOptions& options) {
  app.add_option("--animation", options.animation_index, "which glTF animation to read (default 0)")
      ->type_name("I")
      ->check(flags::whole_number_in({0, 1e6}));
  app.add_option_function<std::string>(
         "--unit",
         [&options](const std::string& unit) {
           options.metres_per_unit = *parse_length_unit(unit);
         },
         "the BVH file's length unit: cm, m, mm, inch or a number of metres per unit\n"
         "(default: guessed from the character's height)")
      ->type_name("U")
      ->check(flags::checked_by([](const std::string& unit) {
        Result<float> metres = parse_length_unit(unit);
        return metres ? std::string() : metres.error();
      }));
}

// --fps N: a frame rate; `help` says what it is the rate of.
inline void add_fps_flag(CLI::App& app, double& fps, const std::string& help) {
  app.add_option("--fps", fps, help)->type_name("N")->check(flags::number_in({0, 1000, true}));
}

// --model M: the model file; `path` keeps its default when the flag is absent.
inline void add_model_flag(CLI::App& app, std::string& path) {
  app.add_option("--model", path, "model file (default: $STYLEERD_MODEL or the built-in default)")
      ->type_name("M");
}

// --map M.json: a joint map overriding the automatic matching ("" when absent).
inline void add_map_flag(CLI::App& app, std::string& path) {
  app.add_option("--map", path,
                 "joint map {\"joints\": {\"<model joint>\": \"<input joint>\"}}\n"
                 "overriding the automatic matching")
      ->type_name("M.json");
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
