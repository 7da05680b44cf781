// Judging a taught style (issue 17 item 3; `styleerd eval --taught STYLE`).
//
// A style taught from a few clips has no judge of its own: the conv judges and the motion
// judges of `styleerd eval` know only the styles they were trained on. This evaluation
// trains one, of the motion judges' kind (hand-made motion features, logistic regression:
// core/judge), on real takes of the new style against the same actors' neutral takes, of the
// contents both have, leaving out every take of a content the teaching clips have (with the
// bandai1 recipe, walk and run: the judge never sees the clips, nor any other walk or run of
// either class). Then:
//   - how the judge reads real takes of the teaching contents (the clips themselves and the
//     same actors' neutral takes of those contents): what it can tell on such contents;
//   - the judge's own accuracy, leave one content out: for each content, a judge trained
//     without it reads that content's takes of both classes;
//   - neutral inputs (their contents in input_contents) untouched, and transferred to the
//     style at each alpha: the share of windows the judge reads as the style, and the share
//     of windows our conv content judge (judges.h) reads as the input's content;
//   - FMD (the conv judges' autoencoder features) of the transfers against the style's real
//     takes, beside the untouched inputs' and the neutral takes' FMD against them.
// Torch-free header.
#pragma once

#include "core/model/offline_only.h"

#include <functional>
#include <string>
#include <vector>

#include "core/judge/motion_judges.h"
#include "core/motion/result.h"
#include "core/train/eval_data.h"
#include "core/train/evaluation.h"
#include "core/train/judges.h"

namespace styleerd {

// MixTransferFn: evaluation.h.

struct TaughtEvalOptions {
  std::string style;  // the taught style
  std::string neutral_style = "normal";
  // Contents of the teaching clips: no take of them trains the judge.
  std::vector<std::string> teaching_contents = {"walk", "run"};
  // Neutral inputs of these contents are transferred (empty: every content).
  std::vector<std::string> input_contents = {"walk", "run"};
  std::vector<float> alphas = {1.0f, 0.5f};
  // Also pass the real takes of the style of the teaching contents through the model as
  // neutral inputs, at alpha 0 and 1 (TaughtEvalReport::through_model_*).
  bool through_model = true;
  MotionJudgeOptions judge;
  // Mixing the taught style with built-in ones (none: no mixing measured): each of mix_with
  // mixed with share `mix`, by mix_transfer; the built-in styles read by builtin_judges (the
  // motion judges of `styleerd eval`, which know the built-in styles and not the taught one).
  std::vector<std::string> mix_with;
  float mix = 0.5f;
  MixTransferFn mix_transfer;
  const MotionJudges* builtin_judges = nullptr;
  std::function<void(const std::string&)> log;  // may be empty
};

// The taught style mixed with built-in style `with` (share `mix` of `with`), beside both
// styles alone: what the taught judge and the built-in judges read.
struct TaughtMix {
  std::string with;
  float mix = 0.5f;
  int windows = 0;                         // the taught judge's, per transfer
  double taught_share_pure_taught = 0.0;   // transfers to the taught style alone, read as it
  double taught_share_pure_b = 0.0;        // transfers to `with` alone read as the taught style
  double taught_share = 0.0;               // the mixes read as the taught style
  double taught_probability = 0.0;         // the taught judge's mean probability of it on the mixes
  int builtin_windows = 0;                 // the built-in judges', per transfer
  double builtin_share_pure_taught = 0.0;  // transfers to the taught style read as `with`
  double builtin_share_pure_b = 0.0;       // transfers to `with` alone read as `with`
  double builtin_share = 0.0;              // the mixes read as `with`
  double content_kept = 0.0;               // the mixes, conv content judge
};

struct TaughtAlpha {
  float alpha = 1.0f;
  int windows = 0;                 // the style judge's
  double style_share = 0.0;        // windows read as the style
  double style_probability = 0.0;  // the judge's mean probability of the style
  // Its mean log-odds, log P(style) - log P(neutral) per window, clamped to +-30: unlike the
  // share and the probability it does not saturate, so it shows how far alpha moves a
  // transfer along the judge's own direction.
  double style_log_odds = 0.0;
  int content_windows = 0;    // the conv content judge's
  double content_kept = 0.0;  // windows read as the input's content
  double fmd = 0.0;           // against the style's real takes
};

struct TaughtContentRow {  // per input content, at the first alpha
  std::string content;
  // Real takes of the teaching contents (the clips and the same actors' neutral takes of those
  // contents), read by the judge: shares read as the style.
  double teaching_style_share = 0.0, teaching_neutral_share = 0.0;
  int teaching_style_windows = 0, teaching_neutral_windows = 0;
  int inputs = 0;
  double input_style_share = 0.0, style_share = 0.0, content_kept = 0.0;
};

struct TaughtEvalReport {
  std::string style;
  int judge_style_takes = 0, judge_neutral_takes = 0;  // takes the judge was trained on
  std::vector<std::string> judge_contents;
  double judge_held_out_accuracy = 0.0;  // leave one content out, windows of both classes
  int judge_held_out_windows = 0;
  // Real takes of the teaching contents (the clips and the same actors' neutral takes of those
  // contents), read by the judge: shares read as the style.
  double teaching_style_share = 0.0, teaching_neutral_share = 0.0;
  double teaching_style_probability = 0.0, teaching_neutral_probability = 0.0;  // mean
  double teaching_style_log_odds = 0.0, teaching_neutral_log_odds = 0.0;
  int teaching_style_windows = 0, teaching_neutral_windows = 0;
  // The real takes of the style of the teaching contents through the model as neutral inputs:
  // [0] at alpha 0 (the neutral branch: the model's own pass), [1] at alpha 1.
  int through_model_windows = 0;
  double through_model_share[2] = {0.0, 0.0}, through_model_log_odds[2] = {0.0, 0.0};
  int inputs = 0;
  double input_style_share = 0.0;  // untouched inputs read as the style
  double input_style_probability = 0.0, input_style_log_odds = 0.0;
  double input_content_kept = 0.0;  // and as their own content
  double fmd_inputs = 0.0;          // untouched inputs vs the style's real takes
  double fmd_neutral = 0.0;         // the neutral judge takes vs the style's real takes
  std::vector<TaughtAlpha> alphas;
  std::vector<TaughtMix> mixes;  // one per options.mix_with
  std::vector<TaughtContentRow> contents;
};

// `takes`: real takes of the style and of the neutral style (other styles are ignored), on the
// model skeleton; `inputs`: the clips to transfer (neutral ones of input_contents are used).
// Fails naming the problem when a class has no take left, no input remains, or a transfer
// fails (naming the clip).
Result<TaughtEvalReport> evaluate_taught_style(const std::vector<LabeledClip>& takes,
                                               const std::vector<LabeledClip>& inputs,
                                               const Judges& judges, const TransferFn& transfer,
                                               const TaughtEvalOptions& options);

std::string format_taught_markdown(const TaughtEvalReport& report);

}  // namespace styleerd
