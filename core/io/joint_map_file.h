// The joint map file: JSON {"joints": {"<model joint>": "<source joint>", ...}}, shared by the
// CLI (--map, --save-map, `styleerd map`) and the editor's Mapping panel. An empty source
// name gives that model joint no source joint when the map overrides a matching: an optional
// one (spine, neck, shoulders, toes) is then synthesized from the rig, any other is undriven.
#pragma once

#include <string>

#include "core/motion/joint_map.h"
#include "core/motion/result.h"

namespace styleerd {

// Parses JSON text; `name` (the file) starts every error message.
Result<JointMap> parse_joint_map(const std::string& json_text, const std::string& name);
Result<JointMap> read_joint_map(const std::string& path);

// Pretty-printed JSON with the joints in name order, ending in a newline.
std::string joint_map_to_json(const JointMap& map);
// Written to a temporary file and renamed, so a failure leaves any old file as it was.
Status write_joint_map(const JointMap& map, const std::string& path);

}  // namespace styleerd
