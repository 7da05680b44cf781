// What the stylizer's tests share, on the fast path and on LibTorch alike: the tiny model
// (network_fixture.h) loaded, the largest difference of two frame sequences, and a clip run
// frame by frame through the online stream. Torch-free.
#pragma once

#include <algorithm>
#include <cmath>
#include <memory>
#include <span>
#include <vector>

#include <catch2/catch.hpp>

#include "core/model/stylizer.h"
#include "tests/core/model/network_fixture.h"

namespace styleerd::test {

inline std::unique_ptr<Stylizer> load_tiny() {
  Result<std::unique_ptr<Stylizer>> s = Stylizer::load(tiny_model_path());
  REQUIRE(s.ok());
  return std::move(s).value();
}

inline float max_abs_diff(std::span<const float> a, std::span<const float> b) {
  REQUIRE(a.size() == b.size());
  float worst = 0;
  for (size_t i = 0; i < a.size(); ++i) worst = std::max(worst, std::abs(a[i] - b[i]));
  return worst;
}

// The raw frame vectors `raw` through reset and step, alpha and styles from `curve`.
inline std::vector<float> run_online(Stylizer& s, std::span<const float> raw, int input_style,
                                     int content, const StyleCurve& curve) {
  const int F = s.layout().frame_dim();
  const int T = static_cast<int>(raw.size()) / F;
  REQUIRE(s.reset(input_style, content).ok());
  std::vector<float> out(raw.size());
  for (int f = 0; f < T; ++f) {
    REQUIRE(s.step(raw.subspan(f * F, F), curve.at(f / s.fps()), std::span(out).subspan(f * F, F))
                .ok());
  }
  return out;
}

}  // namespace styleerd::test
