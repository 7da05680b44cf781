// Pieces of the trainer (trainer.h) shared with the style teacher (teacher.h): the training
// data as tensors, batches of windows, slices of the frame vector, the reconstruction loss,
// the classifiers' view of generator output, reseeding and the progress line.
//
// Internal to core/train: includes LibTorch.
#pragma once

#include "core/model/offline_only.h"

#include <torch/torch.h>

#include <chrono>
#include <cstdint>
#include <string>

#include "core/model/networks.h"
#include "core/train/dataset.h"

namespace styleerd::train_parts {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t);
// "hh:mm:ss".
std::string format_duration(double seconds);

// The training data as tensors, plus the slices of the frame vector the losses use.
struct Tensors {
  torch::Tensor raw;             // [N, F]
  torch::Tensor norm;            // [N, F]
  torch::Tensor window_start;    // [W] int64, row of the first frame
  torch::Tensor window_style;    // [W] int64
  torch::Tensor window_content;  // [W] int64
  torch::Tensor mean, std;       // [F]
  int J = 0, F = 0, T = 0, nS = 0, nC = 0, neutral = 0;
};

Tensors make_tensors(const Dataset& data);

// One batch of windows.
struct Batch {
  torch::Tensor x_raw, x_norm;   // [B, T, F]
  torch::Tensor style, content;  // [B] int64
  torch::Tensor style_onehot, content_onehot;
};

Batch make_batch(const Tensors& t, const torch::Tensor& window_indices);

// The transfer's target per window of input style `style` [B]: a uniformly drawn non-neutral
// style for neutral inputs; the neutral style for styled inputs, except a share
// `styled_to_styled` of them (each drawn with that probability) that get a uniformly drawn
// non-neutral style other than their own. Draws from LibTorch's generator; with
// styled_to_styled 0 it draws exactly what it drew before the option existed.
torch::Tensor transfer_targets(const Tensors& t, const torch::Tensor& style,
                               double styled_to_styled = 0.0);

// An epoch's window order [W] int64 from LibTorch's generator: a permutation of the windows,
// or with `balance_styles` W windows drawn with replacement, each style's windows as likely
// in all as any other style's (weight 1 / that style's window count), so that a style with
// fewer takes is seen as often as one with more.
torch::Tensor epoch_window_order(const Tensors& t, bool balance_styles);

// Slices of normalized frame vectors [..., F].
torch::Tensor rotations_part(const Tensors& t, const torch::Tensor& x);
torch::Tensor positions_part(const Tensors& t, const torch::Tensor& x);
torch::Tensor velocities_part(const Tensors& t, const torch::Tensor& x);

// Normalizes generator output with the training statistics of the matching slice.
torch::Tensor normalize_slice(const Tensors& t, const torch::Tensor& values, int begin, int end);

// Generator output positions [B, T, J, 3] in metres -> normalized [B, T, 3J].
torch::Tensor normalized_positions(const Tensors& t, const GeneratorOutput& out);

struct RecLoss {
  torch::Tensor total, quat, pos, vel;
};

// L_rec = L_quat + 0.5 |p - p''|^2 + |v - v''|^2 of `rec` (positions normalized in
// rec_positions_norm) against the batch's windows.
RecLoss reconstruction_loss(const Tensors& t, const Batch& b, const GeneratorOutput& rec,
                            const torch::Tensor& rec_positions_norm);

// Generator output as the content and style classifiers see it: rotations, positions,
// velocities, all normalized, [B, T, 10J].
torch::Tensor classifier_input(const Tensors& t, const GeneratorOutput& out,
                               const torch::Tensor& positions_norm);

void set_requires_grad(torch::nn::Module& m, bool on);

// A seed for each place in a run (seed, stage, epoch, batch), so that where a run stops and
// resumes does not change what it draws.
uint64_t stream_seed(uint64_t seed, uint64_t stage, uint64_t epoch, uint64_t batch);

// Prints a progress line: rewritten in place on a terminal, every 30 s otherwise.
class Progress {
 public:
  explicit Progress(bool enabled);
  void update(const std::string& line, bool force = false);

 private:
  bool enabled_, tty_;
  Clock::time_point last_ = Clock::now() - std::chrono::hours(1);
};

}  // namespace styleerd::train_parts
