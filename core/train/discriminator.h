// FT-Att discriminator D_S (paper section 3.2, Fig. 3) and its ablation, the plain multi-class
// discriminator of Aberman et al. (paper section 4.4, "w/o attention").
//
// Internal to core/train: includes LibTorch, so only core/train .cpp files and tests include it.
//
// Input x [B, T, F]: T frames (T = 24 in the paper) of joint positions relative to the root
// followed by joint velocities, F = 6 J, normalized like the model's features.
// Conditioning: style [B, num_styles] and content [B, num_contents], one-hot (soft weights
// are accepted and act linearly through the MLP / head selection).
// Output: one score per sample [B]. Convention (DESIGN.md "Losses"): real -> +1, fake -> -1.
#pragma once

#include "core/model/offline_only.h"

#include <torch/torch.h>

#include <vector>

namespace styleerd {

struct DiscriminatorOptions {
  int input_dim = 6 * 21;  // F per frame
  int window_frames = 24;  // T
  int num_styles = 7;
  int num_contents = 10;
  // Output channels of the 1D temporal convolutions (kernel 5, padding 2). Every layer after
  // the first halves the time axis, so T' = T / 2^(layers - 1) (rounded up per layer).
  std::vector<int64_t> channels = {64, 96, 128};
  int attention_hidden = 64;  // width of the (style, content) MLP
  // false: the "no attention" ablation, one linear head per style on the flattened map.
  bool attention = true;
};

// The shared feature extractor: Conv1d + LeakyReLU(0.2) per layer, the last layer linear so the
// map (and the score) can take either sign. Returns every layer's output [B, C_l, T_l].
class TemporalConvStackImpl : public torch::nn::Module {
 public:
  // instance_norm: each convolution is followed by InstanceNorm1d (the content classifier's
  // style normalization); activate_last: the last layer gets the activation too.
  TemporalConvStackImpl(int input_dim, const std::vector<int64_t>& channels, bool instance_norm,
                        bool activate_last);
  // x [B, C_in, T] (channels first). Returns the output of every layer.
  std::vector<torch::Tensor> forward(torch::Tensor x);
  // Length of the time axis after all layers for an input of `frames`.
  int output_frames(int frames) const;
  int64_t output_channels() const { return channels_.back(); }

 private:
  std::vector<int64_t> channels_;
  bool instance_norm_;
  bool activate_last_;
  std::vector<torch::nn::Conv1d> convs_;
  std::vector<torch::nn::InstanceNorm1d> norms_;
};
TORCH_MODULE(TemporalConvStack);

struct DiscriminatorOutput {
  torch::Tensor score;             // [B]
  torch::Tensor feature_map;       // m [B, C', T']
  torch::Tensor feature_weights;   // w_f [B, C'] (undefined without attention)
  torch::Tensor temporal_weights;  // w_t [B, T'] (undefined without attention)
};

class FTAttDiscriminatorImpl : public torch::nn::Module {
 public:
  explicit FTAttDiscriminatorImpl(const DiscriminatorOptions& options);

  // x [B, T, F], style [B, nS], content [B, nC] -> score [B]. Throws c10::Error on shape
  // mismatch (callers in core/train wrap calls in guard_torch).
  torch::Tensor forward(torch::Tensor x, torch::Tensor style, torch::Tensor content);
  // The same, with the feature map and attention vectors (for inspection and tests).
  DiscriminatorOutput forward_detailed(torch::Tensor x, torch::Tensor style, torch::Tensor content);

  const DiscriminatorOptions& options() const { return options_; }
  int feature_frames() const { return feature_frames_; }  // T'

 private:
  void check_inputs(const torch::Tensor& x, const torch::Tensor& style,
                    const torch::Tensor& content) const;

  DiscriminatorOptions options_;
  int feature_frames_ = 0;
  TemporalConvStack convs_{nullptr};
  // Attention: MLP (style ++ content) -> hidden -> C' + T', sigmoid.
  torch::nn::Linear attention_hidden_{nullptr};
  torch::nn::Linear attention_out_{nullptr};
  // No attention: one linear head per style on the flattened map, [C' T'] -> nS.
  torch::nn::Linear style_heads_{nullptr};
};
TORCH_MODULE(FTAttDiscriminator);

}  // namespace styleerd
