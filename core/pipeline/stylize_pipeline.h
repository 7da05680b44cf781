// StylizePipeline: the one path from a user's clip to a stylized file, shared by
// `styleerd stylize` and the editor (DESIGN.md "Data flow"). Torch-free; it includes neither
// LibTorch nor core/train.
//
//   labels ......... the given ones, else the file name's, else the detector's, else the
//                    model's neutral style and `walk`
//   prepare ........ Stylizer::prepare (retarget to the model skeleton at the model's rate,
//                    features, encoder and branches once)
//   stylize ........ a StyleCurve (a constant control is a curve with one key), whole clip
//                    (cached branches) or online (reset + step per frame)
//   pose ........... each output frame vector -> a model-skeleton pose on the input's root
//                    path and heading (pose_frame, also what the editor's online stream uses)
//   smooth ......... optionally, the output's rotations through the 1-euro filter
//                    (one_euro.h; PipelineSettings::smooth_output), frame by frame
//   pace ........... the root moved at the pace the output's legs imply (stride_speed.h;
//                    PipelineSettings::follow_stride), still on the input's path
//   rate ........... the model clip resampled to the input's frame rate and frame count
//   retarget back .. onto the input's skeleton; undriven joints keep the input's animation
//   foot lock ...... on the input's skeleton (legs: the source joints driving the model's
//                    hip, knee, ankle and toe; segmented bones between them and a missing
//                    toe are fine): where the input's feet are planted (its contacts) the
//                    output's follow them, two-bone leg IK, the body lowered where a leg
//                    cannot reach, and no ankle or toe goes under the input's floor, along
//                    the input's up axis. A rig whose legs are not found this way gets the
//                    lock on the model skeleton instead (held feet, no floor).
//   export ......... write_motion of run()'s clip (named after the input), so the CLI and
//                    the editor write the same bytes for the same settings
//
// Progress and cancel: prepare(), run() and write_motion() each take an optional JobProgress
// (core/motion/job_progress.h) and report units of the input's frames as they go (the
// encoder and branches, the decode frame by frame, both foot-lock passes, the writer frame by
// frame); a take's whole export is export_units() of them. Once the job is cancelled the step
// running stops within a few dozen frames with cancelled_error() (is_cancelled()), keeps no
// result and writes nothing. Without one each loop tests a null pointer, nothing more: the
// online path still allocates nothing per frame.
//
// Threading: a pipeline uses its Stylizer and is not thread-safe. A PreparedInput is
// immutable once made and may be read from several threads (the editor streams it on the main
// thread while the worker owns the pipeline).
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "core/model/stylizer.h"
#include "core/motion/clip.h"
#include "core/motion/foot_lock.h"
#include "core/motion/job_progress.h"
#include "core/motion/one_euro.h"
#include "core/motion/result.h"
#include "core/motion/retarget.h"
#include "core/motion/stride_speed.h"

namespace styleerd {

enum class LabelSource { kGiven, kFileName, kDetected, kDefault };

// What a label detector read from the input on the model skeleton: label names (they need not
// be in the model's vocabulary; unknown ones are ignored) and the detector's confidence in
// each (label_detector.h: the calibrated probability, mean over its windows). An uncertain
// label (the clip is unlike the detector's training data, or its confidence is low) is a
// guess: the pipeline shows it but keeps its default.
struct LabelReading {
  std::string style;
  double style_share = 0.0;
  std::string content;
  double content_share = 0.0;
  int windows = 0;
  bool style_uncertain = false, content_uncertain = false;
  std::string uncertain_reason;  // "unlike the training data (...)", "" when certain
};

// Reads the labels of a clip already on the model skeleton (at the model's rate). Injected so
// that this library does not depend on where the detector lives.
using LabelDetector = std::function<Result<LabelReading>(const Clip& model_clip)>;

// The labels the user gave: -1 where none was given.
struct LabelRequest {
  int style = -1;         // index into Stylizer::styles()
  int content = -1;       // index into Stylizer::contents()
  std::string file_name;  // path or name whose tokens may carry the labels ("" for none)
};

struct InputLabels {
  int style = -1, content = -1;
  LabelSource style_source = LabelSource::kDefault, content_source = LabelSource::kDefault;
  // What the detector read, when it ran (used or not; windows 0 when it did not): names,
  // confidences, windows, and whether each was only a guess (then the default was kept).
  LabelReading detected;
  std::string detector_error;  // why the detector could not read the clip, "" otherwise

