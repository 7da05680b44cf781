#include "core/model/fast_generator.h"

#include <algorithm>
#include <bit>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace styleerd {

namespace {

// y = b + sum_i x[i] * W[i, :]. The inner loop runs over contiguous outputs, which the
// compiler vectorizes without reassociating any sum.
void dense(const DenseWeights& d, const float* x, float* y) {
  std::copy(d.b.begin(), d.b.end(), y);
  const float* w = d.w.data();
  const int out = d.out;
  for (int i = 0; i < d.in; ++i, w += out) {
    const float xi = x[i];
    if (xi == 0.0f) continue;  // ReLU outputs and one-hots are often exactly zero
    for (int o = 0; o < out; ++o) y[o] += xi * w[o];
  }
}

void relu(float* x, int n) {
  for (int i = 0; i < n; ++i) x[i] = x[i] > 0.0f ? x[i] : 0.0f;
}

// exp(x) for |x| <= 88: x = n ln2 + r, |r| <= ln2 / 2, e^r by a degree-6 polynomial
// (Taylor; relative error below 2e-7 on that interval), times 2^n built in the exponent bits.
// Branch-free so loops over it vectorize.
inline float fast_exp(float x) {
  x = std::min(88.0f, std::max(-88.0f, x));
  constexpr float kLog2e = 1.44269504f;
  constexpr float kLn2Hi = 0.693145752f, kLn2Lo = 1.42860677e-6f;
  constexpr float kRound = 12582912.0f;  // 1.5 * 2^23: adding it rounds to an integer
  const float t = x * kLog2e + kRound;
  const float n = t - kRound;
  const float r = (x - n * kLn2Hi) - n * kLn2Lo;
  float p = 1.0f / 720.0f;
  p = p * r + 1.0f / 120.0f;
  p = p * r + 1.0f / 24.0f;
  p = p * r + 1.0f / 6.0f;
  p = p * r + 0.5f;
  p = p * r + 1.0f;
  p = p * r + 1.0f;
  const int32_t ni = std::bit_cast<int32_t>(t) - std::bit_cast<int32_t>(kRound);
  const float scale = std::bit_cast<float>((ni + 127) << 23);
  return p * scale;
}

inline float sigmoid(float x) { return 1.0f / (1.0f + fast_exp(-x)); }
inline float fast_tanh(float x) { return 2.0f / (1.0f + fast_exp(-2.0f * x)) - 1.0f; }

}  // namespace

FastGenerator::FastGenerator(FastWeights weights) : w_(std::move(weights)) {
  size_t widest = static_cast<size_t>(w_.frame_dim + w_.num_styles + w_.num_contents);
  for (const DenseWeights* d :
       {&w_.encoder1, &w_.encoder2, &w_.decoder1, &w_.decoder2, &w_.decoder3, &w_.decoder4}) {
    widest = std::max({widest, static_cast<size_t>(d->in), static_cast<size_t>(d->out)});
  }
  hidden_a_.assign(widest, 0.0f);
  hidden_b_.assign(widest, 0.0f);
  input_.assign(widest, 0.0f);
  size_t gates = 0;
  for (const LstmWeights& l : w_.neutral.layers) gates = std::max(gates, size_t(4 * l.hidden));
  for (const BranchWeights& b : w_.styles) {
    for (const LstmWeights& l : b.layers) gates = std::max(gates, size_t(4 * l.hidden));
  }
  gates_.assign(gates, 0.0f);
  encoder_bias_ = w_.encoder1.b;
}

void FastGenerator::set_labels(int style, int content) {
  const int out = w_.encoder1.out;
  encoder_bias_ = w_.encoder1.b;
  const float* ws = w_.encoder1.w.data() + static_cast<size_t>(w_.frame_dim + style) * out;
  const float* wc =
      w_.encoder1.w.data() + static_cast<size_t>(w_.frame_dim + w_.num_styles + content) * out;
  for (int o = 0; o < out; ++o) encoder_bias_[o] += ws[o] + wc[o];
}

