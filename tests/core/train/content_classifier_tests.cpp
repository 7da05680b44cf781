#include "core/train/content_classifier.h"

#include <catch2/catch.hpp>

#include <cmath>

using namespace styleerd;

namespace {

ContentClassifierOptions small_options(int contents) {
  ContentClassifierOptions options;
  options.input_dim = 10 * 2;  // 2 joints
  options.num_contents = contents;
  options.channels = {16, 16, 16};
  return options;
}

}  // namespace

TEST_CASE("Content classifier rejects inputs of the wrong shape", "[content_classifier]") {
  torch::manual_seed(1);
  ContentClassifier c(small_options(3));
  CHECK_THROWS_WITH(c->forward(torch::zeros({2, 24, 19})), Catch::Contains("[B, T, 20]"));
  CHECK_THROWS(c->forward(torch::zeros({24, 20})));
  CHECK_THROWS_WITH(c->forward(torch::zeros({2, 3, 20})), Catch::Contains("too few"));
  CHECK_THROWS(ContentClassifier(small_options(0)));
}

TEST_CASE("Content classifier output shapes for several batch sizes", "[content_classifier]") {
  torch::manual_seed(2);
  ContentClassifier c(small_options(3));
  for (int64_t b : {1, 2, 16}) {
    auto out = c->forward(torch::randn({b, 24, 20}));
    CHECK(out.logits.sizes() == torch::IntArrayRef{b, 3});
    REQUIRE(out.features.size() == 3);
    CHECK(out.features[0].sizes() == torch::IntArrayRef{b, 16, 24});
    CHECK(out.features[1].sizes() == torch::IntArrayRef{b, 16, 12});
    CHECK(out.features[2].sizes() == torch::IntArrayRef{b, 16, 6});
  }
}

TEST_CASE("Content classifier features are instance-normalized", "[content_classifier]") {
  // InstanceNorm removes a per-channel offset and scale of the input's first-layer response,
  // so scaling and shifting every input channel by the same amount changes nothing (1e-3).
  torch::manual_seed(3);
  ContentClassifier c(small_options(3));
  c->eval();
  auto x = torch::randn({2, 24, 20});
  auto a = c->forward(x).logits;
  auto b = c->forward(3.0 * x).logits;
  CHECK(torch::allclose(a, b, 1e-3, 1e-3));
}

TEST_CASE("Without InstanceNorm the classifier sees held poses and widths",
          "[content_classifier]") {
  // A wider swing (the input scaled) is invisible with InstanceNorm (as above); without it,
  // that and a held offset on one input channel (an arm kept raised) change the output.
  torch::manual_seed(5);
  ContentClassifierOptions options = small_options(3);
  ContentClassifier normed(options);
  options.instance_norm = false;
  ContentClassifier plain(options);
  normed->eval();
  plain->eval();
  auto x = torch::randn({2, 24, 20});
  auto held = x.clone();
  held.select(2, 4) += 2.0;  // every frame of one channel shifted
  CHECK(torch::allclose(normed->forward(x).logits, normed->forward(3.0 * x).logits, 1e-3, 1e-3));
  CHECK_FALSE(torch::allclose(plain->forward(x).logits, plain->forward(held).logits, 1e-3, 1e-3));
  CHECK_FALSE(
      torch::allclose(plain->forward(x).logits, plain->forward(3.0 * x).logits, 1e-3, 1e-3));
  // Same shapes as the normalized network, and the same frame limit.
  CHECK(plain->forward(x).features[2].sizes() == normed->forward(x).features[2].sizes());
  CHECK_THROWS_WITH(plain->forward(torch::zeros({2, 3, 20})), Catch::Contains("too few"));
}

TEST_CASE("Content classifier reaches 100% on a tiny separable set", "[content_classifier]") {
  // Three contents told apart by their rhythm: 1, 3 or 6 cycles per window, random phase and
  // amplitude per channel, small noise.
  torch::manual_seed(4);
  const int per_class = 12;
  const int frames = 24;
  std::vector<torch::Tensor> xs;
  std::vector<int64_t> labels;
  const double cycles[] = {1.0, 3.0, 6.0};
  auto t = torch::arange(frames, torch::kFloat).view({1, frames, 1});
  for (int k = 0; k < 3; ++k) {
    for (int i = 0; i < per_class; ++i) {
      auto phase = torch::rand({1, 1, 20}) * 2.0 * M_PI;
      auto amplitude = 0.5 + torch::rand({1, 1, 20});
      xs.push_back(amplitude * torch::sin(t * (2.0 * M_PI * cycles[k] / frames) + phase) +
                   0.05 * torch::randn({1, frames, 20}));
      labels.push_back(k);
    }
  }
  auto x = torch::cat(xs, 0);
  auto y = torch::tensor(labels, torch::kLong);

  ContentClassifier c(small_options(3));
  torch::optim::Adam optimizer(c->parameters(), torch::optim::AdamOptions(3e-3));
  for (int step = 0; step < 150; ++step) {
    optimizer.zero_grad();
    auto loss = torch::nn::functional::cross_entropy(c->forward(x).logits, y);
    loss.backward();
    optimizer.step();
  }
  c->eval();
  torch::NoGradGuard no_grad;
  auto predicted = c->forward(x).logits.argmax(1);
  CHECK(predicted.eq(y).sum().item<int64_t>() == 3 * per_class);
}
