#include "core/model/networks.h"

#include <catch2/catch.hpp>

#include "core/model/features.h"
#include "core/motion/forward_kinematics.h"
#include "tests/core/model/model_skeleton_fixture.h"
#include "tests/core/model/network_fixture.h"

namespace styleerd {
namespace {

constexpr float kTolerance = 1e-5f;

torch::Tensor random_unit_quaternions(std::vector<int64_t> shape) {
  torch::Tensor q = torch::randn(shape);
  return q / q.norm(2, -1, true);
}

// A batch of inputs for the fixture's vocabularies (3 styles, 2 contents).
struct Inputs {
  torch::Tensor x, style_onehot, content_onehot;
};

Inputs random_inputs(const ModelFile& file, int batch, int frames) {
  Inputs in;
  in.x = torch::randn({batch, frames, file.layout.frame_dim()});
  in.style_onehot = torch::one_hot(torch::arange(batch) % 3, 3).to(torch::kFloat32);
  in.content_onehot = torch::one_hot(torch::arange(batch) % 2, 2).to(torch::kFloat32);
  return in;
}

TEST_CASE("ForwardKinematics rejects rotations of the wrong shape") {
  ForwardKinematics fk(test::model_skeleton_fixture());
  CHECK_THROWS_AS(fk(torch::randn({2, 5, 4})), c10::Error);  // 5 joints, not 21
  CHECK_THROWS_AS(fk(torch::randn({2, 21, 3})), c10::Error);
}

TEST_CASE("RecurrentBranch rejects initial-state labels out of range") {
  RecurrentBranch branch(8, 8, 2, 3, true);
  CHECK_THROWS_AS(branch->initial_state(torch::tensor({0, 3}, torch::kInt64)), c10::Error);
  CHECK_THROWS_AS(branch->initial_state(torch::tensor({-1}, torch::kInt64)), c10::Error);
}

TEST_CASE("StyleErd refuses inconsistent metadata") {
  ModelFile file = test::model_file_fixture();
  file.neutral_style = "calm";
  CHECK_THROWS_AS(StyleErd(file), c10::Error);
}

TEST_CASE("Torch forward kinematics equals core forward kinematics") {
  torch::manual_seed(3);
  const Skeleton skeleton = test::model_skeleton_fixture();
  const int J = skeleton.num_joints();
  const torch::Tensor q = random_unit_quaternions({4, J, 4});
  ForwardKinematics fk(skeleton);
  const torch::Tensor positions = fk(q);
  REQUIRE(positions.sizes() == torch::IntArrayRef({4, J, 3}));

  Clip clip;
  clip.skeleton = skeleton;
  clip.resize(4);
  for (int f = 0; f < 4; ++f) {
    clip.root_translations[f] = glm::vec3(0);
    for (int j = 0; j < J; ++j) {
      clip.rotations(f)[j] = glm::quat(q[f][j][0].item<float>(), q[f][j][1].item<float>(),
                                       q[f][j][2].item<float>(), q[f][j][3].item<float>());
    }
  }
  const std::vector<glm::vec3> expected = world_positions_all_frames(clip);
  for (int f = 0; f < 4; ++f) {
    for (int j = 0; j < J; ++j) {
      for (int k = 0; k < 3; ++k) {
        CHECK(positions[f][j][k].item<float>() ==
              Approx(expected[f * J + j][k]).margin(kTolerance));
      }
    }
  }
}

TEST_CASE("Torch forward kinematics of feature rotations gives the feature positions") {
  const Clip clip = test::walking_fixture(30);
  Result<ClipFeatures> features = extract_features(clip);
  REQUIRE(features.ok());
  const FeatureLayout& layout = features->layout;
  const int J = layout.num_joints;
  const torch::Tensor frames =
      torch::from_blob(features->frames.data(), {features->num_frames, layout.frame_dim()}).clone();
  const torch::Tensor rotations = frames.slice(1, 0, 4 * J).reshape({-1, J, 4});
  const torch::Tensor positions = frames.slice(1, 4 * J, 7 * J).reshape({-1, J, 3});
  ForwardKinematics fk(clip.skeleton);
  CHECK((fk(rotations) - positions).abs().max().item<float>() < 1e-4f);
}

TEST_CASE("Learned initial states are selected by label") {
  torch::manual_seed(4);
  RecurrentBranch branch(8, 6, 2, 3, true);
  {
    torch::NoGradGuard no_grad;
    for (auto& p : branch->named_parameters()) {
      if (p.key() == "h0" || p.key() == "c0") p.value().copy_(torch::randn(p.value().sizes()));
    }
  }
  const torch::Tensor h0 = branch->named_parameters()["h0"];
  const torch::Tensor c0 = branch->named_parameters()["c0"];
  const LstmState state = branch->initial_state(torch::tensor({2, 0, 2}, torch::kInt64));
  REQUIRE(state.h.sizes() == torch::IntArrayRef({2, 3, 6}));
  CHECK(torch::equal(state.h.select(1, 0), h0[2]));
  CHECK(torch::equal(state.h.select(1, 1), h0[0]));
  CHECK(torch::equal(state.c.select(1, 2), c0[2]));
  CHECK_FALSE(torch::equal(state.h.select(1, 0), state.h.select(1, 1)));

  // The chosen state changes the output; zeros when learned states are off.
  const torch::Tensor z = torch::randn({1, 5, 8});
  const torch::Tensor a = branch(z, branch->initial_state(torch::tensor({0}))).output;
  const torch::Tensor b = branch(z, branch->initial_state(torch::tensor({1}))).output;
  CHECK((a - b).abs().max().item<float>() > 1e-4f);

  RecurrentBranch plain(8, 6, 2, 3, false);
  CHECK_FALSE(plain->learned_initial_states());
  CHECK(plain->initial_state(torch::tensor({1, 2})).h.abs().sum().item<float>() == 0.0f);
  CHECK(plain->named_parameters().find("h0") == nullptr);
}

TEST_CASE("StyleErd shapes and unit quaternions") {
  torch::manual_seed(5);
  const ModelFile file = test::model_file_fixture();
  StyleErd net(file);
  const Inputs in = random_inputs(file, 3, 7);
  const GeneratorOutput out = net(in.x, in.style_onehot, in.content_onehot, in.style_onehot);
  const int J = file.layout.num_joints;
  CHECK(out.rotations.sizes() == torch::IntArrayRef({3, 7, J, 4}));
  CHECK(out.positions_m.sizes() == torch::IntArrayRef({3, 7, J, 3}));
  CHECK(out.velocities_norm.sizes() == torch::IntArrayRef({3, 7, 3 * J}));
  CHECK((out.rotations.norm(2, -1) - 1).abs().max().item<float>() < kTolerance);
  CHECK(net->shape().num_branches() == 2);
  CHECK(net->shape().branch_of_style(1) == -1);
  CHECK(net->shape().style_of_branch(1) == 2);
}

TEST_CASE("One alpha/mix weighting equals the explicit sum of branches") {
  torch::manual_seed(6);
  const ModelFile file = test::model_file_fixture();
  StyleErd net(file);
  net->eval();
  torch::NoGradGuard no_grad;
  const Inputs in = random_inputs(file, 2, 6);
  const torch::Tensor content = in.content_onehot.argmax(1);
  const torch::Tensor z = net->encoder(in.x, in.style_onehot, in.content_onehot);

  // 0.3 angry + 0.5 proud + 0.2 neutral (mixing two styles at intensity 0.8).
  const torch::Tensor w = torch::tensor({0.3f, 0.2f, 0.5f}).repeat({2, 1});
  const torch::Tensor mixed = net->recurrent(z, content, w);

  const torch::Tensor zeros = torch::zeros({2}, torch::kInt64);
  RecurrentBranch angry = net->style_branch(0), proud = net->style_branch(1);
  const torch::Tensor explicit_sum =
      net->neutral_branch(z, net->neutral_branch->initial_state(content)).output +
      0.3 * angry(z, angry->initial_state(zeros)).output +
      0.5 * proud(z, proud->initial_state(zeros)).output;
  CHECK((mixed - explicit_sum).abs().max().item<float>() < kTolerance);

  // Neutral target: the neutral branch alone.
  const torch::Tensor neutral_w = torch::tensor({0.0f, 1.0f, 0.0f}).repeat({2, 1});
  const torch::Tensor neutral = net->recurrent(z, content, neutral_w);
  CHECK((neutral - net->neutral_branch(z, net->neutral_branch->initial_state(content)).output)
            .abs()
            .max()
            .item<float>() < kTolerance);

  // The full pass is encoder -> recurrent -> decode.
  const GeneratorOutput full = net(in.x, in.style_onehot, in.content_onehot, w);
  const GeneratorOutput parts = net->decode(mixed, w);
  CHECK((full.rotations - parts.rotations).abs().max().item<float>() < kTolerance);
  CHECK((full.velocities_norm - parts.velocities_norm).abs().max().item<float>() < kTolerance);
}

}  // namespace
}  // namespace styleerd
