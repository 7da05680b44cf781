// Training of the Style-ERD generator with the paper's objective (section 3.2; DESIGN.md
// "The model", "Losses"), driven by `styleerd train`.
//
// Stages: (1) the content classifier D_C is trained on real windows (cross-entropy on the
// content label) and frozen; (2) generator and FT-Att discriminator are trained together:
//   L_gen = L_rec + w_adv L_adv + w_per L_per [+ w_content L_content + w_content_pose
//           L_content_pose, off by default: the cross-entropy of the transfer against the
//           input's content label, from the frozen D_C and from a frozen content classifier
//           without InstanceNorm; + w_style L_style, off by default: the cross-entropy of the
//           transfer against its target style from a frozen style classifier D_S;
//           + w_accel L_accel + w_jerk L_jerk, off by default: the transfer's joint
//           accelerations and jerks beyond those of real motion, losses.h
//           difference_excess_loss]
//   L_rec = L_quat + 0.5 |p - p''|^2 + |v - v''|^2
//   L_dis = L_cri + w_gp L_gp (R1 on real samples) [+ w_mismatch L_mismatch
//           + w_mismatch_content L_mismatch_content, off by default: real windows scored
//           under a style, or a content, they do not have, as fakes]
// Reconstruction targets the input style; the transfer targets a random non-neutral style
// for neutral inputs and the neutral style for styled inputs (with styled_to_styled > 0, a
// share of the styled inputs a random other non-neutral style instead). Positions and velocities
// enter the losses and the discriminator normalized with the training statistics.
//
// Each sample runs through the neutral branch once and through at most one style branch
// (that of its input style, for the reconstruction, or of its target, for the transfer):
// the batch is grouped by branch ("routing"), instead of running every branch on every sample.
//
// Randomness: every generator batch (and every classifier epoch) reseeds LibTorch's generator
// from (seed, stage, epoch, batch), and a checkpoint records how far the current epoch got, so
// a run stopped anywhere and resumed ends with the same weights as one that never stopped (for
// the same number of threads).
//
// Outputs: the model file (written at each checkpoint and at the end), a CSV with one row per
// epoch and stage holding every loss, and a checkpoint folder with models and optimizers.
// Torch-free header.
#pragma once

#include "core/model/offline_only.h"

#include <cstdint>
#include <string>
#include <vector>

#include "core/motion/result.h"
#include "core/train/dataset.h"

namespace styleerd {

// Bounds train_model checks, and `styleerd train` declares on its flags.
inline constexpr int kMinBatchSize = 2;          // windows per batch
inline constexpr double kMaxLossWeight = 100.0;  // every optional loss weight is in [0, this]

struct TrainOptions {
  std::string data_dir;  // folder of BVH files
  std::string out_path;  // the model file
  // Derived from out_path when empty: out_path + ".csv" and out_path + ".ckpt".
  std::string csv_path;
  std::string checkpoint_dir;
  std::string resume_dir;  // a checkpoint folder to continue from

  int epochs = 100;
  double time_limit_minutes = 0.0;  // 0: none; otherwise stop (and save) before it passes
  int batch_size = 64;
  uint64_t seed = 1;
  // 40 epochs take about 1.5 minutes on bandai2 and reach 97.5% training accuracy (8 epochs:
  // 80%); the perceptual loss keeps content only as well as these features tell it apart.
  int classifier_epochs = 40;
  double checkpoint_minutes = 5.0;
  int num_threads = 2;
  int max_batches_per_epoch = 0;  // 0: the whole epoch (tests and benchmarks use fewer)
  // Stop (and save) after this many generator batches in this run, as the time limit would,
  // mid-epoch if it falls there (0: no such stop). Tests use it to interrupt a run at an exact
  // place: a run resumed from there ends where an uninterrupted run ends.
  int stop_after_generator_batches = 0;

