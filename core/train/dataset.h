// Training data: a folder of BVH files -> clips on the model skeleton -> frame features,
// labels, windows and normalization statistics (paper section 3.2; DESIGN.md "Training data").
//
// - Labels come from labels.csv in the folder when present ("file,style,content"), otherwise
//   from file names (labels.h). A file with neither is an error naming it.
// - Vocabularies (styles, contents) are the sorted distinct labels seen; the neutral style
//   (default "normal") must be among them.
// - Every clip is resampled to the first clip's frame rate when its own differs.
// - Windows are `window_frames` long starting every `stride_frames` frames, plus one window
//   ending at the clip's last frame when the stride does not reach it. Clips shorter than a
//   window are left out (and counted in `skipped`).
// - Normalization statistics are fitted on every frame of every loaded clip (the training
//   data), unless `fixed_normalizer` is given (evaluation data uses the model's).
// Torch-free: the trainer turns the float arrays into tensors.
#pragma once

#include "core/model/offline_only.h"

#include <optional>
#include <string>
#include <vector>

#include "core/model/features.h"
#include "core/motion/result.h"
#include "core/motion/skeleton.h"

namespace styleerd {

struct DatasetOptions {
  std::string neutral_style = "normal";
  int window_frames = 24;
  int stride_frames = 8;
  int num_threads = 2;  // files are read and featurized in parallel
  int max_files = 0;    // 0: all; otherwise the first max_files in name order
  // Only files whose name contains one of these strings (empty: all), e.g. for tests.
  std::vector<std::string> name_filters;
  // Only files labelled this style (empty: all). Labels come from the names or labels.csv
  // before any file is read, so the others are never read; the data may then hold one style.
  std::string only_style;
  // At most this many files (0: all), evenly spread over the name order (after the filters
  // and only_style), so a subset keeps every content of a folder named by content.
  int spread_files = 0;
  std::optional<Normalizer> fixed_normalizer;
  // Every clip also mirrored left for right (core/motion/mirror.h, from the data's mean pose),
  // its content label's "left" and "right" swapped; a clip whose swapped content is not among
  // the data's labels is not mirrored (Dataset::unmirrored). The vocabularies are those of
  // the files, so a checkpoint trained without mirroring continues with it.
  bool mirror = false;
  // For each value k, every take is also added played k times as fast (resampled back to the
  // data's rate; its labels unchanged), e.g. {0.9, 1.1}. Values in [0.5, 2], not 1.
  std::vector<double> speeds;
};

struct DatasetClip {
  std::string path;
  int style = 0;        // index into Dataset::styles
  int content = 0;      // index into Dataset::contents
  int first_frame = 0;  // row of its first frame in Dataset::frames
  int num_frames = 0;
  bool mirrored = false;  // the mirror of the file at `path` (DatasetOptions::mirror)
  double speed = 1.0;     // played this many times as fast as the file (DatasetOptions::speeds)
};

struct DatasetWindow {
  int clip = 0;
  int first_frame = 0;  // row in Dataset::frames
};

struct Dataset {
  std::vector<std::string> styles;
  std::vector<std::string> contents;
  std::string neutral_style;
  int neutral_index = -1;
  Skeleton skeleton;  // the model skeleton (that of the first clip)
  FeatureLayout layout;
  double fps = 30.0;
  int window_frames = 24;
  std::vector<DatasetClip> clips;
  std::vector<float> frames;  // every clip's feature rows, raw (not normalized), frame_dim each
  std::vector<DatasetWindow> windows;
  Normalizer normalizer;
  int skipped = 0;     // clips shorter than a window
  int unmirrored = 0;  // clips not mirrored: their mirror's content is not among the labels

  int num_frames() const {
    return layout.frame_dim() == 0 ? 0 : static_cast<int>(frames.size() / layout.frame_dim());
  }
};

// Loads every .bvh file (case-insensitive extension) of `folder`, not recursing.
Result<Dataset> load_dataset(const std::string& folder, const DatasetOptions& options = {});

}  // namespace styleerd
