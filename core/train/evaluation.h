// The evaluation of issue 4 (DESIGN.md "Measures of quality"): judge accuracies on real test
// clips (clean and perturbed), then per target style FMD beside its two floors, style and
// content accuracy of transferred windows for each alpha, responsiveness and foot slide.
// Two families of judges (issue 14 item 2) where the motion judges are given: the conv nets of
// judges.h and the motion judges of core/judge (hand-made features, logistic regression); every
// accuracy is reported by both, and the headline figure is the lower of the two.
// Torch-free header; `styleerd eval` drives it and supplies the generator as a callback.
#pragma once

#include "core/model/offline_only.h"

#include <functional>
#include <string>
#include <vector>

#include "core/judge/motion_judges.h"
#include "core/motion/clip.h"
#include "core/motion/result.h"
#include "core/train/eval_data.h"
#include "core/train/judges.h"

namespace styleerd {

// Runs the generator on one test clip: `input` transferred to `target_style` at intensity
// `alpha`, returned on the model skeleton. Called for every input in turn with all its
// targets and alphas before the next input, so an implementation may cache per input.
using TransferFn = std::function<Result<Clip>(const LabeledClip& input,
                                              const std::string& target_style, float alpha)>;

// Runs the generator on one input mixing two styles at alpha 1, B with share `mix` (the
// stylizer's StyleControl: two styles proper each at full strength until the other's share
// passes one half, stylizer.h), on the model skeleton.
using MixTransferFn = std::function<Result<Clip>(
    const LabeledClip& input, const std::string& style_a, const std::string& style_b, float mix)>;

struct EvalOptions {
  std::string neutral_style = "normal";
  std::vector<float> alphas = {1.0f, 0.5f, 0.0f};  // the first is the headline's
  int stride_frames = 12;    // between judged windows (window length: the judges')
  int response_frames = 10;  // responsiveness: the first frames only
  float contact_height_m = 0.025f;
  std::function<void(const std::string&)> log;  // progress lines; may be empty
  // The second family of judges; null: the conv judges only. Judged every stride_frames with
  // the motion judges' own window length.
  const MotionJudges* motion_judges = nullptr;
  // Mixing (issue 14 item 3), with motion judges: every pair of the styles other than the
  // neutral one, mixed at `mix_share` (the share of the second style of each pair, in (0, 1))
  // on every neutral input. Empty: not measured.
  MixTransferFn mix_transfer;
  float mix_share = 0.5f;
  // Style to style (issue 14 item 3): every styled input also transferred, at the first
  // alpha, to every styled target other than its own style, judged for style and content.
  bool style_to_style = true;
};

// Styled inputs transferred to every other styled target at the first alpha, per input style
// (issue 14: style-to-style transfer keeps content at least 90%). Shares of windows, by each
// family; the motion ones are 0 without motion judges.
struct StyleToStyleResult {
  std::string input_style;
  int inputs = 0, transfers = 0, windows = 0, motion_windows = 0;
  double style_accuracy = 0.0, content_accuracy = 0.0;
  double motion_style_accuracy = 0.0, motion_content_accuracy = 0.0;
};

// One pair of styles mixed on the neutral inputs, judged by the motion judges per window: the
// shares of windows whose most probable style is A, is B, is either; and of windows where both
// A and B have probability at least 0.2 (issue 14: a 50/50 mix is one of its two styles in at
// least 90% of windows, each with probability at least 0.2); and of windows that keep the
// input's content.
struct MixResult {
  std::string style_a, style_b;
  float share = 0.5f;  // of style_b
  int inputs = 0, windows = 0;
  double read_a = 0.0, read_b = 0.0, read_either = 0.0, both_probable = 0.0;
  double content_kept = 0.0;  // windows read as the input's content
  // The style most windows read that is neither A nor B, and its share ("" when none).
  std::string most_read_other;
  double most_read_other_share = 0.0;
};

// Accuracy of the judges on real test windows under one condition ("clean", "noise 1 deg", ...).
struct JudgeAccuracy {
  std::string condition;
  double style_accuracy = 0.0;
  double content_accuracy = 0.0;
  int windows = 0;
  double motion_style_accuracy = 0.0, motion_content_accuracy = 0.0;  // the motion judges
  int motion_windows = 0;
};

struct AlphaResult {
  float alpha = 1.0f;
  double fmd = 0.0;               // transferred vs real windows of the target style
  double style_accuracy = 0.0;    // share of transferred windows judged the target style
  double content_accuracy = 0.0;  // share judged the input's content
  int windows = 0;
  double motion_style_accuracy = 0.0, motion_content_accuracy = 0.0;  // the motion judges
  int motion_windows = 0;
  // The motion judges' probability of the target, mean over windows, then over inputs (0
  // without motion judges or with one alpha).
  double motion_target_probability = 0.0;
  // The lower of the two families (the conv judges' alone without motion judges).
  double headline_style_accuracy() const;
  double headline_content_accuracy() const;
};

struct StyleResult {
  std::string style;  // the target style
  int inputs = 0;     // clips transferred to it (neutral ones; styled ones for neutral)
  int real_clips = 0;
  double fmd_identity = 0.0;            // inputs untouched vs real target windows
  double fmd_real_vs_real = 0.0;        // two disjoint halves of the real target clips
  double real_response_accuracy = 0.0;  // the judge on the first frames of real target clips
  std::vector<AlphaResult> alphas;      // empty without a generator
  double response_accuracy = 0.0;       // first frames of transferred clips, alphas[0]
  std::string most_confused_style;      // the most frequent wrong judgement at alphas[0]
  double most_confused_style_share = 0.0;
  // The transfers at alphas[0] judged again after 2 degrees of rotation noise and a 5-frame
  // blur (the judges' harshest condition on real clips): a judgement that rests on patterns
  // too fine to be motion, an adversarial pattern for the judges, does not survive it.
  double perturbed_style_accuracy = 0.0;
  double perturbed_content_accuracy = 0.0;
  double motion_perturbed_style_accuracy = 0.0, motion_perturbed_content_accuracy = 0.0;
  double foot_slide_input_cm_s = 0.0;   // over the inputs
  double foot_slide_output_cm_s = 0.0;  // over the outputs at alphas[0]
  // Smoothness (issue 14 item 3) at alphas[0]: shares of frames with a single-frame spike
  // (eval_metrics.h), over the inputs and the outputs, and the outputs whose peak joint
  // acceleration is above that of every real test clip of the target style and the input's
  // content (counted over the outputs for which such real clips exist).
  double spike_share_input = 0.0, spike_share_output = 0.0;
  int outputs_above_real_peak = 0, outputs_with_real_peak = 0;
  double median_peak_accel_output = 0.0;  // m/s^2
  double real_peak_accel_max = 0.0;       // the largest over the real clips of the style
  // Intensity (issue 14 item 3), with motion judges and more than one alpha: the inputs whose
  // target probability (the motion judges', mean over windows) never falls as alpha rises,
  // of those judged. With alpha 0 among the alphas: the mean joint distance of the transfers
  // at alpha 0 to their inputs, world positions on the model skeleton (-1 without).
  int inputs_monotone = 0, inputs_judged_over_alphas = 0;
  double alpha0_joint_distance_cm = -1.0;
};

// Content kept, per input content: how the content judge reads real clips of it and the
// transferred clips made from them (all targets, the first alpha).
struct ContentResult {
  std::string content;
  int real_windows = 0;
  double real_accuracy = 0.0;
  int transferred_windows = 0;
  double transferred_accuracy = 0.0;
  std::string most_confused;  // the most frequent wrong judgement of transferred windows
  double most_confused_share = 0.0;
  // Share judged a content of the same family (content_family): the action kept, a finer
  // distinction (waving or a held raise, straight or turning) lost.
  double family_accuracy = 0.0;
  double motion_real_accuracy = 0.0, motion_transferred_accuracy = 0.0;  // the motion judges
};

// The motion judges as the runtime label detector (MotionJudges::read_clip) on whole real
// clips under one condition: shares of clips whose labels it reads right, that it calls
// uncertain, and that it gets wrong while certain above 80% confidence.
struct DetectorAccuracy {
  std::string condition;
  int clips = 0;
  double style_right = 0.0, content_right = 0.0;
  double style_uncertain = 0.0, content_uncertain = 0.0;
  int wrong_and_confident = 0;         // a label wrong, not uncertain, confidence above 0.8
  double neutral_read_as_style = 0.0;  // neutral clips read (certain) as another style
};

// One cell of the target style x input content table, at the first alpha: the share of the
// transferred windows judged the target style and the input's content, by each family.
struct CellResult {
  std::string target, content;
  int windows = 0, motion_windows = 0;
  double style_accuracy = 0.0, content_accuracy = 0.0;
  double motion_style_accuracy = 0.0, motion_content_accuracy = 0.0;
};

// The family of a bandai2 content: "raise-up-left-hand" and "wave-left-hand" are "left-hand",
// "walk-turn-left" is "walk"; any other name is its own family.
std::string content_family(const std::string& content);

struct EvalReport {
  int test_clips = 0;
  int window_frames = 0;
  int stride_frames = 0;
  int response_frames = 0;
  std::string judges_summary;
  std::vector<JudgeAccuracy> judges;
  std::vector<JudgeAccuracy> judges_per_style;  // clean, per real style ("style: name")
  bool has_motion = false;                      // the motion judges were given
  std::string motion_summary;
  // Windows of real neutral clips judged some other style (clean), by each family.
  double neutral_read_as_style = 0.0, motion_neutral_read_as_style = 0.0;
  std::vector<DetectorAccuracy> detector;  // clean and noise + blur; empty without motion judges
  bool has_transfer = false;
  std::vector<StyleResult> styles;
  std::vector<ContentResult> contents;  // empty without a generator
  std::vector<CellResult> cells;        // target x content; empty without a generator
  std::vector<MixResult> mixes;         // empty without EvalOptions::mix_transfer
  // Per styled input style; empty without a generator or EvalOptions::style_to_style.
  std::vector<StyleToStyleResult> style_to_style;
  double real_spike_share = 0.0;  // frames of every real test clip with a spike
  double seconds = 0.0;
};

// Evaluates `transfer` (may be empty: judges and floors only) on `test`. Fails with a message
// when a test clip's style or content is unknown to the judges, a style has fewer than 2 real
// clips, or a transfer fails (the message names the clip).
Result<EvalReport> evaluate(const Judges& judges, const std::vector<LabeledClip>& test,
                            const TransferFn& transfer, const EvalOptions& options);

// The report as Markdown tables (judges first, then one row per target style and the mean).
std::string format_markdown(const EvalReport& report);

}  // namespace styleerd
