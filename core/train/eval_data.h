// Labelled clips for evaluation and for training the judges (issue 4), and the perturbations
// the judges must be robust to (DESIGN.md "Measures of quality").
//
// Torch-free. Clips are read with read_motion, put on the model skeleton with
// to_model_skeleton and turned into features with extract_features; labels come from
// labels.csv in the folder when present, else from file names (labels.h).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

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

// The clip with every local rotation (root included) turned by a random rotation: uniform
// axis, angle ~ N(0, sigma_degrees). Deterministic for a seed.
Clip add_rotation_noise(const Clip& clip, float sigma_degrees, uint32_t seed);

// A centred moving average over `frames` frames (odd, >= 1) of every local rotation (signs
// aligned to the centre frame, renormalized) and of the root translation; windows are cut at
// the clip's ends.
Clip blur_clip(const Clip& clip, int frames);

}  // namespace styleerd
