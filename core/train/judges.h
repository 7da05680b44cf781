// The evaluation judges (issue 4): a denoising autoencoder whose encoder gives the FMD
// features, and an independent style classifier and content classifier. All three are
// 1D temporal convolutions over windows of frames, trained on real clips of train/ only and
// never used to train the generator. Torch-free header (pimpl).
//
// Inputs (from ClipFeatures, so every judge sees what the model sees):
// - classifiers: local rotations (root without its heading) and root-relative positions in
//   the heading frame, 7 J floats per frame, normalized with training statistics whose
//   standard deviations are floored (0.05 for quaternion components, 2 cm for positions) so
//   joints that hardly move in the data do not turn 1 degree of jitter into a large signal.
//   Nothing that carries the capture session (root height, trajectory, skeleton offsets,
//   contacts) is an input.
// - autoencoder: the raw unit quaternions, 4 J floats per frame; trained to remove N(0, 0.03)
//   noise with the quaternion angle loss (supplementary A). FMD features are its last
//   encoder activations averaged over the window.
// Classifiers pool over time, so they accept any window of at least 10 frames; they are
// trained on full windows and 10-23 frame crops, with rotation noise and blur augmentation.
// Neither classifier uses InstanceNorm (unlike the generator's content classifier D_C): they
// judge, they do not supply style-free features.
#pragma once

#include "core/model/offline_only.h"

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/model/features.h"
#include "core/motion/result.h"
#include "core/train/eval_data.h"
#include "core/train/eval_metrics.h"

namespace styleerd {

struct JudgeOptions {
  int window_frames = 24;
  int stride_frames = 8;  // between training windows
  int epochs = 8;
  int batch_size = 64;
  double learning_rate = 1e-3;
  // Training stops after the epoch during which this many seconds have passed (0: no limit).
  double max_train_seconds = 300.0;
  uint32_t seed = 1;
};

enum class JudgeKind { kStyle, kContent };

// Start frames of windows of `length` frames, `stride` apart, covering a clip of num_frames;
// a clip shorter than length but at least 10 frames gives one window of the whole clip (its
// length is then min(length, num_frames); see window_length).
std::vector<int> window_starts(int num_frames, int length, int stride);
inline int window_length(int num_frames, int length) {
  return num_frames < length ? num_frames : length;
}

class Judges {
 public:
  static constexpr int kMinWindowFrames = 10;

  // Trains the three judges on `clips` (train/ only). `log` receives one line per epoch.
  static Result<std::unique_ptr<Judges>> train(const std::vector<LabeledClip>& clips,
                                               const JudgeOptions& options,
                                               const std::function<void(const std::string&)>& log);
  // Reads a file written by save(). Errors name the file (wrong format, truncated, ...).
  static Result<std::unique_ptr<Judges>> load(const std::string& path);
  Status save(const std::string& path) const;
  ~Judges();
  Judges(const Judges&) = delete;
  Judges& operator=(const Judges&) = delete;

  const std::vector<std::string>& styles() const;
  const std::vector<std::string>& contents() const;
  int find_style(const std::string& name) const;    // -1 if absent
  int find_content(const std::string& name) const;  // -1 if absent
  int window_frames() const;
  int num_joints() const;
  // How the judges were trained (clips, windows, epochs, seconds, final losses).
  const std::string& training_summary() const;

  // The predicted class (index into styles() or contents()) of each window [start,
  // start + length) of a clip's features. Fails on a layout mismatch, length < 10 or a window
  // out of range.
  Result<std::vector<int>> classify(JudgeKind kind, const ClipFeatures& features,
                                    const std::vector<int>& starts, int length) const;
  // FMD features of each window (one row per start).
  Result<FeatureRows> fmd_features(const ClipFeatures& features, const std::vector<int>& starts,
                                   int length) const;

 private:
  struct Impl;
  explicit Judges(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace styleerd
