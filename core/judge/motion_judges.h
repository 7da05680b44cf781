// The motion judges (issue 14 item 2, issue 13 item 4): a second family of judges, of another
// kind than the LibTorch conv nets of core/train, and the runtime label detector. Torch-free.
//
// Two classifiers, style and content: multinomial logistic regression (logistic_regression.h)
// on the hand-made window features of motion_features.h, standardized with the training
// windows' statistics. Trained in plain C++ on bandai2 train/ windows and on copies of every
// take with rotation noise (0.5-2.5 degrees) and a 3- or 5-frame blur; a temperature per
// classifier is fitted on held-out takes (bandai2 val/), so the probabilities are calibrated.
//
// Out of distribution: each window's standardized features are compared with the training
// windows of every content (per feature mean and std in standardized units); its score is the
// root mean square z-distance to the nearest content. A clip is "unlike the training data" when
// the median of its windows' scores is above the threshold, the ood_quantile of the held-out
// windows' scores. Then, or when a label's calibrated confidence is under min_confidence, the
// detector calls that label uncertain: its best guess is shown as a guess, and the caller keeps
// its default (a neutral walk).
//
// Turning: a content is also uncertain when the clip turns (peak_turn_degrees over a window)
// far less or far more than any training take of that content did (under half the least,
// where they all turn more than 10 degrees; over 1.5 times the most plus 10 degrees): a
// straight walk is never read as a turn with confidence, whatever its stride looks like.
//
// File: a text file (`styleerd-motion-judges 1`, see motion_judges_file.cpp), every count and
// number checked on reading; errors name the file, the line and the problem.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/judge/logistic_regression.h"
#include "core/judge/motion_features.h"
#include "core/model/features.h"
#include "core/motion/clip.h"
#include "core/motion/result.h"

namespace styleerd {

enum class MotionLabel { kStyle, kContent };

struct MotionJudgeOptions {
  int window_frames = 60;        // 2 s at the model's 30 fps: a gait cycle and more
  int stride_frames = 15;        // between training windows
  int short_window_frames = 30;  // also trained on, for clips shorter than a window
  int augmented_copies = 2;      // per take: noise + blur, and noise or blur alone
  uint32_t seed = 1;
  LogisticOptions logistic;
  double ood_quantile = 0.99;   // of the held-out windows' scores
  double min_confidence = 0.5;  // below it a label is uncertain
};

// A take to train or calibrate on: a clip on the model skeleton and its labels.
struct JudgeTake {
  const Clip* model_clip = nullptr;
  std::string style, content;
};

// One window's reading: calibrated probabilities per class and the out-of-distribution score.
struct WindowReading {
  std::vector<float> style, content;
  float ood_score = 0.0f;
};

// A whole clip's reading (the detector): the class with the highest mean probability over the
// windows, that mean as its confidence.
struct MotionReading {
  std::string style, content;
  double style_confidence = 0.0, content_confidence = 0.0;
  int windows = 0;
  double ood_score = 0.0;     // median over the windows
  double turn_degrees = 0.0;  // peak_turn_degrees of the clip
  bool out_of_distribution = false;
  bool style_uncertain = false, content_uncertain = false;
  std::string uncertain_reason;  // "" when both labels are certain
};

// A classifier as the file stores it.
struct MotionClassifier {
  std::vector<std::string> classes;
  LogisticModel model;
};

class MotionJudges {
 public:
  // Trains on `train` (bandai2 train/) and calibrates on `held_out` (bandai2 val/). `log`
  // receives progress lines (may be empty). Fails when a set is empty, a take is not on the
  // model skeleton, or a held-out label is unknown to the training set.
  static Result<MotionJudges> train(const std::vector<JudgeTake>& train,
                                    const std::vector<JudgeTake>& held_out,
                                    const MotionJudgeOptions& options,
                                    const std::function<void(const std::string&)>& log = {});
  // Reads a file written by save(); `parse` reads its text (`name` is used in messages).
  static Result<MotionJudges> load(const std::string& path);
  static Result<MotionJudges> parse(const std::string& text, const std::string& name);
  Status save(const std::string& path) const;
  std::string serialize() const;

  const std::vector<std::string>& styles() const { return style_.classes; }
  const std::vector<std::string>& contents() const { return content_.classes; }
  int find_style(const std::string& name) const;    // -1 if absent
  int find_content(const std::string& name) const;  // -1 if absent
  const std::vector<std::string>& joint_names() const { return joint_names_; }
  int window_frames() const { return window_frames_; }
  int stride_frames() const { return stride_frames_; }
  double ood_threshold() const { return ood_threshold_; }
  double min_confidence() const { return min_confidence_; }
  const MotionClassifier& classifier(MotionLabel label) const {
    return label == MotionLabel::kStyle ? style_ : content_;
  }
  // How the judges were trained and calibrated (one line).
  const std::string& training_summary() const { return summary_; }

  // Each window [start, start + length) of a clip's features (on the file's skeleton).
  Result<std::vector<WindowReading>> read_windows(const ClipFeatures& features,
                                                  const std::vector<int>& starts, int length) const;
  // The predicted class of each window (index into styles() or contents()).
  Result<std::vector<int>> classify(MotionLabel label, const ClipFeatures& features,
                                    const std::vector<int>& starts, int length) const;
  // The detector: windows of window_frames() every stride_frames (one window of the whole clip
  // when shorter). Fails on a clip shorter than kMinMotionWindowFrames or a skeleton whose
  // joints are not the file's, saying which.
  Result<MotionReading> read_clip(const Clip& model_clip, int stride_frames = 15) const;
  Result<MotionReading> read_clip(const ClipFeatures& features, int stride_frames = 15) const;

  MotionJudges() = default;

 private:
  friend struct MotionJudgesFile;
  Status finish();  // joints_ from joint_names_, after training or reading

  std::vector<std::string> joint_names_;
  MotionJoints joints_;
  int window_frames_ = 60, stride_frames_ = 15;
  Normalizer standardizer_;  // of the training windows' features (std floored at 1e-3)
  MotionClassifier style_, content_;
  // Out of distribution: per content, mean and std of the standardized training features.
  std::vector<std::vector<float>> ood_mean_, ood_std_;
  // Per content, the least and most peak_turn_degrees of its training takes.
  std::vector<float> turn_min_deg_, turn_max_deg_;
  double ood_threshold_ = 0.0;
  double min_confidence_ = 0.5;
  std::string summary_;
};

}  // namespace styleerd
