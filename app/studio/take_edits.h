// What a take of the editor keeps, stated once for the three places that hold it: the current
// take's StyleSettings (editor_state.h), the other takes' TakeSettings (clip_bin.h) and the undo
// history's EditSnapshot (undo_history.h). Each derives from what it holds, so copying between
// them copies these parts whole, and a field added here reaches all three (EditSnapshot's
// comparison and describe_change name each edit, to compare and to name it).
#pragma once

#include <string>
#include <vector>

#include "core/model/features.h"
#include "core/model/stylizer.h"
#include "core/pipeline/stylize_pipeline.h"

namespace styleerd::studio {

// The settings a user edits on a take, each change a step of undo (the joint map, held
// differently by each, aside): the input's labels, the target styles, alpha or its curve, the
// mix, foot lock, pace, smoothing and the input's detail.
struct TakeEdits {
  int input_style = -1;  // indices into the model's styles / contents
  int content = -1;
  int style_a = -1;
  float alpha = 1.0f;
  int style_b = -1;  // -1: no mixing
  float mix = 0.5f;
  bool use_curve = false;
  std::vector<AlphaKey> curve_keys;  // seconds, alpha
  bool foot_lock = true;
  bool follow_stride = true;   // the root at the stylized legs' pace (PipelineSettings)
  bool smooth_output = false;  // the 1-euro filter on the output's rotations
  // What the output keeps of the input's own detail ("Input detail", stylizer.h).
  InputResidual input_residual = StylizeOptions{}.input_residual;
  // A styled input to other styles through the neutral style (StylizeOptions::via_neutral).
  bool via_neutral = StylizeOptions{}.via_neutral;
  // The foot lock lets go where the stylized foot lifts (StylizeOptions::lock_own_stance).
  bool lock_own_stance = StylizeOptions{}.lock_own_stance;
  // Planted feet follow the input's feet (PipelineSettings::feet_follow_input).
  bool feet_follow_input = PipelineSettings{}.feet_follow_input;
};

// Where a take's input labels came from: its file name, or the label detector's reading
// (core/pipeline/label_detector.h), once per clip; empty names until it ran, or when
// assets/models/motion_judges.txt is absent. Uncertain labels are guesses: shown as such, not
// applied. Also what the take's last preparation and run measured of it, for the Style panel
// (not edits: no undo step).
struct LabelOrigin {
  bool labels_from_file_name = false;  // input_style / content came from the file name
  LabelReading detected;
  // How far the prepared input is from the training data as the model sees it
  // (feature_distance), and the name of its farthest joint ("" before a preparation).
  FeatureDistance on_model;
  std::string farthest_joint;
  // The last run's foot lock on the input's skeleton (FeetReport::held_frames): frames a foot
  // was held in, of the clip's; -1 before a run, with the lock off, or when the legs were not
  // found on the input's skeleton.
  int feet_held_frames = -1;
  int feet_frames = 0;
};

}  // namespace styleerd::studio
