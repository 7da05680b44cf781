// Stylizer: the Style-ERD generator at runtime (DESIGN.md "The model", "Why live sliders are
// cheap"). What the editor and `styleerd stylize` run. Torch-free header; the networks live
// behind a pimpl.
//
// Two ways to run the same weights:
// - Online (streaming): reset(input_style, content) starts from the learned initial states;
//   step() takes one frame vector and returns one stylized frame vector, carrying the LSTM
//   states. Features are causal (backward differences), so there is no look-ahead.
// - Whole clip (editor): prepare() retargets a clip on any humanoid skeleton to the model
//   skeleton, extracts its features, runs the encoder and every recurrent branch once and
//   caches their outputs; stylize() then re-runs only the weighted sum of the branches and the
//   decoder for a StyleControl or a StyleCurve, and returns the clip on the source skeleton
//   (retargeted back, foot lock applied).
// Both give the training graph's output (within 1e-5) for the same inputs, the input residual
// (InputResidual) off; with it, both compose the same residual onto that output.
//
// The networks run on a GeneratorBackend (generator_backend.h): the fast path (FastGenerator:
// weights laid out once at load, plain loops, no allocation per frame) unless
// set_generator() gives another, such as the LibTorch oracle of the offline library
// (torch_generator.h) that the tests compare it with (within 1e-4). No LibTorch here.
//
// Weights and vocabularies live in a shared, read-only StylizerModel (stylizer_model.h); a
// Stylizer is one stream on it (its LSTM states, caches and scratch), so the editor loads the
// model once and runs any number of streams.
//
// Style weights are over the whole style vocabulary (networks.h):
//   w = alpha * (a e_A + b e_B) + (1 - alpha) e_input
// where e_input is the input's own style, so alpha = 0 gives the input's style (the neutral
// branch alone for a neutral input: the model's reconstruction of its input, which the input
// residual brings back to the input itself) and alpha = 1, mix = 0 plain transfer to A.
// Mixing two styles proper (neither the neutral one nor the input's) holds each at full
// strength until the other's share passes one half: a = min(1, 2 (1 - mix)), b = min(1, 2 mix),
// so a 50/50 mix runs both branches whole and the weights sum to 2 (with the linear shares, a
// 50/50 mix of two styles was read as neutral: docs/RESULTS.md "Mixing two styles"). Mixing
// with the neutral style or the input's own is intensity, with linear shares a = 1 - mix, b = mix.
//
// Threading: a Stylizer is not thread-safe; use one per thread, all on one StylizerModel. No
// method throws; bad input gives an Error naming the problem.
#pragma once

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/model/features.h"
#include "core/model/generator_backend.h"
#include "core/model/stylizer_model.h"
#include "core/motion/clip.h"
#include "core/motion/foot_lock.h"
#include "core/motion/job_progress.h"
#include "core/motion/one_euro.h"
#include "core/motion/result.h"
#include "core/motion/retarget.h"
#include "core/motion/skeleton.h"

namespace styleerd {

// The target style of one frame.
struct StyleControl {
  int style_a = 0;     // index into Stylizer::styles()
  float alpha = 1.0f;  // intensity; 0 = the input's style, 1 = full style (outside: extrapolate)
  int style_b = -1;    // second style for mixing, -1 for none
  float mix = 0.0f;    // share of style_b in [0, 1]; ignored when style_b < 0

  // The weight vector over num_styles styles (see the header comment), for an input of style
  // input_style on a model whose neutral style is neutral_style. Indices out of range are the
  // caller's mistake (Stylizer checks them and returns an Error).
  std::vector<float> weights(int num_styles, int input_style, int neutral_style) const;
  // The same into `out` (num_styles floats), allocating nothing: the one place the rule is.
  void fill_weights(int input_style, int neutral_style, std::span<float> out) const;
};

// The target style without its intensity: what a StyleCurve holds beside its alpha keys.
struct StyleTarget {
  int style_a = 0;   // index into Stylizer::styles()
  int style_b = -1;  // second style for mixing, -1 for none
  float mix = 0.0f;  // share of style_b in [0, 1]; ignored when style_b < 0

