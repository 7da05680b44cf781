#include "core/io/keyframe_track.h"

#include <cmath>
#include <limits>

#include <catch2/catch.hpp>
#include <glm/gtc/quaternion.hpp>

namespace styleerd {
namespace {

constexpr float kTolerance = 1e-5f;

KeyframeTrack vec3_track(Interpolation interpolation, std::vector<float> times,
                         std::vector<float> values) {
  KeyframeTrack track;
  track.interpolation = interpolation;
  track.components = 3;
  track.times = std::move(times);
  track.values = std::move(values);
  return track;
}

std::vector<float> xyzw(const glm::quat& q) { return {q.x, q.y, q.z, q.w}; }

// 1 when the rotations are equal (either sign).
float same_rotation(const glm::quat& a, const glm::quat& b) { return std::abs(glm::dot(a, b)); }

}  // namespace

TEST_CASE("KeyframeTrack: invalid tracks are reported, not sampled") {
  KeyframeTrack empty = vec3_track(Interpolation::kLinear, {}, {});
  CHECK(empty.validate() == "sampler has no keys");

  KeyframeTrack short_values = vec3_track(Interpolation::kLinear, {0, 1}, {0, 0, 0});
  CHECK(short_values.validate().find("expected 6") != std::string::npos);

  // CUBICSPLINE stores in-tangent, value and out-tangent per key.
  KeyframeTrack cubic = vec3_track(Interpolation::kCubicSpline, {0, 1}, std::vector<float>(6));
  CHECK(cubic.validate().find("CUBICSPLINE") != std::string::npos);

  KeyframeTrack backwards = vec3_track(Interpolation::kLinear, {0, 1, 1}, std::vector<float>(9));
  CHECK(backwards.validate().find("not strictly increasing at key 2") != std::string::npos);

  KeyframeTrack nan_time = vec3_track(
      Interpolation::kLinear, {0, std::numeric_limits<float>::quiet_NaN()}, std::vector<float>(6));
  CHECK(nan_time.validate().find("not finite") != std::string::npos);

  KeyframeTrack inf_value = vec3_track(Interpolation::kLinear, {0, 1},
                                       {0, 0, 0, std::numeric_limits<float>::infinity(), 0, 0});
  CHECK(inf_value.validate() == "value of key 1 is not finite");

  KeyframeTrack zero_quaternion;
  zero_quaternion.components = 4;
  zero_quaternion.times = {0, 1};
  zero_quaternion.values = {0, 0, 0, 1, 0, 0, 0, 0};
  CHECK(zero_quaternion.validate().empty());
  CHECK_FALSE(zero_quaternion.align_quaternions());
}

TEST_CASE("KeyframeTrack: LINEAR and STEP translations, held outside the key range") {
  const KeyframeTrack linear =
      vec3_track(Interpolation::kLinear, {1, 2, 4}, {0, 0, 0, 2, 4, 6, 2, 0, 6});
  REQUIRE(linear.validate().empty());
  CHECK(glm::length(linear.sample_vec3(0.0) - glm::vec3(0, 0, 0)) < kTolerance);
  CHECK(glm::length(linear.sample_vec3(1.5) - glm::vec3(1, 2, 3)) < kTolerance);
  CHECK(glm::length(linear.sample_vec3(2.0) - glm::vec3(2, 4, 6)) < kTolerance);
  CHECK(glm::length(linear.sample_vec3(3.0) - glm::vec3(2, 2, 6)) < kTolerance);
  CHECK(glm::length(linear.sample_vec3(9.0) - glm::vec3(2, 0, 6)) < kTolerance);

  KeyframeTrack step = linear;
  step.interpolation = Interpolation::kStep;
  CHECK(glm::length(step.sample_vec3(1.99) - glm::vec3(0, 0, 0)) < kTolerance);
  CHECK(glm::length(step.sample_vec3(2.0) - glm::vec3(2, 4, 6)) < kTolerance);
  CHECK(glm::length(step.sample_vec3(3.9) - glm::vec3(2, 4, 6)) < kTolerance);

  const KeyframeTrack single = vec3_track(Interpolation::kLinear, {0.5f}, {7, 8, 9});
  CHECK(glm::length(single.sample_vec3(0.0) - glm::vec3(7, 8, 9)) < kTolerance);
  CHECK(glm::length(single.sample_vec3(3.0) - glm::vec3(7, 8, 9)) < kTolerance);
}

TEST_CASE("KeyframeTrack: CUBICSPLINE follows the Hermite basis with scaled tangents") {
  // Keys at 0 and 2 s with value 0 and 1 in x; out-tangent of key 0 is 1, in-tangent of key 1
  // is -1 (per second). With span 2: p(u) = (-2u^3 + 3u^2) + 2(u^3 - 2u^2 + u) - 2(u^3 - u^2).
  const KeyframeTrack cubic = vec3_track(Interpolation::kCubicSpline, {0, 2},
                                         {9, 9, 9, 0, 0, 0, 1, 0, 0,     // key 0: in, value, out
                                          -1, 0, 0, 1, 0, 0, 9, 9, 9});  // key 1
  REQUIRE(cubic.validate().empty());
  for (double t : {0.0, 0.5, 1.0, 1.5, 2.0}) {
    const double u = t / 2.0;
    const double expected =
        (-2 * u * u * u + 3 * u * u) + 2 * (u * u * u - 2 * u * u + u) - 2 * (u * u * u - u * u);
    INFO("t = " << t);
    CHECK(std::abs(cubic.sample_vec3(t).x - expected) < kTolerance);
    CHECK(std::abs(cubic.sample_vec3(t).y) < kTolerance);
  }
  // Out-of-range tangents (the 9s) never reach the result.
  CHECK(glm::length(cubic.sample_vec3(-1.0) - glm::vec3(0)) < kTolerance);
  CHECK(glm::length(cubic.sample_vec3(5.0) - glm::vec3(1, 0, 0)) < kTolerance);
}

TEST_CASE("KeyframeTrack: quaternion keys are normalized and sign-aligned before slerp") {
  const glm::quat a = glm::angleAxis(glm::radians(10.0f), glm::vec3(0, 1, 0));
  const glm::quat b = glm::angleAxis(glm::radians(170.0f), glm::vec3(0, 1, 0));
  KeyframeTrack track;
  track.components = 4;
  track.times = {0, 1, 2};
  // Key 1 is stored with the opposite sign and twice the length; key 2 repeats it normalized.
  std::vector<float> values = xyzw(a);
  for (float v : xyzw(-b)) values.push_back(2 * v);
  for (float v : xyzw(b)) values.push_back(v);
  track.values = values;
  REQUIRE(track.validate().empty());
  REQUIRE(track.align_quaternions());
  for (int k = 0; k < 3; ++k) {
    const glm::vec4 q(track.values[4 * k], track.values[4 * k + 1], track.values[4 * k + 2],
                      track.values[4 * k + 3]);
    CHECK(std::abs(glm::length(q) - 1.0f) < kTolerance);
  }
  // Halfway between 10 and 170 degrees about Y the short way is 90 degrees.
  const glm::quat half = track.sample_quat(0.5);
  CHECK(same_rotation(half, glm::angleAxis(glm::radians(90.0f), glm::vec3(0, 1, 0))) >
        1 - kTolerance);
  CHECK(std::abs(glm::length(half) - 1.0f) < kTolerance);
  CHECK(same_rotation(track.sample_quat(1.5), b) > 1 - kTolerance);

  track.interpolation = Interpolation::kStep;
  CHECK(same_rotation(track.sample_quat(0.99), a) > 1 - kTolerance);
}

TEST_CASE("KeyframeTrack: CUBICSPLINE rotations are unit length and hit their keys") {
  const glm::quat a(1, 0, 0, 0);
  const glm::quat b = glm::angleAxis(glm::radians(90.0f), glm::vec3(1, 0, 0));
  KeyframeTrack track;
  track.components = 4;
  track.interpolation = Interpolation::kCubicSpline;
  track.times = {0, 1};
  std::vector<float> zero = {0, 0, 0, 0};
  for (const auto& part : {zero, xyzw(a), zero, zero, xyzw(-b), zero}) {
    track.values.insert(track.values.end(), part.begin(), part.end());
  }
  REQUIRE(track.validate().empty());
  REQUIRE(track.align_quaternions());
  CHECK(same_rotation(track.sample_quat(0.0), a) > 1 - kTolerance);
  CHECK(same_rotation(track.sample_quat(1.0), b) > 1 - kTolerance);
  // Zero tangents between aligned keys: symmetric, so halfway is 45 degrees.
  const glm::quat half = track.sample_quat(0.5);
  CHECK(std::abs(glm::length(half) - 1.0f) < kTolerance);
  CHECK(same_rotation(half, glm::angleAxis(glm::radians(45.0f), glm::vec3(1, 0, 0))) >
        1 - kTolerance);
}

}  // namespace styleerd
