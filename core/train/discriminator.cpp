#include "core/train/discriminator.h"

#include <string>

namespace styleerd {
namespace {

constexpr int kKernel = 5;
constexpr int kPadding = 2;
// LeakyReLU instead of ReLU: the paper (supplementary A) found it trains the discriminator
// faster.
constexpr double kLeakySlope = 0.2;

int conv_output_frames(int frames, int stride) {
  return (frames + 2 * kPadding - kKernel) / stride + 1;
}

}  // namespace

TemporalConvStackImpl::TemporalConvStackImpl(int input_dim, const std::vector<int64_t>& channels,
                                             bool instance_norm, bool activate_last)
    : channels_(channels), instance_norm_(instance_norm), activate_last_(activate_last) {
  TORCH_CHECK(input_dim > 0, "temporal convolutions: input_dim must be positive, got ", input_dim);
  TORCH_CHECK(!channels.empty(), "temporal convolutions: need at least one layer");
  int64_t in = input_dim;
  for (size_t l = 0; l < channels.size(); ++l) {
    TORCH_CHECK(channels[l] > 0, "temporal convolutions: layer ", l, " has no channels");
    // The first layer keeps the frame rate; later ones halve it (as in Aberman et al.).
    const int64_t stride = l == 0 ? 1 : 2;
    auto conv = torch::nn::Conv1d(
        torch::nn::Conv1dOptions(in, channels[l], kKernel).stride(stride).padding(kPadding));
    convs_.push_back(register_module("conv" + std::to_string(l), conv));
    if (instance_norm) {
      auto norm = torch::nn::InstanceNorm1d(torch::nn::InstanceNorm1dOptions(channels[l]));
      norms_.push_back(register_module("norm" + std::to_string(l), norm));
    }
    in = channels[l];
  }
}

std::vector<torch::Tensor> TemporalConvStackImpl::forward(torch::Tensor x) {
  std::vector<torch::Tensor> outputs;
  outputs.reserve(convs_.size());
  for (size_t l = 0; l < convs_.size(); ++l) {
    x = convs_[l]->forward(x);
    if (instance_norm_) x = norms_[l]->forward(x);
    if (l + 1 < convs_.size() || activate_last_) x = torch::leaky_relu(x, kLeakySlope);
    outputs.push_back(x);
  }
  return outputs;
}

int TemporalConvStackImpl::output_frames(int frames) const {
  for (size_t l = 0; l < convs_.size(); ++l) frames = conv_output_frames(frames, l == 0 ? 1 : 2);
  return frames;
}

FTAttDiscriminatorImpl::FTAttDiscriminatorImpl(const DiscriminatorOptions& options)
    : options_(options) {
  TORCH_CHECK(options.num_styles > 0 && options.num_contents > 0,
              "discriminator: need at least one style and one content, got ", options.num_styles,
              " and ", options.num_contents);
  TORCH_CHECK(options.window_frames > 0, "discriminator: window_frames must be positive");
  convs_ = register_module("convs", TemporalConvStack(options.input_dim, options.channels,
                                                      /*instance_norm=*/false,
                                                      /*activate_last=*/false));
  feature_frames_ = convs_->output_frames(options.window_frames);
  TORCH_CHECK(feature_frames_ > 0, "discriminator: window of ", options.window_frames,
              " frames is too short for ", options.channels.size(), " layers");
  const int64_t cprime = convs_->output_channels();
  if (options.attention) {
    attention_hidden_ = register_module(
        "attention_hidden",
        torch::nn::Linear(options.num_styles + options.num_contents, options.attention_hidden));
    attention_out_ = register_module(
        "attention_out", torch::nn::Linear(options.attention_hidden, cprime + feature_frames_));
  } else {
    style_heads_ = register_module("style_heads",
                                   torch::nn::Linear(cprime * feature_frames_, options.num_styles));
  }
}

void FTAttDiscriminatorImpl::check_inputs(const torch::Tensor& x, const torch::Tensor& style,
                                          const torch::Tensor& content) const {
  TORCH_CHECK(
      x.dim() == 3 && x.size(1) == options_.window_frames && x.size(2) == options_.input_dim,
      "discriminator: input must be [B, ", options_.window_frames, ", ", options_.input_dim,
      "], got ", x.sizes());
  TORCH_CHECK(
      style.dim() == 2 && style.size(0) == x.size(0) && style.size(1) == options_.num_styles,
      "discriminator: style must be [B, ", options_.num_styles, "], got ", style.sizes());
  TORCH_CHECK(content.dim() == 2 && content.size(0) == x.size(0) &&
                  content.size(1) == options_.num_contents,
              "discriminator: content must be [B, ", options_.num_contents, "], got ",
              content.sizes());
}

DiscriminatorOutput FTAttDiscriminatorImpl::forward_detailed(torch::Tensor x, torch::Tensor style,
                                                             torch::Tensor content) {
  check_inputs(x, style, content);
  DiscriminatorOutput out;
  out.feature_map = convs_->forward(x.transpose(1, 2)).back();  // [B, C', T']
  const int64_t cprime = out.feature_map.size(1);
  if (options_.attention) {
    auto hidden =
        torch::leaky_relu(attention_hidden_->forward(torch::cat({style, content}, 1)), kLeakySlope);
    // Sigmoid keeps both attentions in (0, 1): they weigh features, they cannot flip them.
    auto weights = torch::sigmoid(attention_out_->forward(hidden));
    out.feature_weights = weights.narrow(1, 0, cprime);
    out.temporal_weights = weights.narrow(1, cprime, feature_frames_);
    // score = sum(m o (w_f (x) w_t)); the outer product is a broadcast.
    auto attention = out.feature_weights.unsqueeze(2) * out.temporal_weights.unsqueeze(1);
    out.score = (out.feature_map * attention).sum({1, 2});
  } else {
    auto heads = style_heads_->forward(out.feature_map.flatten(1));  // [B, nS]
    out.score = (heads * style).sum(1);  // selects the target style's head for one-hot input
  }
  return out;
}

torch::Tensor FTAttDiscriminatorImpl::forward(torch::Tensor x, torch::Tensor style,
                                              torch::Tensor content) {
  return forward_detailed(std::move(x), std::move(style), std::move(content)).score;
}

}  // namespace styleerd
