// Losses of the Style-ERD objective (paper section 3.3, DESIGN.md "Losses").
//
// Internal to core/train: includes LibTorch. Every function returns a scalar tensor that keeps
// the autograd graph of its inputs; weights (w_adv = 1, w_per = 0.1, w_gp = 128) are applied by
// the trainer.
#pragma once

#include "core/model/offline_only.h"

#include <torch/torch.h>

#include <vector>

namespace styleerd {

// L_quat = mean over quaternions of (acos |r . r''|)^2 (paper Eq. 2): the squared rotation
// angle between them, halved, i.e. in [0, (pi/2)^2]. pred and target are [..., 4] unit
// quaternions of the same shape; q and -q count as equal. |r . r''| is clamped below 1 so the
// gradient stays finite where the quaternions agree.
torch::Tensor quat_angle_loss(const torch::Tensor& pred, const torch::Tensor& target);

// LSGAN with targets real -> +1, fake -> -1 and the generator aiming at 0, the midpoint
// (Mao et al.'s a = -1, b = 1, c = 0, which minimizes the Pearson chi^2 divergence):
//   generator: L_adv = mean D(fake)^2
//   critic:    L_cri = mean (D(real) - 1)^2 + mean (D(fake) + 1)^2
// Scores are [B] (any shape; means over all elements). The critic's fake scores should come
// from detached generator output.
torch::Tensor lsgan_generator_loss(const torch::Tensor& fake_scores);
torch::Tensor lsgan_critic_loss(const torch::Tensor& real_scores, const torch::Tensor& fake_scores);
// The critic's fake term alone, mean (D(x) + 1)^2: for other negatives than generated
// samples (real windows scored under a style they do not have).
torch::Tensor lsgan_fake_loss(const torch::Tensor& scores);

// R1 gradient penalty on real samples (Mescheder et al. 2018, paper Eq. 6):
// mean over the batch of |d sum(D(real)) / d real_b|^2. real_inputs must require grad and
// real_scores be computed from them; the gradient is built with create_graph so the penalty
// trains the critic. A discriminator whose scores do not depend on its input gives 0.
// Throws c10::Error when real_inputs does not require grad.
torch::Tensor r1_penalty(const torch::Tensor& real_scores, const torch::Tensor& real_inputs);

// L_per = |phi - phi'|^2 on the frozen content classifier's feature maps (paper Eq. 7):
// the mean over layers of each layer's mean squared difference. Both lists must have the
// same length and shapes. Gradients flow into both; detach the reference side if it is a
// target.
torch::Tensor perceptual_loss(const std::vector<torch::Tensor>& features_a,
                              const std::vector<torch::Tensor>& features_b);

// Motion beyond real motion (issue 14 item 3), for a finite difference of `order` 2
// (acceleration, a[t] = p[t+1] - 2 p[t] + p[t-1]) or 3 (jerk, p[t+2] - 3 p[t+1] + 3 p[t] -
// p[t-1]) of each joint's positions, in metres per frame^order: with limit[j] that of real
// motion (a quantile, difference_limits), the mean over batch, frames and joints of
// relu(|d| / limit - 1)^2. Zero for motion that never goes beyond the limits, so it removes
// spikes and jitter without damping ordinary motion. positions [B, T, J, 3] with
// T > order, limits [J] > 0.
torch::Tensor difference_excess_loss(const torch::Tensor& positions, const torch::Tensor& limits,
                                     int order);

// Per joint, the `quantile` of |d| (the difference of that order) over the frames of real
// windows: positions [N, T, J, 3] (T > order) -> [J], clamped below by `floor` so a joint that
// never moves does not get a zero limit.
torch::Tensor difference_limits(const torch::Tensor& positions, int order, double quantile,
                                double floor = 1e-5);

}  // namespace styleerd
