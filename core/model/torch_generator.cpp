#include "core/model/torch_generator.h"

#include <torch/torch.h>

#include "core/model/networks.h"
#include "core/model/torch_util.h"

namespace styleerd {

namespace {

class TorchGenerator final : public GeneratorBackend {
 public:
  explicit TorchGenerator(StyleErd generator) : g_(std::move(generator)) {
    const GeneratorShape& s = g_->shape();
    style_onehot_ = torch::zeros({1, s.num_styles});
    content_onehot_ = torch::zeros({1, s.num_contents});
  }

  void set_labels(int style, int content) override {
    style_onehot_.zero_();
    content_onehot_.zero_();
    style_onehot_[0][style] = 1.0f;
    content_onehot_[0][content] = 1.0f;
  }

  void encode(const float* x_norm, float* z) override {
    torch::NoGradGuard no_grad;
    const GeneratorShape& s = g_->shape();
    const torch::Tensor x =
        torch::from_blob(const_cast<float*>(x_norm), {1, 1, s.frame_dim}, torch::kFloat32);
    const torch::Tensor out = g_->encoder(x, style_onehot_, content_onehot_).contiguous();
    std::copy_n(out.data_ptr<float>(), s.config.latent_dim, z);
  }

  void init_state(int branch, int index, BranchState& state) const override {
    torch::NoGradGuard no_grad;
    RecurrentBranch b = branch_module(branch);
    const LstmState s = b->initial_state(torch::tensor({int64_t{index}}));
    state.h = to_vector(s.h);
    state.c = to_vector(s.c);
  }

  void branch_step(int branch, const float* z, BranchState& state, float* out) override {
    torch::NoGradGuard no_grad;
    RecurrentBranch b = branch_module(branch);
    const int64_t layers = b->num_layers(), hidden = b->hidden_dim();
    LstmState in{torch::from_blob(state.h.data(), {layers, 1, hidden}, torch::kFloat32).clone(),
                 torch::from_blob(state.c.data(), {layers, 1, hidden}, torch::kFloat32).clone()};
    const torch::Tensor zt = torch::from_blob(
        const_cast<float*>(z), {1, 1, g_->shape().config.latent_dim}, torch::kFloat32);
    BranchOutput o = b(zt, in);
    state.h = to_vector(o.state.h);
    state.c = to_vector(o.state.c);
    const torch::Tensor y = o.output.contiguous();
    std::copy_n(y.data_ptr<float>(), hidden, out);
  }

  void decode(const float* z_prime, const float* style_weights, float* rotations,
              float* velocities_norm) override {
    torch::NoGradGuard no_grad;
    const GeneratorShape& s = g_->shape();
    const torch::Tensor zt =
        torch::from_blob(const_cast<float*>(z_prime), {1, 1, s.config.latent_dim}, torch::kFloat32);
    const torch::Tensor w =
        torch::from_blob(const_cast<float*>(style_weights), {1, s.num_styles}, torch::kFloat32);
    DecoderOutput d = g_->decoder(zt, w);
    const torch::Tensor rot = d.rotations.contiguous();
    const torch::Tensor vel = d.velocities_norm.contiguous();
    std::copy_n(rot.data_ptr<float>(), 4 * s.num_joints, rotations);
    std::copy_n(vel.data_ptr<float>(), 3 * s.num_joints, velocities_norm);
  }

 private:
  RecurrentBranch branch_module(int branch) const {
    return branch < 0 ? g_->neutral_branch : g_->style_branch(branch);
  }
  static std::vector<float> to_vector(const torch::Tensor& t) {
    const torch::Tensor c = t.detach().to(torch::kFloat32).contiguous();
    return std::vector<float>(c.data_ptr<float>(), c.data_ptr<float>() + c.numel());
  }

  StyleErd g_;
  torch::Tensor style_onehot_, content_onehot_;
};

}  // namespace

Result<std::unique_ptr<GeneratorBackend>> make_torch_generator(const StylizerModel& model) {
  StyleErd generator{nullptr};
  Status built = guard_torch(model.name(), [&] { generator = StyleErd(model.file()); });
  if (!built) return Error{built.error()};
  Status loaded = load_generator_weights(generator, model.file().weights, model.name());
  if (!loaded) return Error{loaded.error()};
  generator->eval();
  return std::unique_ptr<GeneratorBackend>(new TorchGenerator(std::move(generator)));
}

}  // namespace styleerd