  StyleControl with_alpha(float alpha) const { return {style_a, alpha, style_b, mix}; }
};

// alpha over time as keyframes, piecewise linear, held constant before the first and after
// the last key; the styles and the mix from `target`. alpha is stored once, in the keys.
struct AlphaKey {
  double time_seconds = 0.0;
  float alpha = 1.0f;
};

struct StyleCurve {
  StyleTarget target;
  std::vector<AlphaKey> keys;  // sorted by time_seconds, at least one (stylize checks)

  // A constant control: its target and one key holding its alpha.
  static StyleCurve constant(const StyleControl& control);
  float alpha_at(double time_seconds) const;  // 1 (full style) when there are no keys
  StyleControl at(double time_seconds) const;

  // Keyframes from text: one "time_seconds alpha" pair per line, '#' starts a comment.
  // Times must increase. `name` is used in messages ("curve.txt:3: ...").
  static Result<std::vector<AlphaKey>> parse_keys(std::string_view text, const std::string& name);
  static Result<std::vector<AlphaKey>> load_keys(const std::string& path);
};

// What the output keeps of the input's own detail. The decoder given the input's own style as
// the target (the reconstruction) differs from the input by what the model does not reproduce:
// about 2 cm on bandai2, whole steps on other tools' skeletons (docs/RESULTS.md). The residual
// is that difference, per joint the rotation from the reconstruction to the input; it is
// composed onto the stylized rotation, q = q_style * (conj(q_reconstruction) * q_input)^w, and
// added to the decoded velocities, at a weight w of:
enum class InputResidual {
  kOff,   // 0: the network's output as it is
  kFade,  // 1 - alpha, clamped to [0, 1]: alpha 0 is the input, alpha 1 the network's output
  kFull,  // 1 at every alpha: the style's change applied to the input itself
};

// "off", "fade", "full" and back; parse gives nullopt for anything else.
const char* input_residual_name(InputResidual residual);
std::optional<InputResidual> parse_input_residual(std::string_view name);

struct StylizeOptions {
  bool foot_lock = true;  // hold planted input feet in place in the output (foot_lock.h)
  // How far the foot lock's IK may open a knee: FootLockOptions::min_knee_bend_deg.
  float min_knee_bend_deg = FootLockOptions{}.min_knee_bend_deg;
  // The input's own detail kept in the output (InputResidual): by default alpha 0 is the input
  // and alpha 1 the network's output. Costs a second decoder pass on each frame where its
  // weight is not 0, online and in the whole clip.
  InputResidual input_residual = InputResidual::kFade;
  // Move the output's root at the pace its legs imply instead of the input's (stride_speed.h):
  // a slower, shorter-stepping style walks slower. Off: the root follows the input's path.
  bool follow_stride = true;
  // Filter the output's joint rotations frame by frame with the 1-euro filter (one_euro.h):
  // less jitter and fewer single-frame spikes, no look-ahead. Off: the network's rotations.
  bool smooth_output = false;
  OneEuroOptions smoothing{};
  // Online only: advance just the branches whose weight is not zero (about 3x faster for a
  // single target style). A branch that gains weight later then starts from its learned
  // initial state at that frame instead of having run from the stream's start, so the
  // result differs from the whole-clip one after a style switch. Off by default.
  bool online_active_branches_only = false;
  // Whole clip: prepare() runs the encoder and the neutral branch over the clip once and
  // keeps their outputs, and each style branch is run over the clip the first time a
  // stylization weights it and kept too (about 1.2 KB a frame in all), so that a new alpha
  // or curve re-runs only the weighted sum and the decoder (the editor's slider). Off (one
  // stylization of a long clip: the CLI), prepare() keeps no branch outputs and
  // stylize_features() runs the branches itself, piece after piece in frame order (a piece
  // that does not follow the last one restarts them from the first frame); the result is the
  // same to the bit. Read by prepare().
  bool cache_branches = true;
  // Style to style: a styled input (not the neutral style) whose target is other styles
  // (neither the input's own nor the neutral one) goes through the neutral style, in two
  // passes of the model: the transfer to neutral at the control's alpha, then that as a
  // neutral input to the target (the model was trained to neutral from every style and from
  // neutral to every style, never from one style to another: docs/RESULTS.md "Style to
  // style"). Alpha 0 is still the input; the first stage's alpha is held to [0, 1], so an
  // alpha outside it extrapolates the second stage only. About twice the work for those transfers:
  // online a second stream (started from its learned initial states when such a target begins),
  // whole clip a second encoder and branch pass, made again when the alpha curve changes. Off: one
  // pass, the input's style in the encoder's labels.
  bool via_neutral = true;
  // The foot lock holds a planted foot for the input's contact only while the output's own
  // foot is down too (limit_to_own_stance, foot_lock.h): a style that steps shorter or slower
  // is not dragged through the input's longer stance. Off: the whole of the input's contact.
  // On by default since 2026-12-25 (docs/RESULTS.md "What the user gets": with the feet held
  // where they land, a held foot the body has walked away from is dragged otherwise).
  bool lock_own_stance = true;
  // A foreign skeleton (a rig not on the model's own joints) is retargeted onto the model
  // skeleton posed as its training data stands (canonical_pose of the model file's
  // statistics) rather than onto the model's own rest pose: the rig's rest pose (standing, a
  // T- or A-pose) then maps onto the data's standing pose, so the network sees the data's
  // conventions (knee hinge axes, thigh and arm twists, the spine's turn) and the rig's bones
  // come back turned about themselves only as the style turns them. bandai2's rest lies on its
  // side with its thighs half a turn from how its data stands: through it a skinned rig's legs
  // came back wrung half a turn (docs/RESULTS.md "Foreign rigs in the data's conventions").
  // Read by prepare(). Off: the model's own rest pose (`stylize --model-rest`).
  bool canonical_rest = true;
  // A foreign skeleton's joints that the training data turns about one axis only (bandai2's
  // knees and toes: hinge_axes of the model file's statistics) are retargeted as hinges
  // (Retargeter::set_hinge_axes): a rig's knee turns a little about other axes, the data's
  // never does, and the network reads that as far off its training data. An input on the
  // model's own joints (bandai2) is taken as it is. Read by prepare(). Off: the turns as
  // retargeted.
  bool hinges = true;
};

// The model a command or the editor loads when given none: $STYLEERD_MODEL when set, else
// assets/models/styleerd_default.model in the source tree this was built from.
std::string default_model_path();
// $STYLEERD_MODEL, or "" when it is unset or empty (the editor tries it before its own
// search beside the executable).
std::string model_path_from_environment();

class Stylizer {
 public:
  // Reads a model file (StylizerModel::load) and starts one stream on it. Errors name the
  // file.
  static Result<std::unique_ptr<Stylizer>> load(const std::string& path);
  // A stream on a loaded model (not null).
  explicit Stylizer(std::shared_ptr<const StylizerModel> model);
  ~Stylizer();
  Stylizer(const Stylizer&) = delete;
  Stylizer& operator=(const Stylizer&) = delete;

