// The measuring tools' shared step: a motion file onto the model skeleton as `styleerd stylize`
// maps it (StylizePipeline::prepare, the stylizer's own options), labelled a neutral walk-like
// clip (the labels do not change the mapping).
#pragma once

#include <memory>
#include <string>

#include "core/io/motion_file.h"
#include "core/model/stylizer.h"
#include "core/pipeline/stylize_pipeline.h"

namespace styleerd::tools {

// The prepared input of the file at `path`; errors name the file.
inline Result<std::shared_ptr<const PreparedInput>> prepare_on_model(Stylizer& stylizer,
                                                                     const std::string& path) {
  Result<Clip> clip = read_motion(path);
  if (!clip) return Error{clip.error()};
  StylizePipeline pipeline(stylizer);
  LabelRequest labels;
  labels.style = stylizer.neutral_style();
  labels.content = 0;
  if (Status s = pipeline.prepare(*clip, labels); !s) return Error{s.error()};
  return pipeline.prepared_input();
}

}  // namespace styleerd::tools
