#include "core/model/fast_generator.h"

#include <algorithm>
#include <bit>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace styleerd {

namespace {

// The hot loops are compiled twice, for AVX2 machines and for any x86-64, and the loader
// picks one (GCC function multi-versioning). Floating-point contraction stays off (ISO C++
// mode), so both versions give the same numbers.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define STYLEERD_MULTIVERSION __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define STYLEERD_MULTIVERSION
#endif

// y += sum_i x[i] * W[i, :] over `in` rows of `out` floats. The inner loop runs over
// contiguous outputs, which the compiler vectorizes without reassociating any sum. Zero
// inputs (ReLU outputs) add nothing and are skipped.
STYLEERD_MULTIVERSION
void accumulate(const float* w, const float* x, int in, int out, float* y) {
  for (int i = 0; i < in; ++i, w += out) {
    const float xi = x[i];
    if (xi == 0.0f) continue;
    for (int o = 0; o < out; ++o) y[o] += xi * w[o];
  }
}

// y = b + W x.
void dense(const DenseWeights& d, const float* x, float* y) {
  std::copy(d.b.begin(), d.b.end(), y);
  accumulate(d.w.data(), x, d.in, d.out, y);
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

// LSTM gates (i, f, g, o pre-activations, 4H) -> new cell and hidden state, in place.
STYLEERD_MULTIVERSION
void lstm_update(float* g, float* c, float* h, int H) {
  for (int o = 0; o < 2 * H; ++o) g[o] = sigmoid(g[o]);        // input, forget
  for (int o = 2 * H; o < 3 * H; ++o) g[o] = fast_tanh(g[o]);  // cell candidate
  for (int o = 3 * H; o < 4 * H; ++o) g[o] = sigmoid(g[o]);    // output
  for (int k = 0; k < H; ++k) {
    c[k] = g[H + k] * c[k] + g[k] * g[2 * H + k];
    h[k] = g[3 * H + k] * fast_tanh(c[k]);
  }
}

}  // namespace

FastGenerator::FastGenerator(const FastWeights& weights) : w_(weights) {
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
  accumulate(e1.w.data(), x_norm, w_.frame_dim, e1.out, h);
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
    accumulate(l.w.data(), x, l.in, G, g);
    accumulate(l.w.data() + static_cast<size_t>(l.in) * G, h, H, G, g);
    lstm_update(g, c, h, H);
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