  // Vocabularies and the model skeleton, from the model file.
  const std::vector<std::string>& styles() const;
  const std::vector<std::string>& contents() const;
  int neutral_style() const;
  int find_style(std::string_view name) const;    // -1 if absent
  int find_content(std::string_view name) const;  // -1 if absent
  const Skeleton& model_skeleton() const;
  const FeatureLayout& layout() const;
  double fps() const;  // the frame rate the model was trained at
  const StylizerModel& model() const;
  const std::shared_ptr<const StylizerModel>& shared_model() const;

  // Runs the networks on `generator` instead of the fast path (tests, the LibTorch tools);
  // nullptr goes back to the fast path. Ends any stream and preparation in progress.
  void set_generator(std::unique_ptr<GeneratorBackend> generator);
  bool uses_fast_path() const;
  void set_options(const StylizeOptions& options);
  const StylizeOptions& options() const;

  // --- Online (streaming) -------------------------------------------------------------
  // Starts a stream for input of the given style and content (indices into the
  // vocabularies): LSTM states from the learned initial states.
  Status reset(int input_style, int content);
  // One raw (not normalized) frame vector in (layout().frame_dim() floats, as
  // extract_features makes them), one stylized frame vector out (same layout: rotations
  // normalized, positions by forward kinematics, velocities decoded, contacts copied from the
  // input). Fails before reset() or on a size mismatch.
  Status step(std::span<const float> frame, const StyleControl& control, std::span<float> out);

