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

struct TaughtEvalOptions {
  std::string style;  // the taught style
  std::string neutral_style = "normal";
  // Contents of the teaching clips: no take of them trains the judge.
  std::vector<std::string> teaching_contents = {"walk", "run"};
  // Neutral inputs of these contents are transferred (empty: every content).
  std::vector<std::string> input_contents = {"walk", "run"};
  std::vector<float> alphas = {1.0f, 0.5f};
  MotionJudgeOptions judge;
  std::function<void(const std::string&)> log;  // may be empty
};

struct TaughtAlpha {
  float alpha = 1.0f;
  int windows = 0;            // the style judge's
  double style_share = 0.0;   // windows read as the style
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
  int teaching_style_windows = 0, teaching_neutral_windows = 0;
  int inputs = 0;
  double input_style_share = 0.0;   // untouched inputs read as the style
  double input_content_kept = 0.0;  // and as their own content
  double fmd_inputs = 0.0;          // untouched inputs vs the style's real takes
  double fmd_neutral = 0.0;         // the neutral judge takes vs the style's real takes
  std::vector<TaughtAlpha> alphas;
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
