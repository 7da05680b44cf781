// GeneratorBackend: the per-frame operations of the Style-ERD generator (networks.h) that the
// stylizer runs: encoder, one recurrent branch step, decoder. The stylizer is written once
// against this interface; FastGenerator (fast_generator.h, plain C++) is the runtime's, and
// a LibTorch implementation (torch_generator.h, in the offline library) is the oracle that
// tests it and the `--torch` backend of the LibTorch tools. Torch-free.
#pragma once

#include <vector>

namespace styleerd {

// LSTM state of one branch: layers * hidden floats each, layer-major.
struct BranchState {
  std::vector<float> h, c;
};

class GeneratorBackend {
 public:
  virtual ~GeneratorBackend() = default;

  // Encoder input labels (indices into the vocabularies), until the next call.
  virtual void set_labels(int style, int content) = 0;
  // x_norm frame_dim floats -> z latent floats.
  virtual void encode(const float* x_norm, float* z) = 0;
  // branch -1 is the neutral branch (initial state per content), 0.. the residual style
  // branches (one initial state). Sizes `state`: allocates on first use only.
  virtual void init_state(int branch, int initial_state_index, BranchState& state) const = 0;
  // One frame through a branch: updates the state, writes hidden floats to out.
  virtual void branch_step(int branch, const float* z, BranchState& state, float* out) = 0;
  // z' (latent) and style weights (num_styles) -> rotations (4J, unit length per joint) and
  // normalized velocities (3J).
  virtual void decode(const float* z_prime, const float* style_weights, float* rotations,
                      float* velocities_norm) = 0;
};

}  // namespace styleerd