  // "given", "file name", "detected, 93% confidence over 12 windows", "default; pass
  // --input-style to set it", "default (the detector is uncertain: active 45%, unlike the
  // training data); pass --input-style to set it"
  std::string style_source_text() const;
  std::string content_source_text() const;
};

struct PipelineSettings {
  StyleCurve curve;       // styles and mix from curve.target, alpha from curve.keys
  bool online = false;    // frame by frame through reset/step instead of the cached branches
  bool foot_lock = true;  // hold the input's planted feet (foot_lock.h)
  // How far the foot lock's IK may open a knee (FootLockOptions::min_knee_bend_deg).
  float min_knee_bend_deg = FootLockOptions{}.min_knee_bend_deg;
  // The root at the pace the output's legs imply (stride_speed.h), on the input's path; the
  // foot lock then holds each planted foot where the output's body put it. Off: the input's
  // root path as it is.
  bool follow_stride = true;
  // What the output keeps of the input's own detail (stylizer.h, InputResidual): run() sets it
  // on the stylizer's options.
  InputResidual input_residual = StylizeOptions{}.input_residual;
  // A styled input to other styles through the neutral style (StylizeOptions::via_neutral);
  // the foot lock then holds the steps of the transfer to neutral (Stylizer::lock_contacts).
  bool via_neutral = StylizeOptions{}.via_neutral;
  // The lock lets a held foot go where the output's own stance ends
  // (StylizeOptions::lock_own_stance, limit_to_own_stance).
  bool lock_own_stance = StylizeOptions{}.lock_own_stance;
  // On the input's own skeleton, planted feet follow the input's feet frame by frame (its
  // foot positions and turns through each contact, shifted with the output's body; the body
  // lowered where a held foot is out of reach), so the output's legs step exactly as the
  // input's: its contacts, slide and foot heights, not the style's gait. Off (the default):
  // a planted foot is held where the stylized foot lands, for the input's contact, and the
  // legs keep the style's own motion (docs/RESULTS.md "What the user gets"). Followed feet
  // follow the input's whole contacts (lock_own_stance does not apply); through the neutral
  // style the held steps are not the input's, and feet are held where they land.
  bool feet_follow_input = false;
  // The output's rotations through the 1-euro filter (one_euro.h) before they are posed.
  bool smooth_output = false;
  OneEuroOptions smoothing{};
  // The last run on this preparation (the CLI, for which a long clip's memory counts): what
  // the rest of the run no longer needs is freed as it goes, the prepared frame vectors, the
  // input on the model skeleton and the stylizer's caches once decoded, the decoded model clip
  // once resampled. Afterwards prepared() is false and model_result() empty; labels(),
  // feet_report() and the result are what a normal run gives.
  bool last_run = false;
};

// canonical_pose (core/model/features.h) of the model file at `model_path`; empty when the
// file cannot be read.
std::vector<glm::quat> canonical_pose(const std::string& model_path);

// The input as the model sees it, fixed once prepared.
struct PreparedInput {
  std::shared_ptr<const Clip> input;  // as given, on its own skeleton (shared with the stylizer)
  std::shared_ptr<const Clip> model_clip;  // on the model skeleton, at its rate (shared)
  // Raw frame vectors, num_model_frames * frame_dim: the stylizer's own buffer, shared.
  std::shared_ptr<const std::vector<float>> features;
  std::vector<float> contacts;     // 4 per model frame (features.h order)
  std::vector<float> heading_rad;  // per model frame, the input's heading
  FeatureLayout layout;
  InputLabels labels;
  LegJoints left_leg, right_leg;  // on the model skeleton
  int num_model_frames() const { return model_clip->num_frames(); }
  double model_fps() const { return model_clip->fps; }
  std::span<const float> frame(int k) const {
    return {features->data() + static_cast<size_t>(k) * layout.frame_dim(),
            static_cast<size_t>(layout.frame_dim())};
  }
};

// Output frame vector k -> the local rotations of a model-skeleton pose (the root's turned back
// to the input's heading at k); the root translation is the input's at k. `local_rotations`
// has one entry per model joint. Used for every frame of a whole clip and by the online stream.
void pose_frame(const PreparedInput& prepared, int k, std::span<const float> frame_vector,
                std::span<glm::quat> local_rotations, glm::vec3& root_translation);

// Online: one output frame per input frame, carrying the LSTM states. Buffers are sized at
// construction; step() allocates nothing.
class StylizeStream {
 public:
  // follow_stride: the root at the pace of the output's legs; smoothing: the 1-euro filter
  // on the output's rotations, none without (PipelineSettings).
  StylizeStream(Stylizer& stylizer, std::shared_ptr<const PreparedInput> prepared,
                bool follow_stride = true, std::optional<OneEuroOptions> smoothing = {});
  // Starts from the learned initial states for the prepared labels.
  Status reset();
  // Model frame k (0 <= k < num_model_frames, in order after reset) -> its pose; with
  // follow_stride the frames must come in order from 0, as a stream's do.
  Status step(int k, const StyleControl& control, std::span<glm::quat> local_rotations,
              glm::vec3& root_translation);
  std::span<const float> last_frame_vector() const { return out_; }

