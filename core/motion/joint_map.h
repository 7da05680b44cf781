// JointMap: which source joint drives each model joint, by name. Plain data; reading and
// writing it as JSON lives in core/io/joint_map_file.h.
#pragma once

#include <map>
#include <string>

namespace styleerd {

struct JointMap {
  std::map<std::string, std::string> model_to_source;  // model joint name -> source joint name
};

}  // namespace styleerd
