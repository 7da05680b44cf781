#include "core/pipeline/label_detector.h"

#include <filesystem>

namespace styleerd {

std::string label_detector_path(const std::string& model_path) {
  return (std::filesystem::path(model_path).parent_path() / kLabelDetectorFileName).string();
}

LabelDetector motion_judges_detector(std::shared_ptr<const MotionJudges> judges) {
  return [judges = std::move(judges)](const Clip& model_clip) -> Result<LabelReading> {
    Result<MotionReading> r = judges->read_clip(model_clip);
    if (!r) return Error{r.error()};
    LabelReading out;
    out.style = r->style;
    out.style_share = r->style_confidence;
    out.content = r->content;
    out.content_share = r->content_confidence;
    out.windows = r->windows;
    out.style_uncertain = r->style_uncertain;
    out.content_uncertain = r->content_uncertain;
    out.uncertain_reason = r->uncertain_reason;
    return out;
  };
}

Result<LabelDetector> load_label_detector(const std::string& path) {
  Result<MotionJudges> judges = MotionJudges::load(path);
  if (!judges) return Error{judges.error()};
  return motion_judges_detector(std::make_shared<const MotionJudges>(std::move(judges).value()));
}

}  // namespace styleerd
