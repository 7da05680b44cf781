#include "core/train/discriminator.h"

#include <catch2/catch.hpp>

using namespace styleerd;

namespace {

DiscriminatorOptions small_options(bool attention) {
  DiscriminatorOptions options;
  options.input_dim = 6 * 3;  // 3 joints
  options.window_frames = 24;
  options.num_styles = 4;
  options.num_contents = 5;
  options.channels = {16, 24, 32};
  options.attention_hidden = 16;
  options.attention = attention;
  return options;
}

torch::Tensor one_hot(std::vector<int64_t> labels, int64_t classes) {
  return torch::one_hot(torch::tensor(labels, torch::kLong), classes).to(torch::kFloat);
}

}  // namespace

TEST_CASE("Discriminator rejects inputs of the wrong shape", "[discriminator]") {
  torch::manual_seed(1);
  for (bool attention : {true, false}) {
    FTAttDiscriminator d(small_options(attention));
    auto style = one_hot({0, 1}, 4);
    auto content = one_hot({0, 1}, 5);
    CHECK_THROWS_WITH(d->forward(torch::zeros({2, 23, 18}), style, content),
                      Catch::Contains("input must be [B, 24, 18]"));
    CHECK_THROWS(d->forward(torch::zeros({2, 24, 17}), style, content));
    CHECK_THROWS(d->forward(torch::zeros({24, 18}), style, content));
    CHECK_THROWS_WITH(d->forward(torch::zeros({2, 24, 18}), one_hot({0, 1}, 3), content),
                      Catch::Contains("style must be"));
    CHECK_THROWS_WITH(d->forward(torch::zeros({2, 24, 18}), style, one_hot({0}, 5)),
                      Catch::Contains("content must be"));
  }
  auto no_layers = small_options(true);
  no_layers.channels = {};
  CHECK_THROWS(FTAttDiscriminator(no_layers));
  auto no_styles = small_options(true);
  no_styles.num_styles = 0;
  CHECK_THROWS(FTAttDiscriminator(no_styles));
}

TEST_CASE("Discriminator output shapes for several batch sizes", "[discriminator]") {
  torch::manual_seed(2);
  for (bool attention : {true, false}) {
    FTAttDiscriminator d(small_options(attention));
    CHECK(d->feature_frames() == 6);  // 24 -> 24 -> 12 -> 6
    for (int64_t b : {1, 3, 16}) {
      auto x = torch::randn({b, 24, 18});
      auto style = one_hot(std::vector<int64_t>(b, 2), 4);
      auto content = one_hot(std::vector<int64_t>(b, 4), 5);
      auto out = d->forward_detailed(x, style, content);
      CHECK(out.score.sizes() == torch::IntArrayRef{b});
      CHECK(out.feature_map.sizes() == torch::IntArrayRef{b, 32, 6});
      if (attention) {
        CHECK(out.feature_weights.sizes() == torch::IntArrayRef{b, 32});
        CHECK(out.temporal_weights.sizes() == torch::IntArrayRef{b, 6});
        // score = sum(m o (w_f (x) w_t)), checked against an explicit double loop (1e-4).
        auto m = out.feature_map[0];
        double expected = 0.0;
        for (int c = 0; c < 32; ++c)
          for (int t = 0; t < 6; ++t)
            expected += m[c][t].item<double>() * out.feature_weights[0][c].item<double>() *
                        out.temporal_weights[0][t].item<double>();
        CHECK(out.score[0].item<double>() == Approx(expected).margin(1e-4));
      } else {
        CHECK_FALSE(out.feature_weights.defined());
      }
      CHECK(torch::isfinite(out.score).all().item<bool>());
    }
  }
}

TEST_CASE("Attention and no-attention discriminators are differentiable", "[discriminator]") {
  torch::manual_seed(3);
  for (bool attention : {true, false}) {
    FTAttDiscriminator d(small_options(attention));
    auto x = torch::randn({4, 24, 18}).requires_grad_(true);
    auto style = one_hot({0, 1, 2, 3}, 4);
    auto content = one_hot({0, 1, 2, 3}, 5);
    d->forward(x, style, content).pow(2).sum().backward();
    REQUIRE(x.grad().defined());
    CHECK(x.grad().abs().sum().item<double>() > 0.0);
    for (const auto& p : d->named_parameters()) {
      INFO("attention " << attention << " parameter " << p.key());
      REQUIRE(p.value().grad().defined());
      CHECK(torch::isfinite(p.value().grad()).all().item<bool>());
    }
  }
}

TEST_CASE("Discriminator score depends on the conditioning labels", "[discriminator]") {
  torch::manual_seed(4);
  auto x = torch::randn({1, 24, 18});
  auto content = one_hot({1}, 5);
  FTAttDiscriminator with(small_options(true));
  CHECK(with->forward(x, one_hot({0}, 4), content).item<double>() !=
        Approx(with->forward(x, one_hot({3}, 4), content).item<double>()).margin(1e-6));

  // Without attention the style selects a head; a half-half mix is the mean of two heads.
  FTAttDiscriminator without(small_options(false));
  const double s0 = without->forward(x, one_hot({0}, 4), content).item<double>();
  const double s2 = without->forward(x, one_hot({2}, 4), content).item<double>();
  auto mix = torch::tensor({{0.5f, 0.0f, 0.5f, 0.0f}});
  CHECK(without->forward(x, mix, content).item<double>() == Approx(0.5 * (s0 + s2)).margin(1e-5));
  // ...and content plays no part (the ablation has no attention to condition on it).
  CHECK(without->forward(x, one_hot({0}, 4), one_hot({4}, 5)).item<double>() ==
        Approx(s0).margin(1e-6));
}
