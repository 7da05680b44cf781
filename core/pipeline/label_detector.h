// The runtime label detector (issue 12 item 2, issue 13 item 4): the motion judges of
// core/judge, read from their own file beside the model, as the pipeline's LabelDetector.
// Plain C++; `styleerd stylize` and the editor use it, neither links core/train for it.
#pragma once

#include <memory>
#include <string>

#include "core/judge/motion_judges.h"
#include "core/motion/result.h"
#include "core/pipeline/stylize_pipeline.h"

namespace styleerd {

// The detector's file name, beside the model file (assets/models/motion_judges.txt).
inline constexpr const char* kLabelDetectorFileName = "motion_judges.txt";
std::string label_detector_path(const std::string& model_path);

// A LabelReading from a motion judges' reading of a clip on the model skeleton: the labels,
// their calibrated confidences, and whether each is uncertain (and why).
LabelDetector motion_judges_detector(std::shared_ptr<const MotionJudges> judges);

// The detector from the file at `path`; fails with the reader's message (it names the file).
Result<LabelDetector> load_label_detector(const std::string& path);

}  // namespace styleerd