  // Loss weights and learning rates (paper section 3.2, supplementary A).
  double w_adv = 1.0, w_per = 0.1, w_gp = 128.0;
  double lr_generator = 1e-4, lr_discriminator = 5e-5, lr_classifier = 1e-3;
  // Exponential moving average of the generator's weights, updated after every generator
  // step (0: off). When on, the model file holds the average, which smooths the adversarial
  // game's step-to-step swings; the checkpoint keeps both.
  double ema_decay = 0.0;
  // Weight of mismatched pairs in the critic (0: off, the paper's objective). Each real window
  // is also scored under a style it does not have and must score as a fake, so the heads
  // must tell the styles apart instead of only spotting generated motion (as in
  // matching-aware discriminators for conditional GANs). Without it nothing stops a
  // discriminator from scoring a neutral walk as real under every style, and a generator that
  // stays near its neutral input is not pushed away from it.
  double w_mismatch = 0.0;
  // The same for contents (0: off): real windows scored under a content they do not have
  // count as fakes, so the critic checks that the transfer keeps the input's content.
  double w_mismatch_content = 0.0;
  // Weight of a content-classification term in the generator's loss (0: off, the paper's
  // objective): the frozen content classifier D_C must still read the transfer as the input's
  // content. The perceptual loss matches D_C's features layer by layer, which also asks the
  // transfer to keep what style changes; this term asks only for the label. D_C is the
  // trainer's own classifier, never the judges of `styleerd eval`.
  double w_content = 0.0;
  // The same cross-entropy from a second content classifier without InstanceNorm (0: off),
  // trained in stage 1 for classifier_epochs epochs beside D_C and frozen: it also sees held
  // poses and the width of a motion, which D_C's normalization removes, so it tells a held
  // raise from a wave, and the lean of a turn, as D_C cannot.
  double w_content_pose = 0.0;
  // Weight of a style-classification term in the generator's loss (0: off, the paper's
  // objective): a style classifier D_S (D_C's network without InstanceNorm, which would remove
  // the style, and one output per style) is trained in stage 1 on the real windows' styles for
  // classifier_epochs epochs and frozen; the generator is then asked that D_S read each
  // transfer as its target style (neutral inputs as the drawn style, styled inputs as neutral).
  // D_S is the trainer's own network, never the judges of `styleerd eval`.
  double w_style = 0.0;
  // Weight of the acceleration-excess term (0: off): the transfer's root-relative joint
  // accelerations beyond each joint's accel_quantile of the real training windows' are
  // penalized (difference_excess_loss, order 2), against the single-frame spikes of the
  // output (issue 14 item 3) without damping ordinary motion.
  double w_accel = 0.0;
  double accel_quantile = 0.999;
  // The same for the jerk (order 3) beyond each joint's jerk_quantile of the real windows':
  // against the high-frequency jitter of the output (the hands of the epoch-425 model jerk
  // seven times as much as real hands at the median).
  double w_jerk = 0.0;
  double jerk_quantile = 0.95;
  // The share of styled windows whose transfer targets another styled target (drawn
  // uniformly among the non-neutral styles other than their own) instead of the neutral
  // style: style-to-style transfer, which the paper's objective never trains (0: off).
  double styled_to_styled = 0.0;
  // The generator's epochs draw each style's windows as often as any other's
  // (train_parts::epoch_window_order); the classifiers' epochs stay permutations.
  bool balance_styles = false;

  // Ablations (paper Table 1).
  bool adversarial = true;             // --no-adv
  bool perceptual = true;              // --no-per
  bool attention = true;               // --no-attention: plain multi-head discriminator
  bool learned_initial_states = true;  // --no-init-states
  bool reconstruction_only = false;    // --rec-only: L_rec alone
  bool routed = true;                  // false: every branch on every sample (the slow baseline)

  bool progress = true;      // progress bar on stderr
  std::string command_line;  // recorded in the model's notes
  DatasetOptions dataset;
};

struct EpochLog {
  std::string stage;  // "classifier", "pose-classifier", "style-classifier" or "generator"
  int epoch = 0;      // 1-based within its stage
  double seconds = 0.0;
  double windows_per_second = 0.0;
  // Generator stage (means over the epoch's batches).
  double rec = 0, quat = 0, pos = 0, vel = 0, adv = 0, per = 0, cri = 0, gp = 0;
  double score_real = 0, score_fake = 0;
  double score_mismatch = 0;          // real windows under another style (0 when w_mismatch is 0)
  double score_mismatch_content = 0;  // under another content (0 when w_mismatch_content is 0)
  // D_C's cross-entropy of the transfer against the input's content, and the share of
  // transfers it reads as that content (logged whenever D_C runs: perceptual loss or
  // w_content on; 0 otherwise).
  double content_ce = 0, content_acc = 0;
  // The same from the pose-aware classifier (0 when w_content_pose is 0).
  double content_pose_ce = 0, content_pose_acc = 0;
  // D_S's cross-entropy of the transfer against its target style, and the share it reads as
  // that style (0 when w_style is 0).
  double style_ce = 0, style_acc = 0;
  // The acceleration-excess term on the transfer (logged whenever the transfer runs).
  double accel = 0;
  double jerk = 0;  // the jerk-excess term, likewise
  // Classifier stage.
  double cls_loss = 0, cls_accuracy = 0;
};

struct TrainSummary {
  int generator_epochs = 0;         // completed, including those before a resume
  double wall_seconds = 0.0;        // this run
  double windows_per_second = 0.0;  // generator stage, this run
  int64_t generator_batches = 0;    // generator batches trained in this run
  // L_rec (eval mode) on the same fixed windows before and after this run.
  double initial_rec = 0.0, final_rec = 0.0;
  double classifier_accuracy = 0.0;        // on the training windows, last classifier epoch
  double pose_classifier_accuracy = 0.0;   // the same for the pose-aware one, when trained
  double style_classifier_accuracy = 0.0;  // D_S's, when trained
  std::vector<EpochLog> log;               // this run's epochs
};

// The generator epochs a checkpoint folder has completed, or an error naming it.
Result<int> checkpoint_generator_epochs(const std::string& checkpoint_dir);

// Trains on options.data_dir (or on `data` when given, already loaded with the same options).
Result<TrainSummary> train_model(const TrainOptions& options, const Dataset* data = nullptr);

}  // namespace styleerd
