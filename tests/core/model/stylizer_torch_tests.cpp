// The LibTorch oracle of the runtime: the training graph and the torch generator against the
// torch-free fast path, on the same model file.
#include <torch/torch.h>
#include <catch2/catch.hpp>

#include <cmath>
#include <map>

#include "core/model/model_weights.h"
#include "core/model/networks.h"
#include "core/model/stylizer.h"
#include "core/model/torch_generator.h"
#include "tests/core/model/network_fixture.h"
#include "tests/core/model/stylizer_fixture.h"
#include "tests/core/motion/humanoid_fixtures.h"

using namespace styleerd;

namespace {

using test::load_tiny;
using test::max_abs_diff;
using test::run_online;

void use_torch(Stylizer& s) {
  Result<std::unique_ptr<GeneratorBackend>> torch = make_torch_generator(s.model());
  REQUIRE(torch.ok());
  s.set_generator(std::move(torch).value());
  REQUIRE_FALSE(s.uses_fast_path());
}

// Parts of the frame vectors: rotations, positions, velocities (contacts are copies).
float max_diff_network_part(std::span<const float> a, std::span<const float> b,
                            const FeatureLayout& layout) {
  const int F = layout.frame_dim();
  float worst = 0;
  for (size_t f = 0; f * F < a.size(); ++f) {
    worst = std::max(worst, max_abs_diff(a.subspan(f * F, layout.contact_offset()),
                                         b.subspan(f * F, layout.contact_offset())));
  }
  return worst;
}

// The generator's full forward pass (the training graph) for the prepared features.
std::vector<float> training_graph(const std::string& model_path, std::span<const float> raw,
                                  int input_style, int content, const std::vector<float>& w) {
  Result<LoadedModel> model = load_model(model_path);
  REQUIRE(model.ok());
  const ModelFile& file = model->file;
  const int F = file.layout.frame_dim(), J = file.layout.num_joints;
  const int T = static_cast<int>(raw.size()) / F;
  std::vector<float> x(raw.begin(), raw.end());
  for (int f = 0; f < T; ++f) file.normalizer.normalize(std::span(x).subspan(f * F, F));
  torch::NoGradGuard no_grad;
  const torch::Tensor xt = torch::from_blob(x.data(), {1, T, F}).clone();
  torch::Tensor s = torch::zeros({1, static_cast<int64_t>(file.styles.size())});
  s[0][input_style] = 1;
  torch::Tensor c = torch::zeros({1, static_cast<int64_t>(file.contents.size())});
  c[0][content] = 1;
  const torch::Tensor wt = torch::tensor(w).view({1, -1});
  GeneratorOutput out = model->generator->forward(xt, s, c, wt);
  const torch::Tensor rot = out.rotations.contiguous();
  const torch::Tensor pos = out.positions_m.contiguous();
  const torch::Tensor vel = out.velocities_norm.contiguous();
  std::vector<float> frames(static_cast<size_t>(T) * F, 0.0f);
  const FeatureLayout& L = file.layout;
  for (int f = 0; f < T; ++f) {
    float* row = &frames[static_cast<size_t>(f) * F];
    for (int k = 0; k < 4 * J; ++k) row[k] = rot.data_ptr<float>()[f * 4 * J + k];
    for (int k = 0; k < 3 * J; ++k)
      row[L.position_offset() + k] = pos.data_ptr<float>()[f * 3 * J + k];
    for (int k = 0; k < 3 * J; ++k) {
      const int d = L.velocity_offset() + k;
      row[d] =
          vel.data_ptr<float>()[f * 3 * J + k] * file.normalizer.std[d] + file.normalizer.mean[d];
    }
  }
  return frames;
}

}  // namespace

TEST_CASE("The torch generator registers exactly the parameters the weight reader expects") {
  for (bool learned : {true, false}) {
    const ModelFile file = test::model_file_fixture(learned);
    StyleErd net(file);
    std::map<std::string, std::vector<int64_t>> registered;
    for (const auto& p : net->named_parameters(true)) {
      registered[p.key()] =
          std::vector<int64_t>(p.value().sizes().begin(), p.value().sizes().end());
    }
    std::map<std::string, std::vector<int64_t>> expected;
    for (const NamedTensor& t : generator_parameter_shapes(file)) expected[t.name] = t.sizes;
    CHECK(registered == expected);
  }
}

