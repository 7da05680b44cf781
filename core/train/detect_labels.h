// Style and content of a whole clip as the evaluation judges read it (judges.h): the label
// most of its windows get, with the share of windows that agree. The editor uses it to fill
// in the input's labels when the file name does not carry them.
#pragma once

#include <string>

#include "core/model/features.h"
#include "core/motion/result.h"
#include "core/train/judges.h"

namespace styleerd {

struct DetectedLabels {
  std::string style;
  double style_share = 0.0;  // of the windows judged `style`
  std::string content;
  double content_share = 0.0;
  int windows = 0;
};

// Windows of the judges' length every stride_frames (one window of the whole clip when it is
// shorter). Fails on a clip shorter than Judges::kMinWindowFrames or a feature layout the
// judges were not trained on; the message says which.
Result<DetectedLabels> detect_labels(const Judges& judges, const ClipFeatures& features,
                                     int stride_frames = 12);

}  // namespace styleerd
