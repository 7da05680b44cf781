#include "core/model/stylizer.h"

#include <torch/torch.h>
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>

#include "core/model/networks.h"
#include "core/motion/forward_kinematics.h"
#include "core/motion/resample.h"
#include "tests/core/model/model_skeleton_fixture.h"
#include "tests/core/motion/humanoid_fixtures.h"
#include "tests/test_paths.h"

using namespace styleerd;

namespace {

// A model file with random weights (torch's default initialization, learned initial states
// drawn too) on the fixture skeleton, statistics from the fixture walk. Written once per run.
std::string tiny_model_path() {
  static const std::string path = [] {
    const auto dir = test::temp_dir("stylizer-model");
    ModelFile file;
    file.styles = {"elderly", "normal", "proud"};
    file.contents = {"walk", "wave"};
    file.neutral_style = "normal";
    file.skeleton = test::model_skeleton_fixture();
    file.layout.num_joints = file.skeleton.num_joints();
    file.fps = 30.0;
    Result<ClipFeatures> f = extract_features(test::walking_fixture(90));
    REQUIRE(f.ok());
    file.normalizer = Normalizer::fit(f->frames, file.layout.frame_dim());
    file.notes = "random weights for stylizer tests";
    torch::manual_seed(7);
    StyleErd generator(file);
    {
      torch::NoGradGuard no_grad;
      for (auto& p : generator->named_parameters(true)) {
        const std::string& key = p.key();
        if (key.size() >= 2 &&
            (key.substr(key.size() - 2) == "h0" || key.substr(key.size() - 2) == "c0")) {
          p.value().uniform_(-0.5, 0.5);
        }
      }
    }
    const std::string out = (dir / "tiny.model").string();
    REQUIRE(save_model(file, generator, out).ok());
    return out;
  }();
  return path;
}

std::unique_ptr<Stylizer> load_tiny() {
  Result<std::unique_ptr<Stylizer>> s = Stylizer::load(tiny_model_path());
  REQUIRE(s.ok());
  return std::move(s).value();
}

float max_abs_diff(std::span<const float> a, std::span<const float> b) {
  REQUIRE(a.size() == b.size());
  float worst = 0;
  for (size_t i = 0; i < a.size(); ++i) worst = std::max(worst, std::abs(a[i] - b[i]));
  return worst;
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

std::vector<float> run_online(Stylizer& s, std::span<const float> raw, int input_style, int content,
                              const StyleCurve& curve) {
  const int F = s.layout().frame_dim();
  const int T = static_cast<int>(raw.size()) / F;
  REQUIRE(s.reset(input_style, content).ok());
  std::vector<float> out(raw.size());
  for (int f = 0; f < T; ++f) {
    REQUIRE(s.step(raw.subspan(f * F, F), curve.at(f / s.fps()), std::span(out).subspan(f * F, F))
                .ok());
  }
  return out;
}

}  // namespace

TEST_CASE("Stylizer::load reports missing and broken model files") {
  Result<std::unique_ptr<Stylizer>> missing = Stylizer::load("/nonexistent/none.model");
  REQUIRE_FALSE(missing.ok());
  CHECK_THAT(missing.error(), Catch::Contains("none.model"));

  const auto dir = test::temp_dir("stylizer-broken");
  const std::string path = (dir / "broken.model").string();
  std::ofstream(path) << "STYLEERD but not really";
  Result<std::unique_ptr<Stylizer>> broken = Stylizer::load(path);
  REQUIRE_FALSE(broken.ok());
  CHECK_THAT(broken.error(), Catch::Contains("broken.model"));
}

TEST_CASE("Stylizer rejects calls out of order, bad sizes, labels and skeletons") {
  std::unique_ptr<Stylizer> s = load_tiny();
  const int F = s->layout().frame_dim();
  std::vector<float> frame(F, 0.0f), out(F, 0.0f);
  CHECK_THAT(s->step(frame, {}, out).error(), Catch::Contains("reset"));
  CHECK_FALSE(s->reset(5, 0).ok());
  CHECK_FALSE(s->reset(0, -1).ok());
  REQUIRE(s->reset(1, 0).ok());
  std::vector<float> short_frame(F - 1, 0.0f);
  CHECK_FALSE(s->step(short_frame, {}, out).ok());
  StyleControl bad;
  bad.style_a = 3;
  CHECK_FALSE(s->step(frame, bad, out).ok());
  bad.style_a = 0;
  bad.alpha = std::nanf("");
  CHECK_FALSE(s->step(frame, bad, out).ok());

  CHECK_THAT(s->stylize(StyleControl{}).error(), Catch::Contains("prepare"));

  Skeleton torso;
  const int hips = torso.add_joint("Hips", kNoParent, {0, 1, 0});
  torso.add_joint("Head", hips, {0, 0.5f, 0});
  Clip clip = test::swinging_clip(torso, 10);
  Status st = s->prepare(clip, 1, 0);
  REQUIRE_FALSE(st.ok());
  CHECK_THAT(st.error(), Catch::Contains("not a humanoid biped"));
  CHECK_FALSE(s->prepared());

  CHECK_FALSE(s->prepare(test::swinging_clip(test::mixamo_like_skeleton(), 1), 1, 0).ok());
  CHECK_FALSE(s->prepare(test::walking_fixture(20), 1, 7).ok());
}

TEST_CASE("Alpha keyframes: parse errors name the file and line") {
  Result<std::vector<AlphaKey>> r = StyleCurve::parse_keys("0 0\n1 oops\n", "curve.txt");
  REQUIRE_FALSE(r.ok());
  CHECK_THAT(r.error(), Catch::Contains("curve.txt:2"));
  r = StyleCurve::parse_keys("0 0\n0 1\n", "curve.txt");
  REQUIRE_FALSE(r.ok());
  CHECK_THAT(r.error(), Catch::Contains("curve.txt:2") && Catch::Contains("increase"));
  r = StyleCurve::parse_keys("# nothing\n\n", "empty.txt");
  REQUIRE_FALSE(r.ok());
  CHECK_THAT(r.error(), Catch::Contains("empty.txt"));
  CHECK_FALSE(StyleCurve::load_keys("/nonexistent/curve.txt").ok());
}

TEST_CASE("Style weights and alpha curves") {
  StyleControl c;
  c.style_a = 0;
  c.alpha = 0.8f;
  c.style_b = 2;
  c.mix = 0.3f;
  const std::vector<float> w = c.weights(3, 1);
  CHECK(w[0] == Approx(0.56f).margin(1e-6));
  CHECK(w[1] == Approx(0.2f).margin(1e-6));
  CHECK(w[2] == Approx(0.24f).margin(1e-6));

  Result<std::vector<AlphaKey>> keys =
      StyleCurve::parse_keys("# t alpha\n0.5 0.0\n1.5 1.0  # ramp\n2.0 0.25\n", "k");
  REQUIRE(keys.ok());
  StyleCurve curve;
  curve.keys = *keys;
  CHECK(curve.alpha_at(0.0) == Approx(0.0f));
  CHECK(curve.alpha_at(1.0) == Approx(0.5f));
  CHECK(curve.alpha_at(1.75) == Approx(0.625f));
  CHECK(curve.alpha_at(9.0) == Approx(0.25f));
}

TEST_CASE("Online, whole-clip and the training graph agree (LibTorch within 1e-5)") {
  std::unique_ptr<Stylizer> s = load_tiny();
  s->set_backend(Backend::kTorch);
  REQUIRE(s->prepare(test::walking_fixture(40), 1, 0).ok());
  const std::vector<float> raw(s->prepared_features().begin(), s->prepared_features().end());
  StyleCurve curve;
  curve.control = {0, 0.7f, 2, 0.4f};
  curve.keys = {{0.0, 0.7f}};
  std::vector<float> whole(raw.size());
  REQUIRE(s->stylize_features(curve, whole).ok());
  const std::vector<float> graph =
      training_graph(tiny_model_path(), raw, 1, 0, curve.control.weights(3, 1));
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
  curve.control = {2, 1.0f, 0, 0.5f};
  curve.keys = {{0.0, 0.0f}, {0.8, 1.2f}, {1.2, 0.3f}};  // alpha changes within the clip

  s->set_backend(Backend::kTorch);
  REQUIRE(s->prepare(input, 0, 1).ok());
  const std::vector<float> raw(s->prepared_features().begin(), s->prepared_features().end());
  std::vector<float> torch_whole(raw.size());
  REQUIRE(s->stylize_features(curve, torch_whole).ok());
  const std::vector<float> torch_online = run_online(*s, raw, 0, 1, curve);
  CHECK(max_diff_network_part(torch_online, torch_whole, s->layout()) < 1e-5f);

  s->set_backend(Backend::kFast);
  REQUIRE(s->prepare(input, 0, 1).ok());
  std::vector<float> fast_whole(raw.size());
  REQUIRE(s->stylize_features(curve, fast_whole).ok());
  const std::vector<float> fast_online = run_online(*s, raw, 0, 1, curve);
  CHECK(max_diff_network_part(fast_whole, torch_whole, s->layout()) < 1e-4f);
  CHECK(max_diff_network_part(fast_online, fast_whole, s->layout()) < 1e-5f);
  // Not trivially equal to the input: the random network changes the motion.
  CHECK(max_diff_network_part(fast_whole, raw, s->layout()) > 1e-2f);
}

TEST_CASE("stylize returns the clip on the source skeleton, and foot lock is switchable") {
  std::unique_ptr<Stylizer> s = load_tiny();
  Clip input = test::swinging_clip(test::cmu_like_skeleton(), 50, 60.0);  // resampled to 30
  REQUIRE(s->prepare(input, 1, 0).ok());
  CHECK(s->prepared_num_frames() == 25);
  StyleControl control{0, 0.8f, -1, 0.0f};
  Result<Clip> locked = s->stylize(control);
  REQUIRE(locked.ok());
  CHECK(locked->skeleton.names == input.skeleton.names);
  CHECK(locked->num_frames() == 25);
  CHECK(locked->fps == Approx(30.0));
  CHECK(locked->validate().empty());
  const Clip locked_model = s->last_model_clip();

  s->set_options({.foot_lock = false});
  Result<Clip> free = s->stylize(control);
  REQUIRE(free.ok());
  // Undriven source joints (the finger helpers) keep the input's local rotation.
  const int finger = input.skeleton.find("LeftFingerBase");
  const Clip input30 = resample(input, 30.0);
  for (int f = 0; f < free->num_frames(); ++f) {
    CHECK(std::abs(glm::dot(free->rotations(f)[finger], input30.rotations(f)[finger])) >
          1.0f - 1e-6f);
  }
  // Foot lock changes legs only.
  const int head = s->model_skeleton().find("Head");
  const std::vector<glm::vec3> a = world_positions_all_frames(locked_model);
  const std::vector<glm::vec3> b = world_positions_all_frames(s->last_model_clip());
  const int J = s->model_skeleton().num_joints();
  float head_diff = 0;
  for (int f = 0; f < locked_model.num_frames(); ++f) {
    head_diff = std::max(head_diff, glm::length(a[f * J + head] - b[f * J + head]));
  }
  CHECK(head_diff < 1e-6f);
}

TEST_CASE("Online with active branches only equals all branches while the style stays") {
  std::unique_ptr<Stylizer> s = load_tiny();
  REQUIRE(s->prepare(test::walking_fixture(30), 1, 0).ok());
  const std::vector<float> raw(s->prepared_features().begin(), s->prepared_features().end());
  StyleCurve curve;
  curve.control = {2, 0.9f, -1, 0.0f};
  curve.keys = {{0.0, 0.9f}};
  for (Backend backend : {Backend::kFast, Backend::kTorch}) {
    s->set_backend(backend);
    s->set_options({});
    const std::vector<float> all = run_online(*s, raw, 1, 0, curve);
    s->set_options({.foot_lock = true, .online_active_branches_only = true});
    const std::vector<float> active = run_online(*s, raw, 1, 0, curve);
    CHECK(max_diff_network_part(all, active, s->layout()) < 1e-6f);
  }
}
