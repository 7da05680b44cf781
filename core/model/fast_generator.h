// FastGenerator: the Style-ERD generator (networks.h) in plain C++ for inference, without
// per-operation framework overhead. Weights are laid out once (transposed, so every layer is a
// run of contiguous multiply-adds the compiler vectorizes); the per-frame calls write into
// caller-owned buffers and allocate nothing.
//
// Computes exactly what networks.h defines (encoder, LSTM branches with torch's gate order
// i, f, g, o and both biases, decoder with the rotation statistics), matching LibTorch within
// float rounding (the tests ask 1e-4). Torch-free: the stylizer fills FastWeights from the
// LibTorch parameters.
#pragma once

#include <span>
#include <vector>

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

// LSTM state of one branch: layers * hidden floats each.
struct BranchState {
  std::vector<float> h, c;
};

class FastGenerator {
 public:
  FastGenerator() = default;
  explicit FastGenerator(FastWeights weights);

  const FastWeights& weights() const { return w_; }
  int num_branches() const { return static_cast<int>(w_.styles.size()); }

  // Encoder for one frame with the labels' one-hot columns folded into the bias:
  // set_labels once, then encode per frame. x_norm frame_dim floats, z latent floats.
  void set_labels(int style, int content);
  void encode(const float* x_norm, float* z);

  // branch -1 is the neutral branch. init_state sizes `state` (allocates once).
  void init_state(int branch, int initial_state_index, BranchState& state) const;
  // One frame through a branch: updates the state, writes hidden floats to out.
  void branch_step(int branch, const float* z, BranchState& state, float* out);

  // Decoder for one frame: z' (latent) and the style weights (num_styles) -> rotations
  // (4J, unit length per joint) and normalized velocities (3J).
  void decode(const float* z_prime, const float* style_weights, float* rotations,
              float* velocities_norm);

 private:
  FastWeights w_;
  std::vector<float> encoder_bias_;  // encoder1 bias plus the label columns
  // Scratch, sized at construction.
  std::vector<float> hidden_a_, hidden_b_, gates_, input_;
};

}  // namespace styleerd
