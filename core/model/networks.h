// The Style-ERD generator (paper section 3.1, supplementary A): encoder, recurrent module with
// a neutral branch and one residual branch per non-neutral style, decoder, and forward
// kinematics in torch.
//
// INTERNAL header: it includes LibTorch, so only .cpp files in core/model, core/train and
// their tests include it. Everything else sees the model through model_file.h and the
// stylizer.
//
// Tensor conventions (B batch, T frames, J joints, F = FeatureLayout::frame_dim(),
// nS styles, nC contents; every tensor float32, batch first):
// - x_norm [B, T, F]: frame features normalized with the model's Normalizer.
// - style_onehot [B, nS], content_onehot [B, nC]: labels of the input.
// - style_weights [B, nS]: the target style as weights over the whole style vocabulary,
//   neutral included, summing to 1: plain transfer e_S, intensity alpha e_A + (1 - alpha)
//   e_neutral, mixing alpha e_A + (1 - alpha) e_B. The recurrent module adds branch s with
//   weight style_weights[:, s] for every non-neutral s (the neutral entry only conditions the
//   decoder); the decoder is conditioned on the whole vector.
// - LSTM states (h, c) are [layers, B, hidden], as torch::nn::LSTM takes them.
#pragma once

#include "core/model/offline_only.h"

#include <torch/torch.h>

#include <string>
#include <vector>

#include "core/model/model_file.h"
#include "core/motion/result.h"
#include "core/motion/skeleton.h"

namespace styleerd {

// Sizes of the generator. NetworkConfig (torch-free, in model_file.h) holds the
// hyper-parameters; the vocabularies give the label counts.
struct GeneratorShape {
  int frame_dim = 214;  // encoder input, F
  int num_joints = 21;
  int num_styles = 7;
  int num_contents = 10;
  int neutral_style = 5;  // index into the style vocabulary
  NetworkConfig config;

  int output_dim() const { return 7 * num_joints; }  // rotations 4J + velocities 3J
  // Index of style s among the residual branches (-1 for the neutral style).
  int branch_of_style(int s) const {
    return s == neutral_style ? -1 : (s < neutral_style ? s : s - 1);
  }
  int style_of_branch(int b) const { return b < neutral_style ? b : b + 1; }
  int num_branches() const { return num_styles - 1; }
};

// E: 2-layer MLP (64, latent) with ReLU between, conditioned on the input style and content.
class EncoderImpl : public torch::nn::Module {
 public:
  explicit EncoderImpl(const GeneratorShape& shape);
  // x_norm [B, T, F], style_onehot [B, nS], content_onehot [B, nC] -> z [B, T, latent].
  torch::Tensor forward(const torch::Tensor& x_norm, const torch::Tensor& style_onehot,
                        const torch::Tensor& content_onehot);

 private:
  torch::nn::Linear fc1_{nullptr}, fc2_{nullptr};
};
TORCH_MODULE(Encoder);

struct LstmState {
  torch::Tensor h;  // [layers, B, hidden]
  torch::Tensor c;  // [layers, B, hidden]
};

struct BranchOutput {
  torch::Tensor output;  // [B, T, hidden]
  LstmState state;       // after the last frame
};

// One recurrent branch: a stack of LSTM layers with a table of learned initial states (one
// per content label for the neutral branch, one for a style branch). With learned initial
// states off the table is absent and initial states are zeros.
class RecurrentBranchImpl : public torch::nn::Module {
 public:
  RecurrentBranchImpl(int input_dim, int hidden_dim, int num_layers, int num_initial_states,
                      bool learned_initial_states);
  // Initial state for each sample: row `index[b]` of the table ([B] int64, values in
  // [0, num_initial_states)); zeros when learned initial states are off.
  LstmState initial_state(const torch::Tensor& index) const;
  // z [B, T, input] from `state` -> outputs and the state after the last frame.
  BranchOutput forward(const torch::Tensor& z, const LstmState& state);

  int num_layers() const { return num_layers_; }
  int hidden_dim() const { return hidden_dim_; }
  bool learned_initial_states() const { return h0_.defined(); }

 private:
  int hidden_dim_, num_layers_, num_initial_states_;
  torch::nn::LSTM lstm_{nullptr};
  torch::Tensor h0_, c0_;  // [num_initial_states, layers, hidden] when learned
};
TORCH_MODULE(RecurrentBranch);

// D: 4-layer MLP (58, 86, 128, 7J) with ReLU between, conditioned on the style weights. The
// rotation outputs are in normalized units: they are denormalized with the training
// statistics of the rotations (buffers) and then normalized to unit length per joint, so an
// untrained decoder starts near the mean pose instead of at random quaternions.
struct DecoderOutput {
  torch::Tensor rotations;        // [B, T, J, 4] unit quaternions (w, x, y, z), raw
  torch::Tensor velocities_norm;  // [B, T, 3J] normalized like the features' velocities
};

class DecoderImpl : public torch::nn::Module {
 public:
  // rotation_mean, rotation_std: [J, 4], the Normalizer's statistics of the rotations.
  DecoderImpl(const GeneratorShape& shape, const torch::Tensor& rotation_mean,
              const torch::Tensor& rotation_std);
  // z [B, T, latent], style_weights [B, nS].
  DecoderOutput forward(const torch::Tensor& z, const torch::Tensor& style_weights);

