#include "core/motion/one_euro.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include <glm/gtc/quaternion.hpp>

using namespace styleerd;

namespace {

// Angle between two rotations, radians.
float angle_between(glm::quat a, glm::quat b) {
  return 2.0f * std::acos(std::min(1.0f, std::abs(glm::dot(glm::normalize(a), glm::normalize(b)))));
}

glm::quat about_x(float radians) { return glm::angleAxis(radians, glm::vec3(1, 0, 0)); }

// One frame of rotations through the filter in the frame vector's form, (w, x, y, z) floats.
void step(RotationFilter& filter, std::vector<glm::quat>& rotations) {
  std::vector<float> wxyz(4 * rotations.size());
  for (size_t j = 0; j < rotations.size(); ++j) {
    wxyz[4 * j] = rotations[j].w;
    wxyz[4 * j + 1] = rotations[j].x;
    wxyz[4 * j + 2] = rotations[j].y;
    wxyz[4 * j + 3] = rotations[j].z;
  }
  filter.step(wxyz.data(), static_cast<int>(rotations.size()));
  for (size_t j = 0; j < rotations.size(); ++j) {
    rotations[j] = glm::quat(wxyz[4 * j], wxyz[4 * j + 1], wxyz[4 * j + 2], wxyz[4 * j + 3]);
  }
}

// A still joint's cutoff of 3 Hz at 30 fps (the defaults' 12 Hz passes more of both).
const OneEuroOptions kThreeHz{3.0f, 0.5f, 1.0f};

}  // namespace

TEST_CASE("The 1-euro filter passes the first frame and a still joint as they are") {
  RotationFilter filter(2, 30.0);
  std::vector<glm::quat> frame = {about_x(0.3f), glm::angleAxis(1.0f, glm::vec3(0, 1, 0))};
  const std::vector<glm::quat> first = frame;
  step(filter, frame);
  CHECK(angle_between(frame[0], first[0]) < 1e-6f);
  CHECK(angle_between(frame[1], first[1]) < 1e-6f);
  for (int f = 0; f < 30; ++f) {
    std::vector<glm::quat> still = first;
    step(filter, still);
    CHECK(angle_between(still[0], first[0]) < 1e-5f);
  }
}

TEST_CASE("The 1-euro filter takes most of a one-frame spike out and follows a fast swing") {
  // A joint still at 0.2 rad, with one frame 0.15 rad off (jitter of the kind measured on the
  // transfers' hands), then a real swing of 3 rad/s.
  RotationFilter filter(1, 30.0, kThreeHz);
  float largest_spike = 0.0f;
  for (int f = 0; f < 40; ++f) {
    std::vector<glm::quat> q = {about_x(f == 20 ? 0.35f : 0.2f)};
    step(filter, q);
    largest_spike = std::max(largest_spike, angle_between(q[0], about_x(0.2f)));
  }
  CHECK(largest_spike < 0.5f * 0.15f);
  CHECK(largest_spike > 0.0f);
  // The swing: after a second the filtered joint trails the input by under 0.14 rad, where a
  // fixed 3 Hz low-pass (the still joint's cutoff) trails by 3 rad/s * 0.053 s = 0.16.
  float lag = 0.0f;
  for (int f = 0; f < 30; ++f) {
    const float angle = 0.2f + 3.0f * static_cast<float>(f + 1) / 30.0f;
    std::vector<glm::quat> q = {about_x(angle)};
    step(filter, q);
    lag = angle_between(q[0], about_x(angle));
  }
  CHECK(lag < 0.14f);
  // The defaults pass more of the spike, and a spike still loses some of its height.
  RotationFilter mild(1, 30.0);
  float mild_spike = 0.0f;
  for (int f = 0; f < 40; ++f) {
    std::vector<glm::quat> q = {about_x(f == 20 ? 0.35f : 0.2f)};
    step(mild, q);
    mild_spike = std::max(mild_spike, angle_between(q[0], about_x(0.2f)));
  }
  CHECK(mild_spike > largest_spike);
  CHECK(mild_spike < 0.8f * 0.15f);
}

TEST_CASE("The 1-euro filter treats q and -q alike, and reset() starts it again") {
  RotationFilter a(1, 30.0), b(1, 30.0);
  for (int f = 0; f < 20; ++f) {
    const glm::quat q = about_x(0.05f * f);
    std::vector<glm::quat> qa = {q}, qb = {f % 2 ? -q : q};
    step(a, qa);
    step(b, qb);
    CHECK(angle_between(qa[0], qb[0]) < 1e-5f);
  }
  // After reset() the next frame passes as it is, and the filter goes on from there; a
  // frame of fewer rotations than joints leaves the rest of the buffer alone.
  a.reset();
  RotationFilter fresh(1, 30.0);
  for (int f = 0; f < 10; ++f) {
    const glm::quat q = about_x(0.1f * f);
    std::vector<glm::quat> qa = {q}, qf = {q};
    step(a, qa);
    step(fresh, qf);
    CHECK(angle_between(qa[0], qf[0]) < 1e-6f);
    if (f == 0) CHECK(angle_between(qa[0], q) < 1e-6f);
  }
  RotationFilter two(2, 30.0);
  float buffer[8] = {1, 0, 0, 0, 0.5f, 0.5f, 0.5f, 0.5f};
  two.step(buffer, 1);
  buffer[0] = 0.0f;  // a jump of joint 0, then a frame with only joint 0 given
  buffer[1] = 1.0f;
  two.step(buffer, 1);
  CHECK(buffer[1] < 1.0f);   // joint 0 filtered
  CHECK(buffer[4] == 0.5f);  // joint 1 untouched
}
