// Style and content labels of training clips, from file names or a labels.csv.
//
// File name conventions (stem, case-insensitive):
// - Bandai: dataset-2_{content}_{style}_{id}   e.g. dataset-2_walk-turn-left_elderly_011
// - Xia:    {style}_{content code}_{take}      e.g. old_13_000 (codes: 01 walk, 13 run,
//           16 jump, 18 punch, 22 kick)
// labels.csv in a data folder overrides names: lines "file,style,content" (header optional).
#pragma once

#include "core/model/offline_only.h"

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/motion/result.h"

namespace styleerd {

struct ClipLabels {
  std::string style;
  std::string content;
};

// Labels from a file name or path; nullopt when it follows neither convention.
std::optional<ClipLabels> labels_from_file_name(const std::string& path);

// Parses labels.csv text: maps file name (no folder) -> labels. Errors name path and line.
Result<std::map<std::string, ClipLabels>> parse_labels_csv(const std::string& text,
                                                           const std::string& path);

// A sorted vocabulary of the distinct values seen, for one-hot codes.
std::vector<std::string> vocabulary(const std::vector<std::string>& values);

}  // namespace styleerd
