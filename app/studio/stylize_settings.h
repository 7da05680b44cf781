// The editor's style settings (EditorState::style) as the stylize pipeline's input: what the
// editor's worker runs, shows and exports. No window needed, so the test that compares the
// editor's exports with `styleerd stylize` byte for byte calls the same functions.
#pragma once

#include <string>

#include "app/studio/editor_state.h"
#include "core/pipeline/stylize_pipeline.h"

namespace styleerd::studio {

// Styles and mix from the panel; alpha from the curve's keys when the curve is on, else the
// slider (one key).
StyleCurve style_curve(const StyleSettings& s);

// The curve, online or whole clip, foot lock.
PipelineSettings pipeline_settings(const StyleSettings& s);

// The input labels the user chose (style_given / content_given: picked in the panel or by a
// script, not filled in by the pipeline); the rest is left to the pipeline (file name,
// detector, default). `file_name`: the input's path, or its name for generated clips.
LabelRequest label_request(const StyleSettings& s, bool style_given, bool content_given,
                           const std::string& file_name);

// What a take of the clip bin keeps of the settings (clip_bin.h), and the reverse, which keeps
// s's vocabularies and online mode. chosen, style_given and content_given are the Editor's.
TakeSettings take_settings(const StyleSettings& s);
void apply_take_settings(const TakeSettings& t, StyleSettings& s);

}  // namespace styleerd::studio
