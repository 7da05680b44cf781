#include "core/train/losses.h"

#include <catch2/catch.hpp>

#include <cmath>

using namespace styleerd;

namespace {

// Quaternion (w, x, y, z) of `angle` radians about the unit axis (x, y, z).
torch::Tensor axis_angle(double angle, double x, double y, double z) {
  const double s = std::sin(angle / 2.0);
  return torch::tensor({static_cast<float>(std::cos(angle / 2.0)), static_cast<float>(s * x),
                        static_cast<float>(s * y), static_cast<float>(s * z)});
}

}  // namespace

TEST_CASE("Losses reject bad shapes", "[losses]") {
  CHECK_THROWS_WITH(quat_angle_loss(torch::zeros({2, 3}), torch::zeros({2, 3})),
                    Catch::Contains("[..., 4]"));
  CHECK_THROWS_WITH(quat_angle_loss(torch::zeros({2, 4}), torch::zeros({3, 4})),
                    Catch::Contains("shapes differ"));
  CHECK_THROWS(lsgan_generator_loss(torch::zeros({0})));
  CHECK_THROWS(lsgan_fake_loss(torch::zeros({0})));
  CHECK_THROWS(lsgan_critic_loss(torch::zeros({0}), torch::zeros({2})));
  CHECK_THROWS_WITH(r1_penalty(torch::zeros({2}), torch::zeros({2, 3})),
                    Catch::Contains("require grad"));
  CHECK_THROWS(perceptual_loss({}, {}));
  CHECK_THROWS(perceptual_loss({torch::zeros({2, 3})}, {}));
  CHECK_THROWS_WITH(perceptual_loss({torch::zeros({2, 3})}, {torch::zeros({2, 4})}),
                    Catch::Contains("layer 0"));
}

TEST_CASE("Quaternion angle loss", "[losses]") {
  // The clamp below |dot| = 1 leaves a floor of acos(1 - 1e-6)^2 = 2e-6; tolerance 1e-5.
  auto q = torch::stack(
      {axis_angle(0.3, 0, 1, 0), axis_angle(2.0, 0.6, 0.0, 0.8), axis_angle(-1.2, 1, 0, 0)});
  CHECK(quat_angle_loss(q, q).item<double>() == Approx(0.0).margin(1e-5));
  CHECK(quat_angle_loss(q, -q).item<double>() == Approx(0.0).margin(1e-5));

  // A 90 degree difference: dot = cos(45 deg), loss = (pi/4)^2 (tolerance 1e-4).
  auto a = axis_angle(0.0, 0, 1, 0).view({1, 4});
  auto b = axis_angle(M_PI / 2.0, 0, 1, 0).view({1, 4});
  CHECK(quat_angle_loss(a, b).item<double>() == Approx(M_PI * M_PI / 16.0).epsilon(1e-4));
  CHECK(quat_angle_loss(a, -b).item<double>() == Approx(M_PI * M_PI / 16.0).epsilon(1e-4));
  // Mean over quaternions: one equal pair and one 90 degree pair give half (1e-4).
  CHECK(quat_angle_loss(torch::cat({a, a}), torch::cat({a, b})).item<double>() ==
        Approx(M_PI * M_PI / 32.0).epsilon(1e-4));

  // Gradient finite where the quaternions agree (|dot| = 1) and where they differ.
  auto pred = torch::cat({q, b}).clone().requires_grad_(true);
  quat_angle_loss(pred, torch::cat({q, a})).backward();
  REQUIRE(pred.grad().defined());
  CHECK(torch::isfinite(pred.grad()).all().item<bool>());
  CHECK(pred.grad()[3].abs().sum().item<double>() > 0.0);
}