void FastGenerator::encode(const float* x_norm, float* z) {
  const DenseWeights& e1 = w_.encoder1;
  float* h = hidden_a_.data();
  std::copy(encoder_bias_.begin(), encoder_bias_.end(), h);
  const float* w = e1.w.data();
  for (int i = 0; i < w_.frame_dim; ++i, w += e1.out) {
    const float xi = x_norm[i];
    for (int o = 0; o < e1.out; ++o) h[o] += xi * w[o];
  }
  relu(h, e1.out);
  dense(w_.encoder2, h, z);
}

void FastGenerator::init_state(int branch, int index, BranchState& state) const {
  const BranchWeights& b = branch < 0 ? w_.neutral : w_.styles[branch];
  const int layers = static_cast<int>(b.layers.size());
  const int hidden = layers > 0 ? b.layers[0].hidden : 0;
  const size_t n = static_cast<size_t>(layers) * hidden;
  state.h.resize(n);
  state.c.resize(n);
  if (b.h0.empty()) {
    std::fill(state.h.begin(), state.h.end(), 0.0f);
    std::fill(state.c.begin(), state.c.end(), 0.0f);
    return;
  }
  assert(index >= 0 && index < b.num_initial_states);
  std::copy_n(b.h0.begin() + static_cast<ptrdiff_t>(index * n), n, state.h.begin());
  std::copy_n(b.c0.begin() + static_cast<ptrdiff_t>(index * n), n, state.c.begin());
}

void FastGenerator::branch_step(int branch, const float* z, BranchState& state, float* out) {
  const BranchWeights& b = branch < 0 ? w_.neutral : w_.styles[branch];
  const float* x = z;
  float* g = gates_.data();
  for (size_t layer = 0; layer < b.layers.size(); ++layer) {
    const LstmWeights& l = b.layers[layer];
    const int H = l.hidden, G = 4 * H;
    float* h = state.h.data() + layer * H;
    float* c = state.c.data() + layer * H;
    std::copy(l.b.begin(), l.b.end(), g);
    const float* w = l.w.data();
    for (int i = 0; i < l.in; ++i, w += G) {
      const float xi = x[i];
      for (int o = 0; o < G; ++o) g[o] += xi * w[o];
    }
    for (int i = 0; i < H; ++i, w += G) {
      const float hi = h[i];
      for (int o = 0; o < G; ++o) g[o] += hi * w[o];
    }
    for (int o = 0; o < 2 * H; ++o) g[o] = sigmoid(g[o]);        // input, forget
    for (int o = 2 * H; o < 3 * H; ++o) g[o] = fast_tanh(g[o]);  // cell candidate
    for (int o = 3 * H; o < G; ++o) g[o] = sigmoid(g[o]);        // output
    for (int k = 0; k < H; ++k) {
      c[k] = g[H + k] * c[k] + g[k] * g[2 * H + k];
      h[k] = g[3 * H + k] * fast_tanh(c[k]);
    }
    x = h;
  }
  const int H = b.layers.empty() ? 0 : b.layers.back().hidden;
  std::copy_n(x, H, out);
}

void FastGenerator::decode(const float* z_prime, const float* style_weights, float* rotations,
                           float* velocities_norm) {
  float* in = input_.data();
  std::copy_n(z_prime, w_.latent, in);
  std::copy_n(style_weights, w_.num_styles, in + w_.latent);
  float* a = hidden_a_.data();
  float* b = hidden_b_.data();
  dense(w_.decoder1, in, a);
  relu(a, w_.decoder1.out);
  dense(w_.decoder2, a, b);
  relu(b, w_.decoder2.out);
  dense(w_.decoder3, b, a);
  relu(a, w_.decoder3.out);
  dense(w_.decoder4, a, b);
  const int J = w_.num_joints;
  for (int j = 0; j < J; ++j) {
    float q[4];
    float norm2 = 0.0f;
    for (int k = 0; k < 4; ++k) {
      q[k] = b[4 * j + k] * w_.rotation_std[4 * j + k] + w_.rotation_mean[4 * j + k];
      norm2 += q[k] * q[k];
    }
    const float inv = 1.0f / std::max(std::sqrt(norm2), 1e-6f);
    for (int k = 0; k < 4; ++k) rotations[4 * j + k] = q[k] * inv;
  }
  std::copy_n(b + 4 * J, 3 * J, velocities_norm);
}

}  // namespace styleerd
