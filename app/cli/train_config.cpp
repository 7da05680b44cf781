#include "app/cli/train_config.h"

#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/io/atomic_file.h"
#include "core/io/input_limits.h"
#include "core/motion/printable_text.h"

namespace styleerd::cli {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Keys that name a file: relative to the config's folder.
bool is_path_key(const std::string& key) {
  return key == "data" || key == "out" || key == "resume";
}

// Appends the command-line words for one flag, or says what is wrong with it.
std::string append_flag(const std::string& key, const json& value, const fs::path& folder,
                        const CLI::App& train_flags, std::vector<std::string>* args) {
  std::string shown = "\"";  // appended piece by piece: GCC 12 warns (-Wrestrict) on a + b + c
  shown += printable_text(key);
  shown += '"';
  if (key == "config" || key == "help") return shown + " cannot be set in a config";
  const CLI::Option* flag = train_flags.get_option_no_throw("--" + key);
  if (flag == nullptr || flag->get_positional()) {
    return "unknown key " + shown + " (not a flag of train)";
  }
  if (flag->get_expected_max() == 0) {
    if (!value.is_boolean()) return shown + " is a switch: true or false";
    if (value.get<bool>()) args->push_back("--" + key);
    return "";
  }
  std::string text;
  if (value.is_number()) {
    text = value.dump();
  } else if (value.is_string()) {
    text = value.get<std::string>();
    if (is_path_key(key) && !text.empty() && fs::path(text).is_relative()) {
      text = (folder / text).lexically_normal().string();
    }
  } else {
    return shown + " must be a number or a string";
  }
  args->push_back("--" + key + "=" + text);  // one word: a value may start with '-'
  return "";
}

}  // namespace

Result<TrainConfig> read_train_config(const std::string& path, const CLI::App& train_flags) {
  Result<std::string> bytes = read_file_bytes(path);
  if (!bytes) return Error{bytes.error()};
  if (std::string problem = json_nesting_problem(*bytes); !problem.empty()) {
    return Error{path + ": " + problem};
  }
  json doc;
  try {
    doc = json::parse(*bytes);
  } catch (const json::exception& e) {  // parse errors, and out_of_range for 1e8005
    return Error{path + ": not a JSON training config: " + printable_text(e.what())};
  }
  if (!doc.is_object()) return Error{path + ": a training config is a JSON object"};
  const fs::path folder = fs::absolute(fs::path(path)).parent_path();
  TrainConfig config;
  for (const auto& [key, value] : doc.items()) {
    if (key == "description") continue;
    if (key == "stages") continue;
    if (key == "epochs" && doc.contains("stages")) {
      return Error{path + ": \"epochs\" and \"stages\" together: each stage has its until_epoch"};
    }
    const std::string problem = append_flag(key, value, folder, train_flags, &config.args);
    if (!problem.empty()) return Error{path + ": " + problem};
  }
  if (doc.contains("stages")) {
    const json& stages = doc["stages"];
    if (!stages.is_array() || stages.empty()) {
      return Error{path + ": \"stages\" must be a list of one or more stages"};
    }
    int previous = 0;
    for (size_t i = 0; i < stages.size(); ++i) {
      const std::string where = path + ": stage " + std::to_string(i + 1);
      const json& stage = stages[i];
      if (!stage.is_object()) return Error{where + " is not an object"};
      if (!stage.contains("until_epoch") || !stage["until_epoch"].is_number_integer()) {
        return Error{where + " needs \"until_epoch\", a whole number"};
      }
      const int64_t until = stage["until_epoch"].get<int64_t>();
      if (until <= previous || until > 1000000) {
        return Error{where + ": until_epoch " + std::to_string(until) +
                     " must be above the stage before's (" + std::to_string(previous) + ")"};
      }
      TrainStage parsed;
      parsed.until_epoch = static_cast<int>(until);
      for (const auto& [key, value] : stage.items()) {
        if (key == "until_epoch" || key == "description") continue;
        if (key == "epochs" || key == "stages" || key == "data" || key == "out" ||
            key == "resume") {
          return Error{where + ": \"" + key + "\" belongs to the whole config, not a stage"};
        }
        const std::string problem = append_flag(key, value, folder, train_flags, &parsed.args);
        if (!problem.empty()) return Error{where + ": " + problem};
      }
      previous = parsed.until_epoch;
      config.stages.push_back(std::move(parsed));
    }
  }
  return config;
}

}  // namespace styleerd::cli