TEST_CASE("LSGAN losses follow real +1, fake -1, generator 0", "[losses]") {
  auto plus = torch::ones({3});
  auto minus = -torch::ones({3});
  CHECK(lsgan_critic_loss(plus, minus).item<double>() == Approx(0.0).margin(1e-7));
  CHECK(lsgan_critic_loss(minus, plus).item<double>() == Approx(8.0).epsilon(1e-6));
  CHECK(lsgan_critic_loss(torch::zeros({3}), torch::zeros({3})).item<double>() ==
        Approx(2.0).epsilon(1e-6));
  CHECK(lsgan_fake_loss(minus).item<double>() == Approx(0.0).margin(1e-7));
  CHECK(lsgan_fake_loss(torch::tensor({1.0f, 0.0f})).item<double>() == Approx(2.5).epsilon(1e-6));
  CHECK(lsgan_generator_loss(torch::zeros({3})).item<double>() == Approx(0.0).margin(1e-7));
  CHECK(lsgan_generator_loss(torch::tensor({0.5f, -0.5f})).item<double>() ==
        Approx(0.25).epsilon(1e-6));
}

TEST_CASE("R1 penalty", "[losses]") {
  auto x = torch::randn({4, 24, 6}).requires_grad_(true);
  // A constant discriminator: zero, whether or not the graph reaches the input.
  CHECK(r1_penalty((x * 0.0).sum({1, 2}) + 3.0, x).item<double>() == Approx(0.0).margin(1e-9));
  CHECK(r1_penalty(torch::full({4}, 3.0), x).item<double>() == Approx(0.0).margin(1e-9));
  CHECK(r1_penalty(torch::full({4}, 3.0).requires_grad_(true), x).item<double>() ==
        Approx(0.0).margin(1e-9));

  // A linear discriminator D(x) = sum(w o x): gradient w, penalty |w|^2 (relative 1e-5).
  auto w = torch::randn({24, 6}).requires_grad_(true);
  auto penalty = r1_penalty((x * w).sum({1, 2}), x);
  CHECK(penalty.item<double>() == Approx(w.pow(2).sum().item<double>()).epsilon(1e-5));
  // create_graph: the penalty trains the discriminator, d|w|^2/dw = 2w.
  penalty.backward();
  REQUIRE(w.grad().defined());
  CHECK(torch::allclose(w.grad(), 2.0 * w.detach(), 1e-5, 1e-5));
}

TEST_CASE("Perceptual loss", "[losses]") {
  auto a = std::vector<torch::Tensor>{torch::randn({2, 4, 8}), torch::randn({2, 6, 4})};
  CHECK(perceptual_loss(a, a).item<double>() == Approx(0.0).margin(1e-9));
  // Layer 0 differs by 1 everywhere, layer 1 by 2: mean of 1 and 4 (1e-6).
  auto b = std::vector<torch::Tensor>{a[0] + 1.0, a[1] - 2.0};
  CHECK(perceptual_loss(a, b).item<double>() == Approx(2.5).epsilon(1e-6));
}

TEST_CASE("Acceleration excess loss is zero within the limits and grows beyond", "[losses]") {
  // Two joints moving at constant speed (no acceleration) for 8 frames.
  torch::Tensor p = torch::zeros({1, 8, 2, 3});
  for (int t = 0; t < 8; ++t) p.index_put_({0, t, 0, 0}, 0.1f * t);
  const torch::Tensor limits = torch::tensor({0.05f, 0.05f});
  CHECK(difference_excess_loss(p, limits, 2).item<double>() == Approx(0.0).margin(1e-12));

  // Frame 4 of joint 1 displaced 0.1 m: |a| = 0.2 at frame 4, 0.1 at frames 3 and 5.
  // Excess ratios 3 and 1, 1: (9 + 1 + 1) over 1 * 6 * 2 entries.
  torch::Tensor spiked = p.clone();
  spiked.index_put_({0, 4, 1, 1}, 0.1f);
  CHECK(difference_excess_loss(spiked, limits, 2).item<double>() ==
        Approx(11.0 / 12.0).epsilon(1e-4));
  // A looser limit on that joint alone removes the penalty.
  CHECK(difference_excess_loss(spiked, torch::tensor({0.05f, 0.25f}), 2).item<double>() ==
        Approx(0.0).margin(1e-12));

  // The gradient pulls the displaced frame back.
  torch::Tensor x = spiked.clone().requires_grad_(true);
  difference_excess_loss(x, limits, 2).backward();
  CHECK(x.grad().index({0, 4, 1, 1}).item<double>() > 0.0);
  CHECK(x.grad().index({0, 4, 0, 1}).item<double>() == Approx(0.0).margin(1e-12));
}

