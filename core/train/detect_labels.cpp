#include "core/train/detect_labels.h"

#include <algorithm>
#include <vector>

namespace styleerd {

namespace {

// The most frequent class and its share; ties go to the lower index.
void majority(const std::vector<int>& predicted, const std::vector<std::string>& names,
              std::string& name, double& share) {
  std::vector<int> counts(names.size(), 0);
  for (int k : predicted)
    if (k >= 0 && static_cast<size_t>(k) < counts.size()) ++counts[static_cast<size_t>(k)];
  const auto best = std::max_element(counts.begin(), counts.end());
  if (best == counts.end() || *best == 0) return;
  name = names[static_cast<size_t>(best - counts.begin())];
  share = static_cast<double>(*best) / static_cast<double>(predicted.size());
}

}  // namespace

Result<DetectedLabels> detect_labels(const Judges& judges, const ClipFeatures& features,
                                     int stride_frames) {
  if (features.num_frames < Judges::kMinWindowFrames) {
    return Error{"the clip has " + std::to_string(features.num_frames) +
                 " frames; the judges need at least " + std::to_string(Judges::kMinWindowFrames)};
  }
  const int length = window_length(features.num_frames, judges.window_frames());
  const std::vector<int> starts =
      window_starts(features.num_frames, judges.window_frames(), std::max(1, stride_frames));
  auto styles = judges.classify(JudgeKind::kStyle, features, starts, length);
  if (!styles) return Error{styles.error()};
  auto contents = judges.classify(JudgeKind::kContent, features, starts, length);
  if (!contents) return Error{contents.error()};
  DetectedLabels out;
  out.windows = static_cast<int>(starts.size());
  majority(*styles, judges.styles(), out.style, out.style_share);
  majority(*contents, judges.contents(), out.content, out.content_share);
  return out;
}

}  // namespace styleerd
