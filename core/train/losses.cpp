#include "core/train/losses.h"

namespace styleerd {
namespace {

// d/dx acos(x) = -1/sqrt(1 - x^2) is infinite at 1; (acos x)^2 has a finite slope there, but
// autograd multiplies 0 by infinity. Below 1 - 1e-6 the factor stays under ~710 in float.
constexpr double kMaxAbsDot = 1.0 - 1e-6;

}  // namespace

torch::Tensor quat_angle_loss(const torch::Tensor& pred, const torch::Tensor& target) {
  TORCH_CHECK(pred.dim() >= 1 && pred.size(-1) == 4,
              "quat_angle_loss: quaternions must be [..., 4], got ", pred.sizes());
  TORCH_CHECK(pred.sizes() == target.sizes(), "quat_angle_loss: shapes differ, ", pred.sizes(),
              " vs ", target.sizes());
  auto dot = (pred * target).sum(-1).abs().clamp_max(kMaxAbsDot);
  return torch::acos(dot).pow(2).mean();
}

torch::Tensor lsgan_generator_loss(const torch::Tensor& fake_scores) {
  TORCH_CHECK(fake_scores.numel() > 0, "lsgan_generator_loss: no scores");
  return fake_scores.pow(2).mean();
}

torch::Tensor lsgan_critic_loss(const torch::Tensor& real_scores,
                                const torch::Tensor& fake_scores) {
  TORCH_CHECK(real_scores.numel() > 0 && fake_scores.numel() > 0, "lsgan_critic_loss: no scores");
  return (real_scores - 1.0).pow(2).mean() + (fake_scores + 1.0).pow(2).mean();
}

torch::Tensor lsgan_fake_loss(const torch::Tensor& scores) {
  TORCH_CHECK(scores.numel() > 0, "lsgan_fake_loss: no scores");
  return (scores + 1.0).pow(2).mean();
}

torch::Tensor r1_penalty(const torch::Tensor& real_scores, const torch::Tensor& real_inputs) {
  TORCH_CHECK(real_inputs.requires_grad(),
              "r1_penalty: real_inputs must require grad (call requires_grad_(true) before the "
              "discriminator)");
  TORCH_CHECK(real_inputs.dim() >= 1 && real_inputs.size(0) > 0, "r1_penalty: empty batch");
  if (!real_scores.requires_grad()) return torch::zeros({}, real_inputs.options());
  auto grads = torch::autograd::grad({real_scores.sum()}, {real_inputs}, /*grad_outputs=*/{},
                                     /*retain_graph=*/true, /*create_graph=*/true,
                                     /*allow_unused=*/true);
  if (!grads[0].defined()) return torch::zeros({}, real_inputs.options());
  return grads[0].pow(2).reshape({real_inputs.size(0), -1}).sum(1).mean();
}

torch::Tensor perceptual_loss(const std::vector<torch::Tensor>& features_a,
                              const std::vector<torch::Tensor>& features_b) {
  TORCH_CHECK(!features_a.empty(), "perceptual_loss: no feature maps");
  TORCH_CHECK(features_a.size() == features_b.size(), "perceptual_loss: ", features_a.size(),
              " vs ", features_b.size(), " feature maps");
  torch::Tensor total;
  for (size_t l = 0; l < features_a.size(); ++l) {
    TORCH_CHECK(features_a[l].sizes() == features_b[l].sizes(), "perceptual_loss: layer ", l,
                " shapes differ, ", features_a[l].sizes(), " vs ", features_b[l].sizes());
    auto layer = (features_a[l] - features_b[l]).pow(2).mean();
    total = total.defined() ? total + layer : layer;
  }
  return total / static_cast<double>(features_a.size());
}

}  // namespace styleerd