TEST_CASE("Difference excess loss and limits reject bad input", "[losses]") {
  const torch::Tensor limits = torch::tensor({0.05f});
  CHECK_THROWS(difference_excess_loss(torch::zeros({1, 2, 1, 3}), limits, 2));  // too short
  CHECK_THROWS(difference_excess_loss(torch::zeros({1, 8, 1, 2}), limits, 2));  // not xyz
  CHECK_THROWS(difference_excess_loss(torch::zeros({1, 8, 2, 3}), limits, 2));  // limits of 1
  CHECK_THROWS(difference_excess_loss(torch::zeros({1, 8, 1, 3}), torch::zeros({1}), 2));
  CHECK_THROWS(difference_limits(torch::zeros({1, 8, 1, 3}), 2, 1.5));
  CHECK_THROWS(difference_limits(torch::zeros({1, 2, 1, 3}), 2, 0.5));
  CHECK_THROWS(difference_limits(torch::zeros({1, 3, 1, 3}), 3, 0.5));  // jerk needs 4 frames
  CHECK_THROWS(difference_excess_loss(torch::zeros({1, 8, 1, 3}), limits, 1));  // no order 1
  CHECK_THROWS(difference_excess_loss(torch::zeros({1, 8, 1, 3}), limits, 4));
}

TEST_CASE("Jerk excess loss: the third difference against its limits", "[losses]") {
  // Constant acceleration has no jerk.
  torch::Tensor p = torch::zeros({1, 8, 2, 3});
  for (int t = 0; t < 8; ++t) p.index_put_({0, t, 0, 0}, 0.02f * t * t);
  const torch::Tensor limits = torch::tensor({0.05f, 0.05f});
  CHECK(difference_excess_loss(p, limits, 3).item<double>() == Approx(0.0).margin(1e-10));
  // Frame 4 of joint 1 displaced 0.1 m: third differences 0.1, 0.3, 0.3, 0.1 (ratios 2, 6, 6,
  // 2 to the limit), so (1 + 25 + 25 + 1) over 5 frames * 2 joints.
  torch::Tensor spiked = p.clone();
  spiked.index_put_({0, 4, 1, 1}, 0.1f);
  CHECK(difference_excess_loss(spiked, limits, 3).item<double>() == Approx(5.2).epsilon(1e-4));
  // The limits of that motion: joint 1's largest jerk is 0.3.
  const torch::Tensor max = difference_limits(spiked, 3, 1.0);
  CHECK(max[1].item<double>() == Approx(0.3).epsilon(1e-4));
  CHECK(max[0].item<double>() == Approx(1e-5));  // no jerk: the floor
}

TEST_CASE("Acceleration limits are a per-joint quantile with a floor", "[losses]") {
  // Joint 0: accelerations 0.01 k for frames k = 1..100 (one window of 102 frames) built from
  // its second differences; joint 1 never moves.
  const int T = 102;
  torch::Tensor p = torch::zeros({1, T, 2, 3});
  double position = 0.0, velocity = 0.0;
  for (int t = 1; t < T; ++t) {
    velocity += t >= 2 ? 0.01 * (t - 1) : 0.0;
    position += velocity;
    p.index_put_({0, t, 0, 2}, static_cast<float>(position));
  }
  const torch::Tensor max = difference_limits(p, 2, 1.0);
  CHECK(max[0].item<double>() == Approx(1.0).epsilon(1e-3));
  CHECK(max[1].item<double>() == Approx(1e-5));  // the floor
  const torch::Tensor median = difference_limits(p, 2, 0.5, 1e-6);
  CHECK(median[0].item<double>() == Approx(0.5).epsilon(0.03));
  CHECK(median[1].item<double>() == Approx(1e-6));
}