 private:
  Stylizer& stylizer_;
  std::shared_ptr<const PreparedInput> prepared_;
  std::vector<float> out_;
  std::optional<StrideSpeed> stride_;
  std::optional<RotationFilter> filter_;
};

// How the output's feet compare with the input's, on the input's skeleton at its rate.
// Heights are world y in cm; the floor is the lowest ankle or toe height of the input.
struct FeetReport {
  float slide_input_cm_s = 0.0f, slide_output_cm_s = 0.0f;  // while planted (DESIGN.md)
  int held_frames = 0;  // frames with a contact point planted (held by the lock when it is on)
  float lowest_heel_input_cm = 0.0f, lowest_heel_output_cm = 0.0f;  // ankle joints
  float lowest_toe_input_cm = 0.0f, lowest_toe_output_cm = 0.0f;
  float floor_cm = 0.0f;  // the lowest the input's feet (ankles and below) reach
  int frames_under_input = 0, frames_under_output = 0;  // any joint > 2 cm under the floor
  float deepest_knee_input_deg = 0.0f, deepest_knee_output_deg = 0.0f;  // 0 = straight
  // Timing and closeness (issue 14): mean distance of every joint, output to input, and the
  // correlation (Pearson, lag 0) of the ankle heights, mean of both feet (1 = in step).
  float mean_joint_distance_cm = 0.0f;
  float foot_height_correlation = 0.0f;
  // The output body's horizontal travel (the path length of `body_root`, else the root) over
  // the input's: below 1 where the output walks slower (PipelineSettings::follow_stride).
  float pace = 1.0f;
  bool on_source_skeleton = true;  // false: legs not found on the input's skeleton
};

// The report for an input and its output (same skeleton and frame count), legs on that
// skeleton (is_leg_chain), contacts 4 per frame. Knee bends are measured over frames
// [first, last]. Heights are along `up` (the input's world up: Y, or Z for a Z-up rig); the
// frames under the floor count the joints of the body, `body_root` (the source's hips) and
// below, not a root or reference joint above the hips such as bandai2's joint_Root on the
// floor, nor IK helpers beside them (-1: every joint); a leg without a toe counts its ankle
// for the toe.
// `input_positions`: the input's world positions, frames * joints, where the caller keeps
// them (read instead of forward kinematics; empty or of another size: not used).
FeetReport measure_feet(const Clip& input, const Clip& output, const LegJoints& left,
                        const LegJoints& right, std::span<const float> contacts, int first = 0,
                        int last = -1, glm::vec3 up = glm::vec3(0.0f, 1.0f, 0.0f),
                        int body_root = -1, std::span<const glm::vec3> input_positions = {});

class StylizePipeline {
 public:
  // `detector` may be empty (no detector: labels fall back to the defaults).
  explicit StylizePipeline(Stylizer& stylizer, LabelDetector detector = {});

