#include "core/train/eval_metrics.h"

#include <catch2/catch.hpp>

#include <random>

#include "tests/core/model/model_skeleton_fixture.h"

using namespace styleerd;

namespace {

FeatureRows gaussian_rows(int rows, int dim, float shift, uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> normal(0.0f, 1.0f);
  FeatureRows out;
  out.dim = dim;
  for (int r = 0; r < rows; ++r) {
    for (int d = 0; d < dim; ++d) out.rows.push_back(normal(rng) * (1.0f + 0.2f * d) + shift);
  }
  return out;
}

// The fixture skeleton standing still with its feet on the ground, the whole body carried
// along +X at `speed_m_s` (0: planted feet).
Clip standing_clip(float speed_m_s, int frames = 30) {
  Clip clip;
  clip.name = "standing";
  clip.skeleton = test::model_skeleton_fixture();
  clip.fps = 30;
  clip.resize(frames);
  for (int f = 0; f < frames; ++f) clip.root_translations[f] = {speed_m_s * f / 30.0f, 0.93f, 0};
  return clip;
}

}  // namespace

TEST_CASE("Frechet distance rejects unusable sets", "[eval_metrics]") {
  auto a = gaussian_rows(10, 3, 0, 1);
  CHECK_FALSE(frechet_distance(a, gaussian_rows(10, 4, 0, 2)));
  CHECK_FALSE(frechet_distance(a, gaussian_rows(1, 3, 0, 2)));
  auto bad = frechet_distance(FeatureRows{}, FeatureRows{});
  REQUIRE_FALSE(bad);
  CHECK(bad.error().find("frechet") != std::string::npos);
}

TEST_CASE("Frechet distance of identical sets is ~0 and grows with a shift", "[eval_metrics]") {
  auto a = gaussian_rows(400, 8, 0, 1);
  auto same = frechet_distance(a, a);
  REQUIRE(same);
  CHECK(*same == Approx(0.0).margin(1e-6));

  // Two samples of one distribution: small (sampling noise only, well below a unit shift).
  auto b = gaussian_rows(400, 8, 0, 2);
  auto sampled = frechet_distance(a, b);
  REQUIRE(sampled);
  CHECK(*sampled < 1.0);

  // The same set shifted by s in each of the 8 dims: exactly 8 s^2 (relative 1e-4), growing.
  double previous = 0.0;
  for (float shift : {0.5f, 1.0f, 2.0f}) {
    FeatureRows shifted = a;
    for (float& v : shifted.rows) v += shift;
    auto d = frechet_distance(a, shifted);
    REQUIRE(d);
    CHECK(*d == Approx(8.0 * shift * shift).epsilon(1e-4));
    CHECK(*d > previous);
    previous = *d;
  }
  // An independent sample shifted by 2: far above the sampling noise of the unshifted one.
  auto far = gaussian_rows(400, 8, 2.0f, 2);
  auto d_far = frechet_distance(a, far);
  REQUIRE(d_far);
  CHECK(*d_far > 20.0 * *sampled);

  // Scaling changes only the covariance term: N(0, 1) vs N(0, 4) in 1D gives (2 - 1)^2 = 1.
  FeatureRows unit = gaussian_rows(20000, 1, 0, 3);
  FeatureRows wide = unit;
  for (float& v : wide.rows) v *= 2.0f;
  auto scaled = frechet_distance(unit, wide);
  REQUIRE(scaled);
  CHECK(*scaled == Approx(1.0).epsilon(0.05));
}

TEST_CASE("Foot slide rejects clips without the model's feet", "[eval_metrics]") {
  Clip clip;
  clip.name = "nofeet";
  clip.skeleton.add_joint("Hips", kNoParent, {0, 1, 0});
  clip.resize(5);
  auto slide = foot_slide(clip);
  REQUIRE_FALSE(slide);
  CHECK(slide.error().find("nofeet") == 0);
}

TEST_CASE("Foot slide of planted and sliding feet", "[eval_metrics]") {
  auto planted = foot_slide(standing_clip(0.0f));
  REQUIRE(planted);
  CHECK(planted->contact_steps == 4 * 29);
  CHECK(planted->slide_cm_s == Approx(0.0).margin(1e-6));

  // The whole body gliding at 0.2 m/s: every foot joint in contact slides at 20 cm/s (1e-3).
  auto gliding = foot_slide(standing_clip(0.2f));
  REQUIRE(gliding);
  CHECK(gliding->slide_cm_s == Approx(20.0).epsilon(1e-3));
}

TEST_CASE("Smoothness of a clip too short to have an acceleration", "[eval_metrics]") {
  const Smoothness s = smoothness(standing_clip(1.0f, 2));
  CHECK(s.frames == 2);
  CHECK(s.spike_frames == 0);
  CHECK(s.peak_joint == -1);
  CHECK(s.peak_accel_m_s2 == 0.0);
}

TEST_CASE("Smoothness: steady and uniformly accelerating motion has no spike", "[eval_metrics]") {
  const Smoothness steady = smoothness(standing_clip(1.5f));
  CHECK(steady.frames == 30);
  CHECK(steady.spike_frames == 0);
  CHECK(steady.peak_accel_m_s2 == Approx(0.0).margin(1e-2));

  // x = a t^2 / 2 with a = 4 m/s^2: every joint accelerates at 4 m/s^2 and none spikes.
  Clip accelerating = standing_clip(0.0f);
  for (int f = 0; f < accelerating.num_frames(); ++f) {
    const float t = f / 30.0f;
    accelerating.root_translations[f].x = 0.5f * 4.0f * t * t;
  }
  const Smoothness s = smoothness(accelerating);
  CHECK(s.spike_frames == 0);
  CHECK(s.peak_accel_m_s2 == Approx(4.0).epsilon(0.02));
}

TEST_CASE("Smoothness finds a one-frame displacement and a jump", "[eval_metrics]") {
  // The body walking at 1 m/s; frame 12 alone displaced 20 cm up: one spike frame there, and
  // the peak acceleration is at that frame (0.4 m per frame^2 difference: 2 * 0.2 * 900).
  Clip glitch = standing_clip(1.0f);
  glitch.root_translations[12].y += 0.2f;
  const Smoothness g = smoothness(glitch);
  CHECK(g.spike_frames == 1);
  CHECK(g.peak_frame == 12);
  CHECK(g.peak_accel_m_s2 == Approx(2 * 0.2 * 900).epsilon(0.05));

  // From frame 20 on, the body is 30 cm further along: a jump, one spike frame.
  Clip jump = standing_clip(1.0f);
  for (int f = 20; f < jump.num_frames(); ++f) jump.root_translations[f].x += 0.3f;
  CHECK(smoothness(jump).spike_frames == 1);

  // The same jump with a looser ratio than the motion's: no spike. 0.3 m + 1/30 m in one step
  // is 10 m/s, against 1 m/s either side.
  CHECK(smoothness(jump, {.ratio = 20.0, .min_speed_m_s = 0.5}).spike_frames == 0);
}

TEST_CASE("Smoothness ignores the jitter of a joint at rest", "[eval_metrics]") {
  // Standing still, with 5 mm offsets on single frames: far more than 3 times the neighbours'
  // zero speed, but 15 cm/s is below the 0.5 m/s floor.
  Clip jitter = standing_clip(0.0f);
  for (int f = 3; f < jitter.num_frames(); f += 6) jitter.root_translations[f].z += 0.005f;
  CHECK(smoothness(jitter).spike_frames == 0);
  // With the floor lowered the same frames count.
  CHECK(smoothness(jitter, {.ratio = 3.0, .min_speed_m_s = 0.01}).spike_frames == 5);
}
