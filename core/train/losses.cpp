#include "core/train/losses.h"

#include <cmath>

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

namespace {

torch::Tensor difference_magnitudes(const torch::Tensor& positions, int order, const char* who) {
  TORCH_CHECK(order == 2 || order == 3, who, ": the difference order must be 2 or 3, got ", order);
  TORCH_CHECK(positions.dim() == 4 && positions.size(3) == 3, who,
              ": positions must be [B, T, J, 3], got ", positions.sizes());
  TORCH_CHECK(positions.size(1) > order, who, ": needs at least ", order + 1, " frames, got ",
              positions.size(1));
  torch::Tensor d = positions;
  for (int k = 0; k < order; ++k) {
    const int64_t T = d.size(1);
    d = d.slice(1, 1, T) - d.slice(1, 0, T - 1);
  }
  return d.pow(2).sum(-1).add(1e-12).sqrt();  // [B, T - order, J]; finite gradient at 0
}

}  // namespace

torch::Tensor difference_excess_loss(const torch::Tensor& positions, const torch::Tensor& limits,
                                     int order) {
  const torch::Tensor magnitude = difference_magnitudes(positions, order, "difference_excess_loss");
  TORCH_CHECK(limits.dim() == 1 && limits.size(0) == positions.size(2),
              "difference_excess_loss: limits must be [J] = [", positions.size(2), "], got ",
              limits.sizes());
  TORCH_CHECK(limits.min().item<double>() > 0, "difference_excess_loss: limits must be > 0");
  return torch::relu(magnitude / limits - 1.0).pow(2).mean();
}

torch::Tensor difference_limits(const torch::Tensor& positions, int order, double quantile,
                                double floor) {
  TORCH_CHECK(quantile >= 0 && quantile <= 1, "difference_limits: quantile ", quantile,
              " not in [0, 1]");
  torch::NoGradGuard no_grad;
  const torch::Tensor magnitude = difference_magnitudes(positions, order, "difference_limits");
  const torch::Tensor per_joint = magnitude.reshape({-1, positions.size(2)});  // [rows, J]
  const int64_t rows = per_joint.size(0);
  // The k-th smallest (k = round(quantile (rows - 1))), by sorting each joint's column: unlike
  // torch::quantile it has no size limit.
  const int64_t k = std::llround(quantile * static_cast<double>(rows - 1));
  const torch::Tensor sorted = std::get<0>(per_joint.sort(0));
  return sorted.select(0, k).clamp_min(floor);
}

}  // namespace styleerd