TEST_CASE("Weights saved from torch load into torch and into the fast layout unchanged") {
  torch::manual_seed(9);
  ModelFile file = test::model_file_fixture();
  StyleErd net(file);
  const auto dir = test::temp_dir("model-torch-roundtrip");
  const std::string path = (dir / "m.model").string();
  REQUIRE(save_model(file, net, path).ok());
  Result<LoadedModel> loaded = load_model(path);
  REQUIRE(loaded.ok());
  net->eval();
  torch::NoGradGuard no_grad;
  const torch::Tensor x = torch::randn({2, 9, file.layout.frame_dim()});
  const torch::Tensor s = torch::one_hot(torch::tensor({0, 1}), 3).to(torch::kFloat32);
  const torch::Tensor c = torch::one_hot(torch::tensor({1, 0}), 2).to(torch::kFloat32);
  const torch::Tensor w = torch::tensor({{0.0f, 0.4f, 0.6f}, {1.0f, 0.0f, 0.0f}});
  const GeneratorOutput a = net(x, s, c, w);
  const GeneratorOutput b = loaded->generator(x, s, c, w);
  CHECK(torch::equal(a.rotations, b.rotations));
  CHECK(torch::equal(a.positions_m, b.positions_m));
  CHECK(torch::equal(a.velocities_norm, b.velocities_norm));

  // A weight file for another network is refused by torch too, naming the file.
  ModelFile other = file;
  other.network.style_layers = 2;
  StyleErd different(other);
  Status mismatch = load_generator_weights(net, save_generator_weights(different), "mm.model");
  REQUIRE_FALSE(mismatch.ok());
  CHECK_THAT(mismatch.error(), Catch::Contains("mm.model"));
}

TEST_CASE("Online, whole-clip and the training graph agree (LibTorch within 1e-5)") {
  std::unique_ptr<Stylizer> s = load_tiny();
  use_torch(*s);
  // The network's own output: the training graph has no input residual.
  s->set_options({.input_residual = InputResidual::kOff});
  REQUIRE(s->prepare(test::walking_fixture(40), 1, 0).ok());
  const std::vector<float> raw(s->prepared_features().begin(), s->prepared_features().end());
  const StyleCurve curve = StyleCurve::constant({0, 0.7f, 2, 0.4f});
  std::vector<float> whole(raw.size());
  REQUIRE(s->stylize_features(curve, whole).ok());
  const std::vector<float> graph = training_graph(test::tiny_model_path(), raw, 1, 0,
                                                  curve.at(0.0).weights(3, 1, s->neutral_style()));
  CHECK(max_diff_network_part(whole, graph, s->layout()) < 1e-5f);
  const std::vector<float> online = run_online(*s, raw, 1, 0, curve);
  CHECK(max_diff_network_part(online, graph, s->layout()) < 1e-5f);
  // Contacts are the input's.
  const FeatureLayout& L = s->layout();
  CHECK(whole[L.contact_offset() + 2] == raw[L.contact_offset() + 2]);
}

TEST_CASE("The fast path matches LibTorch within 1e-4, and its online and whole-clip within 1e-5") {
  std::unique_ptr<Stylizer> s = load_tiny();
  const Clip input = test::swinging_clip(test::mixamo_like_skeleton(), 45);
  StyleCurve curve;
  curve.target = {2, 0, 0.5f};
  curve.keys = {{0.0, 0.0f}, {0.8, 1.2f}, {1.2, 0.3f}};  // alpha changes within the clip

  use_torch(*s);
  REQUIRE(s->prepare(input, 0, 1).ok());
  const std::vector<float> raw(s->prepared_features().begin(), s->prepared_features().end());
  std::vector<float> torch_whole(raw.size());
  REQUIRE(s->stylize_features(curve, torch_whole).ok());
  const std::vector<float> torch_online = run_online(*s, raw, 0, 1, curve);
  CHECK(max_diff_network_part(torch_online, torch_whole, s->layout()) < 1e-5f);

  s->set_generator(nullptr);
  REQUIRE(s->uses_fast_path());
  REQUIRE(s->prepare(input, 0, 1).ok());
  std::vector<float> fast_whole(raw.size());
  REQUIRE(s->stylize_features(curve, fast_whole).ok());
  const std::vector<float> fast_online = run_online(*s, raw, 0, 1, curve);
  CHECK(max_diff_network_part(fast_whole, torch_whole, s->layout()) < 1e-4f);
  CHECK(max_diff_network_part(fast_online, fast_whole, s->layout()) < 1e-5f);
  // Not trivially equal to the input: the random network changes the motion.
  CHECK(max_diff_network_part(fast_whole, raw, s->layout()) > 1e-2f);
}

TEST_CASE("LibTorch online with active branches only equals all branches while the style stays") {
  std::unique_ptr<Stylizer> s = load_tiny();
  REQUIRE(s->prepare(test::walking_fixture(30), 1, 0).ok());
  const std::vector<float> raw(s->prepared_features().begin(), s->prepared_features().end());
  const StyleCurve curve = StyleCurve::constant({2, 0.9f, -1, 0.0f});
  use_torch(*s);
  const std::vector<float> all = run_online(*s, raw, 1, 0, curve);
  s->set_options({.foot_lock = true, .online_active_branches_only = true});
  const std::vector<float> active = run_online(*s, raw, 1, 0, curve);
  CHECK(max_diff_network_part(all, active, s->layout()) < 1e-6f);
}
