#include "core/io/joint_map_file.h"

#include <nlohmann/json.hpp>

#include "core/io/atomic_file.h"
#include "core/io/input_limits.h"
#include "core/motion/printable_text.h"

namespace styleerd {

Result<JointMap> parse_joint_map(const std::string& json_text, const std::string& name) {
  if (std::string problem = json_nesting_problem(json_text); !problem.empty()) {
    return Error{name + ": " + problem};
  }
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(json_text);
  } catch (const nlohmann::json::exception& e) {  // parse_error, and out_of_range for 1e8005
    return Error{name + ": not valid JSON (" + printable_text(e.what()) + ")"};
  }
  if (!doc.is_object() || !doc.contains("joints") || !doc["joints"].is_object()) {
    return Error{name +
                 ": expected an object {\"joints\": {\"<model joint>\": \"<source joint>\"}}"};
  }
  JointMap map;
  for (const auto& [model_joint, source_joint] : doc["joints"].items()) {
    if (!source_joint.is_string()) {
      return Error{name + ": joint '" + printable_text(model_joint) +
                   "' must map to a string (a source joint name)"};
    }
    map.model_to_source[model_joint] = source_joint.get<std::string>();
  }
  return map;
}

Result<JointMap> read_joint_map(const std::string& path) {
  Result<std::string> bytes = read_file_bytes(path);
  if (!bytes) return Error{bytes.error()};
  return parse_joint_map(*bytes, path);
}

std::string joint_map_to_json(const JointMap& map) {
  nlohmann::json doc;
  doc["joints"] = nlohmann::json::object();
  for (const auto& [m, s] : map.model_to_source) doc["joints"][m] = s;
  return doc.dump(2) + "\n";
}

Status write_joint_map(const JointMap& map, const std::string& path) {
  return write_file_atomically(path, joint_map_to_json(map));
}

}  // namespace styleerd