  // --- Whole clip (editor) ------------------------------------------------------------
  // Retargets `input` (any humanoid skeleton; `map` overrides the joint matching) to the
  // model skeleton, resamples to fps() when needed, extracts features and runs the encoder
  // and every branch once. Fails when the skeleton cannot be mapped (the Error lists the
  // missing joints), on fewer than 2 frames, or bad indices. `progress` (job_progress.h) is
  // reported as it goes, half once the features are made, half over the encoder and the
  // branches; once its job is cancelled prepare stops with cancelled_error() and prepared()
  // is false.
  Status prepare(const Clip& input, int input_style, int content, const JointMap* map = nullptr,
                 ProgressPart progress = {});
  // The same without copying the input: the stylizer keeps `input` (not null) as its
  // shared_prepared_input().
  Status prepare(std::shared_ptr<const Clip> input, int input_style, int content,
                 const JointMap* map = nullptr, ProgressPart progress = {});
  bool prepared() const;
  int prepared_num_frames() const;  // frames at fps()
  // The input as given (read-only, shared: the pipeline keeps it without a copy).
  std::shared_ptr<const Clip> shared_prepared_input() const;
  const Clip& prepared_model_clip() const;  // the input on the model skeleton, at fps()
  std::shared_ptr<const Clip> shared_prepared_model_clip() const;  // the same, shared
  const Retargeter& prepared_retargeter() const;

  // Re-runs the weighted sum and the decoder over the prepared clip and returns the result
  // on the source skeleton, at fps(), foot lock applied when options().foot_lock. The model
  // skeleton version is kept as last_model_clip().
  Result<Clip> stylize(const StyleControl& control);
  Result<Clip> stylize(const StyleCurve& curve);
  const Clip& last_model_clip() const;

  // The same result as stylize(curve), computed by streaming the prepared frames through
  // reset() and step() (online mode) instead of the cached branches. Resets the stream.
  Result<Clip> stylize_online(const StyleCurve& curve);

  // The network part alone (weighted sum and decoder, no clip rebuild), into `out`
  // (prepared_num_frames() * frame_dim floats, raw); for benchmarks and tests.
  Status stylize_features(const StyleCurve& curve, std::span<float> out);
  // The same for frames [first_frame, first_frame + out.size() / frame_dim) only, so a long
  // clip can be decoded in pieces (the alpha curve is evaluated at each frame's own time).
  Status stylize_features(const StyleCurve& curve, std::span<float> out, int first_frame);

  // Whether stylizing the prepared input to `target` goes through the neutral style
  // (StylizeOptions::via_neutral: a styled input, a target of other styles).
  bool goes_via_neutral(const StyleTarget& target) const;
  // The foot contacts the foot lock holds for `curve` (kNumContacts per frame at fps(), 0 or
  // 1): the prepared input's, or for a curve that goes through the neutral style those of
  // the first stage, its transfer to neutral, found as an input's are (extract_features on
  // it with the input's root path): the second stage's input is that transfer, and its steps
  // are the ones to hold, not the styled input's. Runs the first stage where stylizing has
  // not made all of it yet.
  Result<std::vector<float>> lock_contacts(const StyleCurve& curve);

  // The prepared input's features (raw), prepared_num_frames() * frame_dim floats; the same
  // buffer shared (read-only) by whoever keeps the prepared input beyond the next prepare().
  std::span<const float> prepared_features() const;
  std::shared_ptr<const std::vector<float>> shared_prepared_features() const;

  // Frees everything prepare() built (caches of a long clip: about 2 KB per frame); the
  // stream's state and the model stay. prepared() is false afterwards.
  void release_prepared();
  // Frees what only stylizing needs (the frame vectors, the input on the model skeleton and
  // at the model's rate, the branch outputs) and keeps the input and prepared_retargeter(),
  // which bring a decoded clip back to the input's skeleton. prepared() is false afterwards.
  void release_prepared_frames();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace styleerd