  // Chooses the labels (see the header comment) and prepares the clip. `map` overrides the
  // joint matching. Errors name the input.
  // `progress` gets prepare_units() (see the header comment).
  Status prepare(const Clip& input, const LabelRequest& labels, const JointMap* map = nullptr,
                 JobProgress* progress = nullptr);
  // The same without copying the input (not null): the pipeline and its stylizer keep it.
  Status prepare(std::shared_ptr<const Clip> input, const LabelRequest& labels,
                 const JointMap* map = nullptr, JobProgress* progress = nullptr);
  bool prepared() const { return prepared_ != nullptr && prepared_->model_clip != nullptr; }
  std::shared_ptr<const PreparedInput> prepared_input() const {
    return prepared() ? prepared_ : nullptr;
  }
  const InputLabels& labels() const;
  // The input's world up (Y, or Z for a Z-up rig), from the retargeter.
  glm::vec3 source_up() const;
  const Retargeter& retargeter() const { return stylizer_.prepared_retargeter(); }

  // The stylized clip on the input's skeleton, with the input's frame count at its frame rate.
  // `progress` gets run_units() (see the header comment); a cancelled run changes neither
  // model_result() nor feet_report().
  Result<Clip> run(const PipelineSettings& settings, JobProgress* progress = nullptr);

  // JobProgress units for an input of `frames` frames: prepare() reports 2 a frame, run() 3
  // and write_motion() of the result 1, so a take's export (prepare, run, write) is 6 a frame.
  static int64_t prepare_units(int frames) { return 2 * static_cast<int64_t>(frames); }
  static int64_t run_units(int frames) { return 3 * static_cast<int64_t>(frames); }
  static int64_t export_units(int frames) {
    return prepare_units(frames) + run_units(frames) + frames;
  }
  // Frees the prepared input and the stylizer's caches (a long clip's memory) once no more
  // runs are needed; labels(), feet_report() and model_result() are cleared too.
  void release();
  // The last run's model-skeleton clip at the model's rate (after foot lock; empty after a
  // PipelineSettings::last_run).
  const Clip& model_result() const { return model_result_; }
  // The last run's feet against the input's (measure_feet over the whole clip).
  const FeetReport& feet_report() const { return feet_; }
  // Whether the last run() went through the neutral style (Stylizer::goes_via_neutral).
  bool went_via_neutral() const { return went_via_neutral_; }
  // The input's legs on its own skeleton (invalid when not a leg, is_leg_chain), and
  // its contacts at its own rate (4 per input frame), valid after prepare().
  const LegJoints& source_left_leg() const { return source_left_; }
  const LegJoints& source_right_leg() const { return source_right_; }
  const std::vector<float>& source_contacts() const { return source_contacts_; }

 private:
  // Decodes the prepared clip into `model` (model skeleton, model rate): run()'s first part.
  Status decode(const PipelineSettings& settings, Clip& model, ProgressPart progress);
  Status choose_labels(const std::shared_ptr<const Clip>& input, const LabelRequest& request,
                       const JointMap* map, JobProgress* progress);

  Stylizer& stylizer_;
  LabelDetector detector_;
  std::shared_ptr<const PreparedInput> prepared_;
  InputLabels labels_;  // prepared_'s, kept here so that labels() outlives a last run
  std::vector<float> out_features_;
  Clip model_result_;
  LegJoints source_left_, source_right_;
  std::vector<float> source_contacts_;
  FeetReport feet_;
  bool went_via_neutral_ = false;
  // What every run reads of the input, kept from the first run that is not a last run for
  // inputs up to kInputCacheJointFrames joints times frames (about 40 bytes each): its world
  // positions and Retargeter::input_poses. num_frames 0: none kept.
  static constexpr int64_t kInputCacheJointFrames = int64_t{1} << 19;
  struct InputCache {
    int num_frames = 0;
    std::vector<glm::vec3> positions;
    Retargeter::InputPoses poses;
  } input_cache_;
};

}  // namespace styleerd
