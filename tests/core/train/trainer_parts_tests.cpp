#include "core/train/trainer_parts.h"

#include <catch2/catch.hpp>

#include <torch/torch.h>

using namespace styleerd;
using namespace styleerd::train_parts;

namespace {

// Seven styles with the neutral one at `neutral`; nothing else of the tensors is read.
Tensors seven_styles(int neutral) {
  Tensors t;
  t.nS = 7;
  t.neutral = neutral;
  return t;
}

}  // namespace

TEST_CASE("Transfer targets: neutral inputs to a styled target, styled inputs to neutral") {
  for (int neutral : {0, 3, 6}) {
    INFO("neutral style " << neutral);
    const Tensors t = seven_styles(neutral);
    const torch::Tensor style = torch::arange(7, torch::kInt64).repeat({400});
    torch::manual_seed(5);
    const torch::Tensor target = transfer_targets(t, style);
    const auto s = style.accessor<int64_t, 1>();
    const auto g = target.accessor<int64_t, 1>();
    std::vector<int> drawn(7, 0);
    for (int64_t i = 0; i < style.size(0); ++i) {
      if (s[i] == neutral) {
        CHECK(g[i] != neutral);
        CHECK(g[i] >= 0);
        CHECK(g[i] < 7);
        ++drawn[static_cast<size_t>(g[i])];
      } else {
        CHECK(g[i] == neutral);
      }
    }
    // Every styled target is drawn for the 400 neutral inputs (about 67 each).
    for (int k = 0; k < 7; ++k) {
      if (k != neutral) CHECK(drawn[static_cast<size_t>(k)] > 30);
    }
    // A share of 0 draws exactly what the plain call draws.
    torch::manual_seed(5);
    CHECK(torch::equal(transfer_targets(t, style, 0.0), target));
  }
}

TEST_CASE("Transfer targets: a share of styled inputs goes to another styled target") {
  for (int neutral : {0, 3, 6}) {
    INFO("neutral style " << neutral);
    const Tensors t = seven_styles(neutral);
    const torch::Tensor style = torch::arange(7, torch::kInt64).repeat({600});
    for (double share : {1.0, 0.5}) {
      INFO("share " << share);
      torch::manual_seed(11);
      const torch::Tensor target = transfer_targets(t, style, share);
      const auto s = style.accessor<int64_t, 1>();
      const auto g = target.accessor<int64_t, 1>();
      int styled = 0, to_neutral = 0;
      std::vector<std::vector<int>> pairs(7, std::vector<int>(7, 0));
      for (int64_t i = 0; i < style.size(0); ++i) {
        CHECK(g[i] >= 0);
        CHECK(g[i] < 7);
        if (s[i] == neutral) {
          CHECK(g[i] != neutral);
          continue;
        }
        ++styled;
        CHECK(g[i] != s[i]);  // never the input's own style
        if (g[i] == neutral) {
          ++to_neutral;
        } else {
          ++pairs[static_cast<size_t>(s[i])][static_cast<size_t>(g[i])];
        }
      }
      const double kept_neutral = static_cast<double>(to_neutral) / styled;
      CHECK(kept_neutral == Approx(1.0 - share).margin(0.05));
      // Every other styled target is drawn from every styled input.
      for (int a = 0; a < 7; ++a) {
        for (int b = 0; b < 7; ++b) {
          if (a == neutral || b == neutral || a == b) continue;
          CHECK(pairs[static_cast<size_t>(a)][static_cast<size_t>(b)] > 0);
        }
      }
    }
  }
}

TEST_CASE("Epoch order: a permutation, or each style drawn as often as another") {
  // 900 windows of style 0, 100 of style 1, none of style 2.
  Tensors t;
  t.nS = 3;
  t.window_style =
      torch::cat({torch::zeros({900}, torch::kInt64), torch::ones({100}, torch::kInt64)});
  torch::manual_seed(7);
  const torch::Tensor plain = epoch_window_order(t, false);
  REQUIRE(plain.size(0) == 1000);
  CHECK(torch::equal(std::get<0>(plain.sort()), torch::arange(1000, torch::kInt64)));
  torch::manual_seed(7);
  const torch::Tensor balanced = epoch_window_order(t, true);
  REQUIRE(balanced.size(0) == 1000);
  const torch::Tensor styles = t.window_style.index_select(0, balanced);
  const int64_t second = styles.sum().item<int64_t>();
  INFO("windows of the smaller style drawn: " << second);
  CHECK(second > 430);
  CHECK(second < 570);
  CHECK(balanced.min().item<int64_t>() >= 0);
  CHECK(balanced.max().item<int64_t>() < 1000);
  // The same seed draws the same order.
  torch::manual_seed(7);
  CHECK(torch::equal(epoch_window_order(t, true), balanced));
}
