// A training run's networks (trainer.h) and the files that keep them: the checkpoint folder
// (networks, optimizers, the run's state and its own copy of the model file, for --resume) and
// the loss log (one CSV row per epoch and stage).
//
// Internal to core/train: includes LibTorch.
#pragma once

#include "core/model/offline_only.h"

#include <torch/torch.h>

#include <filesystem>
#include <memory>
#include <string>

#include "core/model/model_file.h"
#include "core/model/networks.h"
#include "core/motion/result.h"
#include "core/train/content_classifier.h"
#include "core/train/discriminator.h"
#include "core/train/trainer.h"
#include "core/train/trainer_parts.h"

namespace styleerd::train_parts {

// ---- The loss log.

// Appends an epoch's row (and the header to a new or empty file).
Status append_csv(const std::string& path, const EpochLog& e);

// A log written by an older trainer has fewer columns: rewrites it under the current header,
// its rows padded with zeros (the losses it did not have), so old and new rows line up. A log
// whose columns are not a beginning of the current ones is an error naming it.
Status upgrade_csv(const std::string& path);

// ---- The checkpoint.

// How far a run got: its state.txt.
struct CheckpointState {
  int classifier_epochs_done = 0;
  int pose_classifier_epochs_done = 0;   // 0 in checkpoints written before it existed
  int style_classifier_epochs_done = 0;  // 0 in checkpoints written before D_S existed
  int generator_epochs_done = 0;
  // Batches of the next generator epoch already trained (a stop inside an epoch); 0 at an
  // epoch boundary.
  int generator_batches_done = 0;
};

// dir/state.txt, or an error naming the folder (no state.txt) or the file (negative counts).
Result<CheckpointState> read_state(const std::string& dir);

// The checkpoint's own copy of the model file, which carries the normalization the run was
// started with (absent in checkpoints written before it existed).
inline constexpr const char* kCheckpointModel = "model.styleerd";

// The networks of a run and their optimizers. The pose-aware classifier and D_S exist only
// where they are used or were trained before (so runs without them draw the same random
// numbers as before they existed); the average only with an EMA decay.
struct Networks {
  StyleErd generator{nullptr};
  StyleErd generator_ema{nullptr};  // the weights' moving average
  FTAttDiscriminator discriminator{nullptr};
  ContentClassifier classifier{nullptr};        // D_C
  ContentClassifier pose_classifier{nullptr};   // without InstanceNorm (w_content_pose)
  ContentClassifier style_classifier{nullptr};  // D_S (w_style)
  std::unique_ptr<torch::optim::Adam> opt_g, opt_d, opt_c, opt_p, opt_s;
};

// The generator, the critic and D_C with their optimizers, freshly initialized (in this order,
// from LibTorch's generator).
Status build_fresh_networks(Networks& n, const ModelFile& metadata, const Tensors& t,
                            const TrainOptions& options);

// A classifier without InstanceNorm on the classifiers' input with `outputs` classes (the
// pose-aware content classifier: t.nC, D_S: t.nS) and its optimizer.
Status build_plain_classifier(ContentClassifier& net, std::unique_ptr<torch::optim::Adam>& opt,
                              const Tensors& t, int outputs, const TrainOptions& options);

// Loads options.resume_dir's networks and optimizers over fresh ones (building the classifiers
// it trained that are not there yet; the average only when options.ema_decay > 0 and the
// checkpoint has one); this run's learning rates apply, not the saved ones.
Status restore_networks(Networks& n, const CheckpointState& state, const ModelFile& metadata,
                        const Tensors& t, const TrainOptions& options);

// The model file (the average when there is one) at options.out_path, and the checkpoint
// folder ckpt_dir (written as ckpt_dir.tmp and renamed over it, so a failed save keeps the
// last checkpoint).
Status save_run(Networks& n, const CheckpointState& state, const ModelFile& metadata,
                const std::string& ckpt_dir, const TrainOptions& options);

}  // namespace styleerd::train_parts