 private:
  int num_joints_;
  torch::Tensor rotation_mean_, rotation_std_;  // buffers [J, 4]
  torch::nn::Linear fc1_{nullptr}, fc2_{nullptr}, fc3_{nullptr}, fc4_{nullptr};
};
TORCH_MODULE(Decoder);

// Differentiable forward kinematics of the model skeleton with the root at the origin: the
// root's rotation (already relative to the heading frame in the features) is applied, so the
// positions are the features' positions (root-relative, heading frame, metres).
class ForwardKinematicsImpl : public torch::nn::Module {
 public:
  explicit ForwardKinematicsImpl(const Skeleton& skeleton);
  // rotations [..., J, 4] unit quaternions (w, x, y, z) -> positions [..., J, 3] metres.
  torch::Tensor forward(const torch::Tensor& rotations);

 private:
  std::vector<int> parents_;
  torch::Tensor offsets_;  // buffer [J, 3]
};
TORCH_MODULE(ForwardKinematics);

// Rotation matrices [..., 3, 3] of unit quaternions [..., 4] (w, x, y, z).
torch::Tensor quaternion_to_matrix(const torch::Tensor& q);

struct GeneratorOutput {
  torch::Tensor rotations;        // [B, T, J, 4] unit quaternions
  torch::Tensor positions_m;      // [B, T, J, 3] root-relative, heading frame, metres
  torch::Tensor velocities_norm;  // [B, T, 3J] normalized
};

// The whole Style-ERD generator. Its pieces are public so the stylizer can run them one at a
// time (encoder once, each branch once, then weighted sums and decoder per slider change).
class StyleErdImpl : public torch::nn::Module {
 public:
  // Builds an untrained generator for the vocabularies, skeleton, normalization statistics
  // and sizes of a model file (its weights are not read; see load_generator_weights).
  explicit StyleErdImpl(const ModelFile& file);

  const GeneratorShape& shape() const { return shape_; }

  // z' = r_0(z) + sum_s w_s r_s(z), branches with zero weight in the whole batch skipped.
  // Starts every branch from its initial state (content for r_0).
  torch::Tensor recurrent(const torch::Tensor& z, const torch::Tensor& content_index,
                          const torch::Tensor& style_weights);
  // Decoder plus forward kinematics.
  GeneratorOutput decode(const torch::Tensor& z_prime, const torch::Tensor& style_weights);

  // Full pass: encoder, recurrent module from the learned initial states, decoder.
  // content_index [B] int64 is argmax of content_onehot.
  GeneratorOutput forward(const torch::Tensor& x_norm, const torch::Tensor& style_onehot,
                          const torch::Tensor& content_onehot, const torch::Tensor& style_weights);

  Encoder encoder{nullptr};
  RecurrentBranch neutral_branch{nullptr};
  torch::nn::ModuleList style_branches{nullptr};  // RecurrentBranch per GeneratorShape branch
  Decoder decoder{nullptr};
  ForwardKinematics kinematics{nullptr};

  RecurrentBranch style_branch(int branch) const {
    return RecurrentBranch(style_branches->ptr<RecurrentBranchImpl>(branch));
  }

 private:
  GeneratorShape shape_;
};
TORCH_MODULE(StyleErd);

// Shape of the generator described by a model file's metadata.
GeneratorShape generator_shape(const ModelFile& file);

// The generator's parameters as bytes, for ModelFile::weights: uint32 count, then per
// parameter its name, rank, sizes and float32 values. (Buffers come from the metadata.)
std::string save_generator_weights(StyleErd& generator);
// Loads bytes from save_generator_weights into a generator of the same shape. Every
// parameter must be present with the same shape; otherwise an Error naming `context` and
// the parameter.
Status load_generator_weights(StyleErd& generator, const std::string& bytes,
                              const std::string& context);

struct LoadedModel {
  ModelFile file;
  StyleErd generator{nullptr};  // in eval() mode
};
// Reads a model file and builds its generator.
Result<LoadedModel> load_model(const std::string& path);
// Stores the generator's weights into file.weights and writes the file.
Status save_model(ModelFile file, StyleErd& generator, const std::string& path);

}  // namespace styleerd
