#include "core/model/networks.h"

#include "core/model/model_file.h"
#include "core/model/model_weights.h"
#include "core/model/torch_util.h"

namespace styleerd {

namespace {

// Broadcasts per-sample labels [B, L] over the frames of x [B, T, *] and concatenates.
torch::Tensor concat_labels(const torch::Tensor& x, const std::vector<torch::Tensor>& labels) {
  std::vector<torch::Tensor> parts = {x};
  for (const torch::Tensor& l : labels) {
    parts.push_back(l.unsqueeze(1).expand({x.size(0), x.size(1), l.size(1)}));
  }
  return torch::cat(parts, -1);
}

}  // namespace

// ---------------------------------------------------------------------------------- Encoder

EncoderImpl::EncoderImpl(const GeneratorShape& shape) {
  const int in = shape.frame_dim + shape.num_styles + shape.num_contents;
  fc1_ = register_module("fc1", torch::nn::Linear(in, shape.config.encoder_hidden));
  fc2_ = register_module("fc2",
                         torch::nn::Linear(shape.config.encoder_hidden, shape.config.latent_dim));
}

torch::Tensor EncoderImpl::forward(const torch::Tensor& x_norm, const torch::Tensor& style_onehot,
                                   const torch::Tensor& content_onehot) {
  return fc2_(torch::relu(fc1_(concat_labels(x_norm, {style_onehot, content_onehot}))));
}

// -------------------------------------------------------------------------- RecurrentBranch

RecurrentBranchImpl::RecurrentBranchImpl(int input_dim, int hidden_dim, int num_layers,
                                         int num_initial_states, bool learned_initial_states)
    : hidden_dim_(hidden_dim), num_layers_(num_layers), num_initial_states_(num_initial_states) {
  lstm_ = register_module(
      "lstm",
      torch::nn::LSTM(
          torch::nn::LSTMOptions(input_dim, hidden_dim).num_layers(num_layers).batch_first(true)));
  if (learned_initial_states) {
    h0_ = register_parameter("h0", torch::zeros({num_initial_states, num_layers, hidden_dim}));
    c0_ = register_parameter("c0", torch::zeros({num_initial_states, num_layers, hidden_dim}));
  }
}

LstmState RecurrentBranchImpl::initial_state(const torch::Tensor& index) const {
  const int64_t batch = index.size(0);
  if (!h0_.defined()) {
    const auto zeros = torch::zeros({num_layers_, batch, hidden_dim_});
    return {zeros, zeros.clone()};
  }
  TORCH_CHECK(index.numel() == 0 || (index.min().item<int64_t>() >= 0 &&
                                     index.max().item<int64_t>() < num_initial_states_),
              "initial state index out of range");
  return {h0_.index_select(0, index).transpose(0, 1).contiguous(),
          c0_.index_select(0, index).transpose(0, 1).contiguous()};
}

BranchOutput RecurrentBranchImpl::forward(const torch::Tensor& z, const LstmState& state) {
  auto [output, hc] = lstm_->forward(z, std::make_tuple(state.h, state.c));
  return {output, {std::get<0>(hc), std::get<1>(hc)}};
}

// ---------------------------------------------------------------------------------- Decoder

DecoderImpl::DecoderImpl(const GeneratorShape& shape, const torch::Tensor& rotation_mean,
                         const torch::Tensor& rotation_std)
    : num_joints_(shape.num_joints) {
  const std::vector<int>& hidden = shape.config.decoder_hidden;
  TORCH_CHECK(hidden.size() == 3, "the decoder needs 3 hidden layer sizes");
  fc1_ = register_module("fc1",
                         torch::nn::Linear(shape.config.latent_dim + shape.num_styles, hidden[0]));
  fc2_ = register_module("fc2", torch::nn::Linear(hidden[0], hidden[1]));
  fc3_ = register_module("fc3", torch::nn::Linear(hidden[1], hidden[2]));
  fc4_ = register_module("fc4", torch::nn::Linear(hidden[2], shape.output_dim()));
  rotation_mean_ = register_buffer("rotation_mean", rotation_mean.clone());
  rotation_std_ = register_buffer("rotation_std", rotation_std.clone());
}

DecoderOutput DecoderImpl::forward(const torch::Tensor& z, const torch::Tensor& style_weights) {
  torch::Tensor h = torch::relu(fc1_(concat_labels(z, {style_weights})));
  h = torch::relu(fc2_(h));
  h = torch::relu(fc3_(h));
  const torch::Tensor out = fc4_(h);
  const int64_t rot_dim = 4 * num_joints_;
  std::vector<int64_t> rot_shape(out.sizes().begin(), out.sizes().end() - 1);
  rot_shape.push_back(num_joints_);
  rot_shape.push_back(4);
  const torch::Tensor raw =
      out.slice(-1, 0, rot_dim).reshape(rot_shape) * rotation_std_ + rotation_mean_;
  // Unit length per joint; the clamp keeps the gradient finite for a zero output.
  const torch::Tensor rotations = raw / raw.norm(2, -1, true).clamp_min(1e-6);
  return {rotations, out.slice(-1, rot_dim, out.size(-1))};
}

// ------------------------------------------------------------------------ ForwardKinematics

torch::Tensor quaternion_to_matrix(const torch::Tensor& q) {
  const torch::Tensor w = q.select(-1, 0), x = q.select(-1, 1), y = q.select(-1, 2),
                      z = q.select(-1, 3);
  // Standard unit-quaternion rotation matrix (e.g. Shoemake 1985, "Animating rotation with
  // quaternion curves"), rows of R.
  const torch::Tensor r00 = 1 - 2 * (y * y + z * z), r01 = 2 * (x * y - w * z),
                      r02 = 2 * (x * z + w * y);
  const torch::Tensor r10 = 2 * (x * y + w * z), r11 = 1 - 2 * (x * x + z * z),
                      r12 = 2 * (y * z - w * x);
  const torch::Tensor r20 = 2 * (x * z - w * y), r21 = 2 * (y * z + w * x),
                      r22 = 1 - 2 * (x * x + y * y);
  const torch::Tensor m = torch::stack({r00, r01, r02, r10, r11, r12, r20, r21, r22}, -1);
  std::vector<int64_t> shape(q.sizes().begin(), q.sizes().end() - 1);
  shape.push_back(3);
  shape.push_back(3);
  return m.reshape(shape);
}

ForwardKinematicsImpl::ForwardKinematicsImpl(const Skeleton& skeleton)
    : parents_(skeleton.parents) {
  torch::Tensor offsets = torch::zeros({skeleton.num_joints(), 3});
  for (int j = 0; j < skeleton.num_joints(); ++j) {
    for (int k = 0; k < 3; ++k) offsets[j][k] = skeleton.rest_offsets[j][k];
  }
  offsets_ = register_buffer("offsets", offsets);
}

torch::Tensor ForwardKinematicsImpl::forward(const torch::Tensor& rotations) {
  const int num_joints = static_cast<int>(parents_.size());
  TORCH_CHECK(rotations.dim() >= 2 && rotations.size(-2) == num_joints && rotations.size(-1) == 4,
              "forward kinematics expects [..., ", num_joints, ", 4] rotations");
  const torch::Tensor local = quaternion_to_matrix(rotations);  // [..., J, 3, 3]
  std::vector<torch::Tensor> world_rotation(num_joints), world_position(num_joints);
  for (int j = 0; j < num_joints; ++j) {
    const torch::Tensor r = local.select(-3, j);
    const int p = parents_[j];
    if (p < 0) {
      world_rotation[j] = r;
      world_position[j] = torch::zeros_like(r.select(-1, 0));
      continue;
    }
    world_rotation[j] = torch::matmul(world_rotation[p], r);
    // R_parent * offset: the offset is a row vector broadcast against R's rows.
    world_position[j] = world_position[p] + (world_rotation[p] * offsets_[j]).sum(-1);
  }
  return torch::stack(world_position, -2);
}

// --------------------------------------------------------------------------------- StyleErd

GeneratorShape generator_shape(const ModelFile& file) {
  GeneratorShape shape;
  shape.frame_dim = file.layout.frame_dim();
  shape.num_joints = file.layout.num_joints;
  shape.num_styles = static_cast<int>(file.styles.size());
  shape.num_contents = static_cast<int>(file.contents.size());
  shape.neutral_style = file.neutral_index();
  shape.config = file.network;
  return shape;
}

StyleErdImpl::StyleErdImpl(const ModelFile& file) : shape_(generator_shape(file)) {
  const std::string problem = file.validate();
  TORCH_CHECK(problem.empty(), problem);
  const NetworkConfig& config = shape_.config;
  TORCH_CHECK(config.lstm_hidden == config.latent_dim,
              "the LSTM hidden size must equal the latent size");
  const int J = shape_.num_joints;
  torch::Tensor mean = torch::zeros({J, 4}), std = torch::ones({J, 4});
  for (int j = 0; j < J; ++j) {
    for (int k = 0; k < 4; ++k) {
      mean[j][k] = file.normalizer.mean[4 * j + k];
      std[j][k] = file.normalizer.std[4 * j + k];
    }
  }
  encoder = register_module("encoder", Encoder(shape_));
  neutral_branch =
      register_module("neutral_branch",
                      RecurrentBranch(config.latent_dim, config.lstm_hidden, config.neutral_layers,
                                      shape_.num_contents, config.learned_initial_states));
  style_branches = torch::nn::ModuleList();
  for (int b = 0; b < shape_.num_branches(); ++b) {
    style_branches->push_back(RecurrentBranch(config.latent_dim, config.lstm_hidden,
                                              config.style_layers, 1,
                                              config.learned_initial_states));
  }
  register_module("style_branches", style_branches);
  decoder = register_module("decoder", Decoder(shape_, mean, std));
  kinematics = register_module("kinematics", ForwardKinematics(file.skeleton));
}

torch::Tensor StyleErdImpl::recurrent(const torch::Tensor& z, const torch::Tensor& content_index,
                                      const torch::Tensor& style_weights) {
  torch::Tensor out = neutral_branch(z, neutral_branch->initial_state(content_index)).output;
  const int64_t batch = z.size(0);
  const torch::Tensor zeros = torch::zeros({batch}, torch::kInt64);
  for (int b = 0; b < shape_.num_branches(); ++b) {
    const torch::Tensor w = style_weights.select(1, shape_.style_of_branch(b));
    if (!w.ne(0).any().item<bool>()) continue;  // nobody in the batch uses this style
    RecurrentBranch branch = style_branch(b);
    out = out + w.view({batch, 1, 1}) * branch(z, branch->initial_state(zeros)).output;
  }
  return out;
}

GeneratorOutput StyleErdImpl::decode(const torch::Tensor& z_prime,
                                     const torch::Tensor& style_weights) {
  DecoderOutput d = decoder(z_prime, style_weights);
  return {d.rotations, kinematics(d.rotations), d.velocities_norm};
}

GeneratorOutput StyleErdImpl::forward(const torch::Tensor& x_norm,
                                      const torch::Tensor& style_onehot,
                                      const torch::Tensor& content_onehot,
                                      const torch::Tensor& style_weights) {
  const torch::Tensor z = encoder(x_norm, style_onehot, content_onehot);
  return decode(recurrent(z, content_onehot.argmax(1), style_weights), style_weights);
}

// ------------------------------------------------------------------------------ weight bytes

std::string save_generator_weights(StyleErd& generator) {
  std::vector<NamedTensor> tensors;
  for (const auto& item : generator->named_parameters(true)) {
    const torch::Tensor t = item.value().detach().to(torch::kFloat32).contiguous();
    NamedTensor n;
    n.name = item.key();
    n.sizes.assign(t.sizes().begin(), t.sizes().end());
    n.values.assign(t.data_ptr<float>(), t.data_ptr<float>() + t.numel());
    tensors.push_back(std::move(n));
  }
  return serialize_weights(tensors);
}

Status load_generator_weights(StyleErd& generator, const std::string& bytes,
                              const std::string& context) {
  Result<std::vector<NamedTensor>> parsed = parse_weights(bytes, context);
  if (!parsed) return Error{parsed.error()};
  auto params = generator->named_parameters(true);
  if (parsed->size() != params.size()) {
    return Error{context + ": weights hold " + std::to_string(parsed->size()) +
                 " parameters, the network " + std::to_string(params.size())};
  }
  torch::NoGradGuard no_grad;
  for (NamedTensor& t : *parsed) {
    torch::Tensor* param = params.find(t.name);
    if (param == nullptr) return Error{context + ": unexpected parameter '" + t.name + "'"};
    if (param->sizes() != torch::IntArrayRef(t.sizes)) {
      return Error{context + ": parameter '" + t.name + "' has shape " +
                   c10::str(torch::IntArrayRef(t.sizes)) + ", the network expects " +
                   c10::str(param->sizes())};
    }
    param->copy_(torch::from_blob(t.values.data(), t.sizes, torch::kFloat32));
  }
  return Status::Ok();
}

Result<LoadedModel> load_model(const std::string& path) {
  Result<ModelFile> file = read_model_file(path);
  if (!file) return Error{file.error()};
  LoadedModel model;
  model.file = std::move(file).value();
  Status built = guard_torch(path, [&] { model.generator = StyleErd(model.file); });
  if (!built) return Error{built.error()};
  Status loaded = load_generator_weights(model.generator, model.file.weights, path);
  if (!loaded) return Error{loaded.error()};
  model.generator->eval();
  return model;
}

Status save_model(ModelFile file, StyleErd& generator, const std::string& path) {
  file.weights = save_generator_weights(generator);
  return write_model_file(file, path);
}

}  // namespace styleerd
