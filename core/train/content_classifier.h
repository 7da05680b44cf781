// Content classifier D_C (paper section 3.2, "Content Supervision Module"): the
// discriminator's temporal convolutions on rotations, positions and velocities, each followed
// by InstanceNorm so the network attends to content and discards style. It is trained first,
// then frozen; its per-layer feature maps feed the perceptual loss.
//
// With instance_norm off, the same network is the trainer's pose-aware content classifier
// (TrainOptions::w_content_pose): InstanceNorm removes each channel's mean and scale over the
// window, so D_C cannot see a held pose (a raised arm, a lean into a turn) or how wide a
// motion is (a wave against a held raise's tremble); without it those are visible.
//
// Internal to core/train: includes LibTorch.
//
// Input x [B, T, F], F = 10 J (quaternions 4J, root-relative positions 3J, velocities 3J, in
// the model's feature order, normalized). Output: logits [B, num_contents] and every
// convolution block's output [B, C_l, T_l].
#pragma once

#include "core/model/offline_only.h"

#include <torch/torch.h>

#include <vector>

#include "core/train/discriminator.h"

namespace styleerd {

struct ContentClassifierOptions {
  int input_dim = 10 * 21;
  int num_contents = 10;
  std::vector<int64_t> channels = {64, 96, 128};
  bool instance_norm = true;  // false: the pose-aware variant (see above)
};

struct ContentClassifierOutput {
  torch::Tensor logits;                 // [B, num_contents]
  std::vector<torch::Tensor> features;  // one per convolution block, [B, C_l, T_l]
};

class ContentClassifierImpl : public torch::nn::Module {
 public:
  explicit ContentClassifierImpl(const ContentClassifierOptions& options);

  // x [B, T, F], T long enough that the last layer keeps 2 frames (T >= 5 for 3 layers; the
  // logits pool over time, so any longer T works). Throws c10::Error on a shape
  // mismatch.
  ContentClassifierOutput forward(torch::Tensor x);

  const ContentClassifierOptions& options() const { return options_; }

 private:
  ContentClassifierOptions options_;
  TemporalConvStack convs_{nullptr};
  torch::nn::Linear head_{nullptr};
};
TORCH_MODULE(ContentClassifier);

}  // namespace styleerd
