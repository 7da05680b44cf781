#include "core/train/content_classifier.h"

namespace styleerd {

ContentClassifierImpl::ContentClassifierImpl(const ContentClassifierOptions& options)
    : options_(options) {
  TORCH_CHECK(options.num_contents > 0, "content classifier: need at least one content, got ",
              options.num_contents);
  convs_ = register_module(
      "convs", TemporalConvStack(options.input_dim, options.channels, options.instance_norm,
                                 /*activate_last=*/true));
  head_ =
      register_module("head", torch::nn::Linear(convs_->output_channels(), options.num_contents));
}

ContentClassifierOutput ContentClassifierImpl::forward(torch::Tensor x) {
  TORCH_CHECK(x.dim() == 3 && x.size(1) >= 1 && x.size(2) == options_.input_dim,
              "content classifier: input must be [B, T, ", options_.input_dim, "], got ",
              x.sizes());
  // InstanceNorm needs more than one frame per channel at every layer (kept for the variant
  // without it, so both accept the same windows).
  TORCH_CHECK(convs_->output_frames(static_cast<int>(x.size(1))) >= 2,
              "content classifier: ", x.size(1), " frames are too few for ",
              options_.channels.size(), " layers");
  ContentClassifierOutput out;
  out.features = convs_->forward(x.transpose(1, 2));
  // Mean over time, so the logits do not depend on where in the window a step falls.
  out.logits = head_->forward(out.features.back().mean(2));
  return out;
}

}  // namespace styleerd
