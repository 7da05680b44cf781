// Labelled clips for evaluation and for training the judges (issue 4); the perturbations
// the judges must be robust to are in core/judge/perturbation.h.
//
// Torch-free. Clips are read with read_motion, put on the model skeleton with
// to_model_skeleton and turned into features with extract_features; labels come from
// labels.csv in the folder when present, else from file names (labels.h).
#pragma once

#include "core/model/offline_only.h"

#include <cstdint>
#include <string>
#include <vector>

#include "core/judge/perturbation.h"  // add_rotation_noise, blur_clip
#include "core/model/features.h"
#include "core/motion/clip.h"
#include "core/motion/result.h"

namespace styleerd {

struct LabeledClip {
  std::string path;
  std::string style;
  std::string content;
  Clip model_clip;  // on the model skeleton, metres
  ClipFeatures features;
};

struct LoadOptions {
  // At most this many clips per (style, content) pair, the first by file name; 0: all.
  int max_per_group = 0;
  // Clips shorter than this are skipped (they hold no judge window).
  int min_frames = 10;
};

// Every .bvh/.gltf/.glb file in `folder` (not recursive), sorted by name. Fails with a message
// naming the file when one cannot be read, has no labels or is not on the bandai2 skeleton,
// and when the folder holds no clip at all.
Result<std::vector<LabeledClip>> load_labeled_clips(const std::string& folder,
                                                    const LoadOptions& options = {});

}  // namespace styleerd
