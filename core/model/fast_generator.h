// FastGenerator: the Style-ERD generator (networks.h) in plain C++ for inference, without
// per-operation framework overhead. Weights are laid out once (transposed, so every layer is a
// run of contiguous multiply-adds the compiler vectorizes); the per-frame calls write into
// caller-owned buffers and allocate nothing.
//
// Computes exactly what networks.h defines (encoder, LSTM branches with torch's gate order
// i, f, g, o and both biases, decoder with the rotation statistics), matching LibTorch within
// float rounding (the tests ask 1e-4). Torch-free: model_weights.h fills FastWeights from a
// model file. The weights are shared and read-only (a StylizerModel holds them); a
// FastGenerator holds only its labels' bias and scratch, so every stream has its own.
#pragma once

#include <span>
#include <vector>

#include "core/model/generator_backend.h"

namespace styleerd {

// y = W x + b with W stored transposed: w[i * out + o].
struct DenseWeights {
  int in = 0, out = 0;
  std::vector<float> w;  // in * out
  std::vector<float> b;  // out
};

// One LSTM layer: gates = W_ih x + W_hh h + b_ih + b_hh, stored as one transposed matrix over
// [x, h]: w[i * 4H + g], i < in + H; gates ordered i, f, g, o (torch).
struct LstmWeights {
  int in = 0, hidden = 0;
  std::vector<float> w;  // (in + hidden) * 4 hidden
  std::vector<float> b;  // 4 hidden
};

struct BranchWeights {
  std::vector<LstmWeights> layers;
  int num_initial_states = 0;
  // Learned initial states [num_initial_states][layers][hidden]; empty = zeros.
  std::vector<float> h0, c0;
};

struct FastWeights {
  int frame_dim = 0, num_styles = 0, num_contents = 0, num_joints = 0, latent = 0;
  DenseWeights encoder1, encoder2;  // encoder1 input: [x_norm, style one-hot, content one-hot]
  BranchWeights neutral;
  std::vector<BranchWeights> styles;  // per residual branch (GeneratorShape order)
  DenseWeights decoder1, decoder2, decoder3, decoder4;  // decoder1 input: [z', weights]
  std::vector<float> rotation_mean, rotation_std;       // 4J, the rotations' statistics
};

class FastGenerator final : public GeneratorBackend {
 public:
  // `weights` must outlive the generator.
  explicit FastGenerator(const FastWeights& weights);

  const FastWeights& weights() const { return w_; }
  int num_branches() const { return static_cast<int>(w_.styles.size()); }

  // The encoder's label one-hot columns are folded into its bias: set_labels once, then
  // encode per frame.
  void set_labels(int style, int content) override;
  void encode(const float* x_norm, float* z) override;
  void init_state(int branch, int initial_state_index, BranchState& state) const override;
  void branch_step(int branch, const float* z, BranchState& state, float* out) override;
  void decode(const float* z_prime, const float* style_weights, float* rotations,
              float* velocities_norm) override;

 private:
  const FastWeights& w_;
  std::vector<float> encoder_bias_;  // encoder1 bias plus the label columns
  // Scratch, sized at construction.
  std::vector<float> hidden_a_, hidden_b_, gates_, input_;
};

}  // namespace styleerd
