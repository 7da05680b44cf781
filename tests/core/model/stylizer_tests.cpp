#include "core/model/stylizer.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <fstream>

#include "core/motion/forward_kinematics.h"
#include "core/motion/resample.h"
#include "tests/core/model/model_skeleton_fixture.h"
#include "tests/core/model/network_fixture.h"
#include "tests/core/model/stylizer_fixture.h"
#include "tests/core/motion/humanoid_fixtures.h"
#include "tests/test_paths.h"

using namespace styleerd;

namespace {

using test::load_tiny;
using test::max_abs_diff;
using test::run_online;
using test::tiny_model_path;

// Frames [first, first + count) of `curve` stylized by `s` as a piece are `expected`'s.
bool piece_matches(Stylizer& s, const StyleCurve& curve, const std::vector<float>& expected,
                   int first, int count) {
  const int F = s.layout().frame_dim();
  std::vector<float> out(static_cast<size_t>(count) * F);
  REQUIRE(s.stylize_features(curve, out, first).ok());
  return std::vector<float>(expected.begin() + static_cast<ptrdiff_t>(first) * F,
                            expected.begin() + static_cast<ptrdiff_t>(first + count) * F) == out;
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

namespace {
// Weights over four styles for an input of style 1 on a model whose neutral style is 3.
std::vector<float> weights4(int a, float alpha, int b, float mix, int input = 1, int neutral = 3) {
  return StyleControl{a, alpha, b, mix}.weights(4, input, neutral);
}
void check_weights(const std::vector<float>& w, std::vector<float> expected) {
  REQUIRE(w.size() == expected.size());
  for (size_t s = 0; s < w.size(); ++s) {
    INFO("style " << s);
    CHECK(w[s] == Approx(expected[s]).margin(1e-6));
  }
}
}  // namespace

TEST_CASE("Style weights: intensity, and two styles mixed at full strength") {
  // One style: alpha on it, the rest on the input's own style.
  check_weights(weights4(0, 0.8f, -1, 0.0f), {0.8f, 0.2f, 0.0f, 0.0f});
  check_weights(weights4(0, 0.0f, -1, 0.0f), {0.0f, 1.0f, 0.0f, 0.0f});
  // Two styles proper: each whole until the other's share passes one half.
  check_weights(weights4(0, 1.0f, 2, 0.5f), {1.0f, 0.0f, 1.0f, 0.0f});
  check_weights(weights4(0, 1.0f, 2, 0.25f), {1.0f, 0.0f, 0.5f, 0.0f});
  check_weights(weights4(0, 1.0f, 2, 0.75f), {0.5f, 0.0f, 1.0f, 0.0f});
  check_weights(weights4(0, 0.8f, 2, 0.3f), {0.8f, 0.2f, 0.48f, 0.0f});
  // The ends are the plain transfers, and the shares never fall as the mix moves toward them.
  check_weights(weights4(0, 1.0f, 2, 0.0f), {1.0f, 0.0f, 0.0f, 0.0f});
  check_weights(weights4(0, 1.0f, 2, 1.0f), {0.0f, 0.0f, 1.0f, 0.0f});
  float last_b = 0.0f;
  for (int k = 0; k <= 20; ++k) {
    const std::vector<float> w = weights4(0, 1.0f, 2, k / 20.0f);
    CHECK(w[2] >= last_b);
    CHECK(w[0] + w[2] >= 1.0f - 1e-6f);
    last_b = w[2];
  }
  // The same style twice is that style.
  check_weights(weights4(2, 1.0f, 2, 0.5f), {0.0f, 0.0f, 1.0f, 0.0f});
  // With the neutral style or the input's own, a mix is intensity: linear shares.
  check_weights(weights4(0, 0.8f, 3, 0.3f), {0.56f, 0.2f, 0.0f, 0.24f});
  check_weights(weights4(0, 1.0f, 1, 0.5f), {0.5f, 0.5f, 0.0f, 0.0f});
  check_weights(weights4(1, 1.0f, 2, 0.25f), {0.0f, 0.75f, 0.25f, 0.0f});
}

TEST_CASE("Alpha curves") {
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
  const StyleCurve curve = StyleCurve::constant({2, 0.9f, -1, 0.0f});
  const std::vector<float> all = run_online(*s, raw, 1, 0, curve);
  s->set_options({.foot_lock = true, .online_active_branches_only = true});
  const std::vector<float> active = run_online(*s, raw, 1, 0, curve);
  CHECK(max_abs_diff(all, active) < 1e-6f);
}

TEST_CASE("Streams on one shared model are independent and equal to separate loads") {
  Result<std::shared_ptr<const StylizerModel>> model = StylizerModel::load(tiny_model_path());
  REQUIRE(model.ok());
  Stylizer a(*model), b(*model);
  CHECK(&a.model() == &b.model());
  std::unique_ptr<Stylizer> alone = load_tiny();
  REQUIRE(alone->prepare(test::walking_fixture(30), 1, 0).ok());
  const std::vector<float> raw(alone->prepared_features().begin(),
                               alone->prepared_features().end());
  const int F = a.layout().frame_dim();
  const int T = static_cast<int>(raw.size()) / F;
  StyleControl to_elderly{0, 1.0f, -1, 0.0f}, to_proud{2, 0.6f, -1, 0.0f};
  // Interleaved frame by frame, two streams with different labels and targets.
  REQUIRE(a.reset(1, 0).ok());
  REQUIRE(b.reset(1, 1).ok());
  std::vector<float> out_a(raw.size()), out_b(raw.size());
  for (int f = 0; f < T; ++f) {
    const auto in = std::span(raw).subspan(static_cast<size_t>(f) * F, F);
    REQUIRE(a.step(in, to_elderly, std::span(out_a).subspan(static_cast<size_t>(f) * F, F)).ok());
    REQUIRE(b.step(in, to_proud, std::span(out_b).subspan(static_cast<size_t>(f) * F, F)).ok());
  }
  const StyleCurve elderly = StyleCurve::constant(to_elderly);
  const StyleCurve proud = StyleCurve::constant(to_proud);
  CHECK(max_abs_diff(out_a, run_online(*alone, raw, 1, 0, elderly)) == 0.0f);
  CHECK(max_abs_diff(out_b, run_online(*alone, raw, 1, 1, proud)) == 0.0f);
  CHECK(max_abs_diff(out_a, out_b) > 1e-3f);
}

TEST_CASE("Decoding a prepared clip in pieces equals decoding it whole, and release frees it") {
  std::unique_ptr<Stylizer> s = load_tiny();
  REQUIRE(s->prepare(test::walking_fixture(50), 1, 0).ok());
  const int F = s->layout().frame_dim(), T = s->prepared_num_frames();
  StyleCurve curve;
  curve.target = {0, 2, 0.3f};
  curve.keys = {{0.0, 0.2f}, {1.0, 1.0f}};  // alpha changes, so each piece needs its own times
  std::vector<float> whole(static_cast<size_t>(T) * F);
  REQUIRE(s->stylize_features(curve, whole).ok());
  std::vector<float> pieces(whole.size());
  for (int first = 0; first < T; first += 7) {
    const int count = std::min(7, T - first);
    REQUIRE(s->stylize_features(curve,
                                std::span(pieces).subspan(static_cast<size_t>(first) * F,
                                                          static_cast<size_t>(count) * F),
                                first)
                .ok());
  }
  CHECK(max_abs_diff(whole, pieces) == 0.0f);
  // Out of the clip, or not a whole number of frames.
  std::vector<float> two(2 * static_cast<size_t>(F));
  CHECK_THAT(s->stylize_features(curve, two, T - 1).error(), Catch::Contains("frames"));
  CHECK_FALSE(s->stylize_features(curve, std::span(two).subspan(1), 0).ok());
  CHECK_FALSE(s->stylize_features(curve, two).ok());  // the whole-clip form wants T frames

  const std::shared_ptr<const std::vector<float>> kept = s->shared_prepared_features();
  s->release_prepared();
  CHECK_FALSE(s->prepared());
  CHECK(s->prepared_features().empty());
  CHECK_THAT(s->stylize_features(curve, whole).error(), Catch::Contains("prepare"));
  CHECK(kept->size() == whole.size());  // a holder of the shared features keeps them
  // The stream still runs after a release.
  std::vector<float> out(static_cast<size_t>(F));
  REQUIRE(s->reset(1, 0).ok());
  CHECK(s->step(std::span(*kept).subspan(0, F), curve.at(0.0), out).ok());
}

TEST_CASE("Without the branch cache a clip stylizes to the same bits, in pieces in any order") {
  std::unique_ptr<Stylizer> cached = load_tiny();
  std::unique_ptr<Stylizer> uncached = load_tiny();
  StylizeOptions options = uncached->options();
  options.cache_branches = false;
  uncached->set_options(options);
  const auto input = std::make_shared<const Clip>(test::walking_fixture(50));
  REQUIRE(cached->prepare(*input, 1, 0).ok());
  REQUIRE(uncached->prepare(input, 1, 0).ok());
  CHECK(uncached->shared_prepared_input().get() == input.get());  // kept, not copied
  CHECK(cached->shared_prepared_input().get() != input.get());
  const int F = uncached->layout().frame_dim(), T = uncached->prepared_num_frames();
  StyleCurve curve;
  curve.target = {0, 2, 0.3f};
  curve.keys = {{0.0, 0.0f}, {0.5, 0.0f}, {1.2, 1.0f}};  // zero weights first, then a ramp
  std::vector<float> expected(static_cast<size_t>(T) * F), whole(expected.size());
  REQUIRE(cached->stylize_features(curve, expected).ok());
  // A stream with other labels is running on the uncached stylizer: the branches it runs for
  // the clip use the prepared labels and leave the stream's to it.
  REQUIRE(uncached->reset(0, 1).ok());
  REQUIRE(uncached->stylize_features(curve, whole).ok());
  CHECK(whole == expected);
  auto piece = [&](int first, int count) {
    return piece_matches(*uncached, curve, expected, first, count);
  };
  for (int first = 0; first < T; first += 7) CHECK(piece(first, std::min(7, T - first)));
  // Out of order: a later piece skips ahead, an earlier one restarts from the first frame.
  CHECK(piece(30, 5));
  CHECK(piece(10, 3));
  CHECK(piece(0, T));
  // The stream's labels were left alone: its next frame is that of a stream that never
  // shared the stylizer.
  std::unique_ptr<Stylizer> alone = load_tiny();
  REQUIRE(alone->reset(0, 1).ok());
  const std::span<const float> frame0 = uncached->prepared_features().subspan(0, F);
  std::vector<float> step_shared(static_cast<size_t>(F)), step_alone(step_shared.size());
  REQUIRE(uncached->step(frame0, curve.at(0.0), step_shared).ok());
  REQUIRE(alone->step(frame0, curve.at(0.0), step_alone).ok());
  CHECK(step_shared == step_alone);
  // The whole-clip result on the source skeleton is the cached one's too.
  Result<Clip> a = cached->stylize(curve), b = uncached->stylize(curve);
  REQUIRE(a.ok());
  REQUIRE(b.ok());
  CHECK(a->local_rotations == b->local_rotations);
  CHECK(a->root_translations == b->root_translations);
  // The checks of the cached path hold: pieces outside the clip, and after a release.
  std::vector<float> two(2 * static_cast<size_t>(F));
  CHECK_THAT(uncached->stylize_features(curve, two, T - 1).error(), Catch::Contains("frames"));
  uncached->release_prepared();
  CHECK_THAT(uncached->stylize_features(curve, whole).error(), Catch::Contains("prepare"));
  // The option is read by prepare: prepared again with the cache on, the result is the same.
  options.cache_branches = true;
  uncached->set_options(options);
  REQUIRE(uncached->prepare(input, 1, 0).ok());
  REQUIRE(uncached->stylize_features(curve, whole).ok());
  CHECK(whole == expected);
}

TEST_CASE("The model lookup: $STYLEERD_MODEL first, else the built-in default") {
  const char* saved = std::getenv("STYLEERD_MODEL");
  const std::string kept = saved ? saved : "";
  ::unsetenv("STYLEERD_MODEL");
  CHECK(model_path_from_environment().empty());
  CHECK_THAT(default_model_path(), Catch::EndsWith("assets/models/styleerd_default.model"));
  ::setenv("STYLEERD_MODEL", "", 1);
  CHECK(model_path_from_environment().empty());
  CHECK_THAT(default_model_path(), Catch::EndsWith("styleerd_default.model"));
  ::setenv("STYLEERD_MODEL", "/models/mine.model", 1);
  CHECK(model_path_from_environment() == "/models/mine.model");
  CHECK(default_model_path() == "/models/mine.model");
  if (saved) {
    ::setenv("STYLEERD_MODEL", kept.c_str(), 1);
  } else {
    ::unsetenv("STYLEERD_MODEL");
  }
}

namespace {

// The rotations of frame vectors `a` and `b`: the largest 1 - |dot| over frames and joints.
float rotation_gap(std::span<const float> a, std::span<const float> b, const FeatureLayout& L) {
  const int F = L.frame_dim(), J = L.num_joints;
  float worst = 0.0f;
  for (size_t f = 0; f < a.size() / F; ++f) {
    for (int j = 0; j < J; ++j) {
      const float* p = &a[f * F + L.rotation_offset() + 4 * j];
      const float* q = &b[f * F + L.rotation_offset() + 4 * j];
      const float dot = p[0] * q[0] + p[1] * q[1] + p[2] * q[2] + p[3] * q[3];
      worst = std::max(worst, 1.0f - std::abs(dot));
    }
  }
  return worst;
}

glm::quat rotation_of(std::span<const float> frames, const FeatureLayout& L, int f, int j) {
  const float* p = &frames[static_cast<size_t>(f) * L.frame_dim() + L.rotation_offset() + 4 * j];
  return {p[0], p[1], p[2], p[3]};
}

std::vector<float> stylized_with(Stylizer& s, InputResidual residual, const StyleCurve& curve) {
  StylizeOptions options = s.options();
  options.input_residual = residual;
  s.set_options(options);
  std::vector<float> out(s.prepared_features().size());
  REQUIRE(s.stylize_features(curve, out).ok());
  return out;
}

}  // namespace

TEST_CASE(
    "The input residual: alpha 0 is the input, fade ends in the network's, full adds the "
    "style's change to the input") {
  std::unique_ptr<Stylizer> s = load_tiny();
  const int neutral = s->neutral_style();
  const int target = neutral == 0 ? 2 : 0;
  REQUIRE(s->prepare(test::walking_fixture(40), neutral, 0).ok());
  const FeatureLayout& L = s->layout();
  const int T = s->prepared_num_frames(), J = L.num_joints;
  const std::vector<float> raw(s->prepared_features().begin(), s->prepared_features().end());
  auto at = [&](float alpha) { return StyleCurve::constant({target, alpha, -1, 0.0f}); };
  const std::vector<float> off0 = stylized_with(*s, InputResidual::kOff, at(0.0f));
  const std::vector<float> off1 = stylized_with(*s, InputResidual::kOff, at(1.0f));
  const std::vector<float> full0 = stylized_with(*s, InputResidual::kFull, at(0.0f));
  const std::vector<float> full1 = stylized_with(*s, InputResidual::kFull, at(1.0f));
  const std::vector<float> fade0 = stylized_with(*s, InputResidual::kFade, at(0.0f));
  const std::vector<float> fade1 = stylized_with(*s, InputResidual::kFade, at(1.0f));

  // The random network does not reproduce its input; with the residual, alpha 0 does, joint
  // rotations, the positions posed from them and the velocities.
  CHECK(rotation_gap(off0, raw, L) > 1e-3f);
  CHECK(rotation_gap(full0, raw, L) < 1e-6f);
  CHECK(rotation_gap(fade0, raw, L) < 1e-6f);
  auto group_gap = [&](const std::vector<float>& a, int offset, int size) {
    float worst = 0.0f;
    for (int f = 0; f < T; ++f) {
      const size_t at_f = static_cast<size_t>(f) * L.frame_dim() + offset;
      worst = std::max(worst, max_abs_diff(std::span(a).subspan(at_f, size),
                                           std::span(raw).subspan(at_f, size)));
    }
    return worst;
  };
  CHECK(group_gap(off0, L.position_offset(), 3 * J) > 1e-3f);
  CHECK(group_gap(full0, L.position_offset(), 3 * J) < 1e-4f);
  CHECK(group_gap(full0, L.velocity_offset(), 3 * J) < 1e-3f);

  // Fade at alpha 1 is the network's output to the bit.
  CHECK(fade1 == off1);
  // Full at alpha 1: the style's change (from the alpha-0 output, which for a neutral input is
  // the reconstruction) composed onto the input, per joint.
  float worst = 0.0f;
  for (int f = 0; f < T; ++f) {
    for (int j = 0; j < J; ++j) {
      const glm::quat expected =
          rotation_of(off1, L, f, j) *
          (glm::conjugate(rotation_of(off0, L, f, j)) * rotation_of(raw, L, f, j));
      const float dot = glm::dot(glm::normalize(expected), rotation_of(full1, L, f, j));
      worst = std::max(worst, 1.0f - std::abs(dot));
    }
  }
  CHECK(worst < 1e-5f);
  CHECK(rotation_gap(full1, off1, L) > 1e-3f);  // not the network's output alone

  // Fade at alpha 0.5 turns each joint half as far from the network's output as full does.
  const std::vector<float> off_half = stylized_with(*s, InputResidual::kOff, at(0.5f));
  const std::vector<float> full_half = stylized_with(*s, InputResidual::kFull, at(0.5f));
  const std::vector<float> fade_half = stylized_with(*s, InputResidual::kFade, at(0.5f));
  double fade_angle = 0.0, full_angle = 0.0;
  for (int f = 0; f < T; ++f) {
    for (int j = 0; j < J; ++j) {
      const glm::quat o = rotation_of(off_half, L, f, j);
      fade_angle += glm::angle(glm::conjugate(o) * rotation_of(fade_half, L, f, j));
      full_angle += glm::angle(glm::conjugate(o) * rotation_of(full_half, L, f, j));
    }
  }
  REQUIRE(full_angle > 0.0);
  CHECK(fade_angle / full_angle == Approx(0.5).margin(0.05));
}

TEST_CASE(
    "The input residual: online equals whole clip, with every branch or the active ones, "
    "and a styled input is its own reconstruction") {
  std::unique_ptr<Stylizer> s = load_tiny();
  const int neutral = s->neutral_style();
  const int styled = neutral == 0 ? 2 : 0;
  const int target = neutral == 1 ? 2 : 1;
  REQUIRE(s->prepare(test::walking_fixture(40), styled, 0).ok());
  const FeatureLayout& L = s->layout();
  const std::vector<float> raw(s->prepared_features().begin(), s->prepared_features().end());
  StyleCurve ramp;
  ramp.target = {target, -1, 0.0f};
  ramp.keys = {{0.0, 0.0f}, {1.0, 1.0f}};
  for (InputResidual r : {InputResidual::kFull, InputResidual::kFade}) {
    const std::vector<float> whole = stylized_with(*s, r, ramp);
    CHECK(max_abs_diff(run_online(*s, raw, styled, 0, ramp), whole) < 1e-5f);
    StylizeOptions options = s->options();
    options.online_active_branches_only = true;
    s->set_options(options);
    // At alpha 1 only the target's branch has weight; the input's own style's runs for the
    // residual.
    const StyleCurve one = StyleCurve::constant({target, 1.0f, -1, 0.0f});
    const std::vector<float> all_one = stylized_with(*s, r, one);
    CHECK(max_abs_diff(run_online(*s, raw, styled, 0, one), all_one) < 1e-5f);
    options.online_active_branches_only = false;
    s->set_options(options);
  }
  // The input's own style as the target at alpha 1: the reconstruction itself, so with the
  // residual the output is the input; without it, it is not.
  const StyleCurve own = StyleCurve::constant({styled, 1.0f, -1, 0.0f});
  CHECK(rotation_gap(stylized_with(*s, InputResidual::kFull, own), raw, L) < 1e-6f);
  CHECK(rotation_gap(stylized_with(*s, InputResidual::kOff, own), raw, L) > 1e-3f);
}

TEST_CASE("The input residual's names parse and print, and others are refused") {
  for (InputResidual r : {InputResidual::kOff, InputResidual::kFade, InputResidual::kFull}) {
    CHECK(parse_input_residual(input_residual_name(r)) == r);
  }
  CHECK_FALSE(parse_input_residual("none").has_value());
  CHECK_FALSE(parse_input_residual("").has_value());
  CHECK(StylizeOptions{}.input_residual == InputResidual::kFade);
}

TEST_CASE("The input residual's cached reconstruction belongs to the clip prepared last") {
  std::unique_ptr<Stylizer> reused = load_tiny();
  std::unique_ptr<Stylizer> fresh = load_tiny();
  const int neutral = reused->neutral_style();
  const StyleCurve half = StyleCurve::constant({neutral == 0 ? 2 : 0, 0.5f, -1, 0.0f});
  REQUIRE(reused->prepare(test::walking_fixture(40), neutral, 0).ok());
  std::vector<float> first(reused->prepared_features().size());
  REQUIRE(reused->stylize_features(half, first).ok());
  const Clip other = test::walking_fixture(40, -0.8f);
  REQUIRE(reused->prepare(other, neutral, 0).ok());
  REQUIRE(fresh->prepare(other, neutral, 0).ok());
  std::vector<float> a(reused->prepared_features().size()), b(a.size());
  REQUIRE(reused->stylize_features(half, a).ok());
  REQUIRE(fresh->stylize_features(half, b).ok());
  CHECK(a == b);
  CHECK(max_abs_diff(a, first) > 1e-3f);
}

TEST_CASE("The whole clip at alpha 0 is the prepared input: its rotations, path and heading") {
  std::unique_ptr<Stylizer> s = load_tiny();
  s->set_options({.foot_lock = false});
  const int neutral = s->neutral_style();
  REQUIRE(s->prepare(test::walking_fixture(60, 0.9f), neutral, 0).ok());
  REQUIRE(s->stylize(StyleControl{neutral == 0 ? 2 : 0, 0.0f, -1, 0.0f}).ok());
  const Clip& out = s->last_model_clip();
  const Clip& in = s->prepared_model_clip();
  REQUIRE(out.num_frames() == in.num_frames());
  const std::vector<glm::vec3> a = world_positions_all_frames(out);
  const std::vector<glm::vec3> b = world_positions_all_frames(in);
  float worst = 0.0f;
  for (size_t k = 0; k < a.size(); ++k) worst = std::max(worst, glm::length(a[k] - b[k]));
  CHECK(worst < 1e-4f);
  CHECK(out.root_translations == in.root_translations);
}

namespace {

// `stage` (the first stage's frames) with the velocities the second stage sees: the input's
// plus the change of the stage's root-relative positions against the input's.
std::vector<float> with_stage_velocities(std::vector<float> stage, std::span<const float> in,
                                         const FeatureLayout& L, double fps) {
  const int F = L.frame_dim(), J = L.num_joints;
  const int T = static_cast<int>(in.size()) / F;
  const std::vector<float> decoded = stage;
  for (int f = 0; f < T; ++f) {
    for (int k = 0; k < 3 * J; ++k) {
      const size_t at = static_cast<size_t>(f) * F;
      float v = in[at + L.velocity_offset() + k];
      if (f > 0) {
        const size_t p = at + L.position_offset() + k;
        v += static_cast<float>(((decoded[p] - in[p]) - (decoded[p - F] - in[p - F])) * fps);
      }
      stage[at + L.velocity_offset() + k] = v;
    }
  }
  return stage;
}

}  // namespace

TEST_CASE("Which transfers go through the neutral style") {
  std::unique_ptr<Stylizer> s = load_tiny();  // angry 0, normal 1 (neutral), proud 2
  REQUIRE(s->neutral_style() == 1);
  CHECK_FALSE(s->goes_via_neutral({2}));  // nothing prepared
  REQUIRE(s->prepare(test::walking_fixture(30), 0, 0).ok());
  CHECK(s->goes_via_neutral({2}));
  CHECK(s->goes_via_neutral({2, 2, 0.5f}));
  CHECK(s->goes_via_neutral({2, 0, 0.0f}));        // the input's own style at no share
  CHECK_FALSE(s->goes_via_neutral({2, 0, 0.5f}));  // mixed with the input's own: intensity
  CHECK_FALSE(s->goes_via_neutral({2, 1, 0.5f}));  // mixed with neutral
  CHECK_FALSE(s->goes_via_neutral({1}));           // to neutral: one pass
  CHECK_FALSE(s->goes_via_neutral({0}));           // to its own style
  StylizeOptions options = s->options();
  options.via_neutral = false;
  s->set_options(options);
  CHECK_FALSE(s->goes_via_neutral({2}));
  options.via_neutral = true;
  s->set_options(options);
  REQUIRE(s->prepare(test::walking_fixture(30), 1, 0).ok());
  CHECK_FALSE(s->goes_via_neutral({2}));  // a neutral input
  CHECK_FALSE(s->goes_via_neutral({0}));
}

TEST_CASE(
    "Style to style is the transfer to neutral transferred again as a neutral input, online "
    "as whole clip, and alpha 0 is still the input") {
  std::unique_ptr<Stylizer> s = load_tiny();
  const FeatureLayout& L = s->layout();
  REQUIRE(s->prepare(test::walking_fixture(40), 0, 1).ok());  // angry, content 1
  const std::vector<float> raw(s->prepared_features().begin(), s->prepared_features().end());
  const StyleCurve to_proud = StyleCurve::constant({2, 0.7f, -1, 0.0f});
  const std::vector<float> via = stylized_with(*s, InputResidual::kFade, to_proud);

  // The same by hand: the transfer to neutral at the same alpha (one pass), its velocities as
  // an input's, then a stream of a neutral input to proud.
  std::vector<float> stage(raw.size());
  REQUIRE(s->stylize_features(StyleCurve::constant({1, 0.7f, -1, 0.0f}), stage).ok());
  stage = with_stage_velocities(stage, raw, L, s->fps());
  std::unique_ptr<Stylizer> second = load_tiny();
  const std::vector<float> by_hand = run_online(*second, stage, 1, 1, to_proud);
  CHECK(max_abs_diff(via, by_hand) < 1e-5f);

  // Online, frame by frame, the same.
  CHECK(max_abs_diff(run_online(*s, raw, 0, 1, to_proud), via) < 1e-5f);
  // Outside [0, 1] the first stage is held to it and the second extrapolates: beyond 1 the
  // first stage is the transfer to neutral at alpha 1, below 0 the input itself (alpha 0).
  const StyleCurve past = StyleCurve::constant({2, 1.5f, -1, 0.0f});
  std::vector<float> full_stage(raw.size());
  REQUIRE(s->stylize_features(StyleCurve::constant({1, 1.0f, -1, 0.0f}), full_stage).ok());
  full_stage = with_stage_velocities(full_stage, raw, L, s->fps());
  CHECK(max_abs_diff(stylized_with(*s, InputResidual::kFade, past),
                     run_online(*second, full_stage, 1, 1, past)) < 1e-5f);
  CHECK(max_abs_diff(run_online(*s, raw, 0, 1, past), run_online(*second, full_stage, 1, 1, past)) <
        1e-5f);
  const StyleCurve before = StyleCurve::constant({2, -0.5f, -1, 0.0f});
  const std::vector<float> from_input = run_online(*second, raw, 1, 1, before);
  // (the first stage is the input to float rounding, which its velocities scale by the rate)
  CHECK(max_abs_diff(stylized_with(*s, InputResidual::kFade, before), from_input) < 1e-4f);
  CHECK(max_abs_diff(run_online(*s, raw, 0, 1, before), from_input) < 1e-4f);

  // Off: one pass, the input's style in the encoder, another result.
  StylizeOptions options = s->options();
  options.via_neutral = false;
  s->set_options(options);
  const std::vector<float> direct = stylized_with(*s, InputResidual::kFade, to_proud);
  CHECK(max_abs_diff(direct, via) > 1e-3f);
  CHECK(max_abs_diff(run_online(*s, raw, 0, 1, to_proud), direct) < 1e-5f);
  options.via_neutral = true;
  s->set_options(options);

  // Alpha 0: both passes give their input back.
  const std::vector<float> zero =
      stylized_with(*s, InputResidual::kFade, StyleCurve::constant({2, 0.0f, -1, 0.0f}));
  CHECK(rotation_gap(zero, raw, L) < 1e-6f);
  // Targets that are not style to style are one pass whatever the option.
  for (const StyleControl c : {StyleControl{1, 0.7f, -1, 0.0f}, StyleControl{0, 1.0f, -1, 0.0f},
                               StyleControl{2, 0.7f, 1, 0.5f}}) {
    const std::vector<float> on = stylized_with(*s, InputResidual::kFade, StyleCurve::constant(c));
    options.via_neutral = false;
    s->set_options(options);
    CHECK(stylized_with(*s, InputResidual::kFade, StyleCurve::constant(c)) == on);
    options.via_neutral = true;
    s->set_options(options);
  }
}

TEST_CASE(
    "Style to style through neutral: a new alpha curve, residual or clip makes the first "
    "stage again, and without the branch cache it gives the same bits in pieces in any order") {
  std::unique_ptr<Stylizer> cached = load_tiny();
  std::unique_ptr<Stylizer> uncached = load_tiny();
  StylizeOptions options = uncached->options();
  options.cache_branches = false;
  uncached->set_options(options);
  const Clip input = test::walking_fixture(50);
  REQUIRE(cached->prepare(input, 0, 0).ok());
  REQUIRE(uncached->prepare(input, 0, 0).ok());
  const int F = cached->layout().frame_dim(), T = cached->prepared_num_frames();
  StyleCurve ramp;
  ramp.target = {2, -1, 0.0f};
  ramp.keys = {{0.0, 0.2f}, {1.2, 1.0f}};
  std::vector<float> expected(static_cast<size_t>(T) * F), whole(expected.size());
  REQUIRE(cached->stylize_features(ramp, expected).ok());
  REQUIRE(uncached->stylize_features(ramp, whole).ok());
  CHECK(whole == expected);
  auto piece = [&](int first, int count) {
    return piece_matches(*uncached, ramp, expected, first, count);
  };
  REQUIRE(uncached->prepare(input, 0, 0).ok());
  for (int first = 0; first < T; first += 9) CHECK(piece(first, std::min(9, T - first)));
  CHECK(piece(30, 5));
  CHECK(piece(10, 3));
  // A piece of another target between them (one pass) leaves the first stage as it was.
  std::vector<float> other(static_cast<size_t>(4) * F);
  REQUIRE(uncached->stylize_features(StyleCurve::constant({1, 1.0f, -1, 0.0f}), other, 20).ok());
  CHECK(piece(12, 20));

  // Another alpha curve: the first stage is made again (as a fresh stylizer makes it).
  StyleCurve flat = StyleCurve::constant({2, 0.5f, -1, 0.0f});
  std::unique_ptr<Stylizer> fresh = load_tiny();
  REQUIRE(fresh->prepare(input, 0, 0).ok());
  std::vector<float> a(expected.size()), b(expected.size());
  REQUIRE(cached->stylize_features(flat, a).ok());
  REQUIRE(fresh->stylize_features(flat, b).ok());
  CHECK(a == b);
  // Another residual changes the first stage too.
  StylizeOptions full = cached->options();
  full.input_residual = InputResidual::kFull;
  cached->set_options(full);
  std::unique_ptr<Stylizer> fresh_full = load_tiny();
  fresh_full->set_options(full);
  REQUIRE(fresh_full->prepare(input, 0, 0).ok());
  REQUIRE(cached->stylize_features(flat, a).ok());
  REQUIRE(fresh_full->stylize_features(flat, b).ok());
  CHECK(a == b);
  // Another clip.
  const Clip turning = test::walking_fixture(50, -0.8f);
  REQUIRE(cached->prepare(turning, 0, 0).ok());
  std::unique_ptr<Stylizer> other_fresh = load_tiny();
  other_fresh->set_options(full);
  REQUIRE(other_fresh->prepare(turning, 0, 0).ok());
  REQUIRE(cached->stylize_features(flat, a).ok());
  REQUIRE(other_fresh->stylize_features(flat, b).ok());
  CHECK(a == b);
}

TEST_CASE("The foot lock holds the input's steps, or through neutral the first stage's") {
  std::unique_ptr<Stylizer> s = load_tiny();
  const Clip input = test::standing_then_stepping_fixture(60);
  REQUIRE(s->prepare(input, 0, 0).ok());
  const FeatureLayout& L = s->layout();
  const int F = L.frame_dim(), T = s->prepared_num_frames();
  constexpr int C = FeatureLayout::kNumContacts;
  std::vector<float> own(static_cast<size_t>(T) * C);
  for (int f = 0; f < T; ++f) {
    for (int c = 0; c < C; ++c)
      own[f * C + c] = s->prepared_features()[static_cast<size_t>(f) * F + L.contact_offset() + c];
  }
  REQUIRE(std::count(own.begin(), own.end(), 1.0f) > 0);
  REQUIRE(std::count(own.begin(), own.end(), 0.0f) > 0);
  Result<std::vector<float>> to_neutral =
      s->lock_contacts(StyleCurve::constant({1, 1.0f, -1, 0.0f}));
  REQUIRE(to_neutral.ok());
  CHECK(*to_neutral == own);
  // Through neutral: found on the first stage, contacts of 0 and 1, and at alpha 0, where the
  // first stage is the input, its steps are the input's.
  Result<std::vector<float>> via = s->lock_contacts(StyleCurve::constant({2, 1.0f, -1, 0.0f}));
  REQUIRE(via.ok());
  REQUIRE(via->size() == own.size());
  CHECK(std::all_of(via->begin(), via->end(), [](float x) { return x == 0.0f || x == 1.0f; }));
  CHECK(*via != own);  // the random network's first stage does not step as the input does
  Result<std::vector<float>> at_zero = s->lock_contacts(StyleCurve::constant({2, 0.0f, -1, 0.0f}));
  REQUIRE(at_zero.ok());
  int same = 0;
  for (size_t k = 0; k < own.size(); ++k) same += (*at_zero)[k] == own[k] ? 1 : 0;
  CHECK(same >= static_cast<int>(own.size()) * 95 / 100);
  // Before prepare: an error.
  std::unique_ptr<Stylizer> bare = load_tiny();
  CHECK_THAT(bare->lock_contacts(StyleCurve::constant({2, 1.0f, -1, 0.0f})).error(),
             Catch::Contains("prepare"));
}
