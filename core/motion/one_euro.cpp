#include "core/motion/one_euro.h"

#include <algorithm>
#include <cmath>

namespace styleerd {

RotationFilter::RotationFilter(int num_joints, double fps, OneEuroOptions options)
    : joints_(std::max(0, num_joints)),
      fps_(fps > 0.0 ? fps : 30.0),
      options_(options),
      value_(static_cast<size_t>(joints_)),
      rate_(static_cast<size_t>(joints_)) {}

void RotationFilter::reset() { started_ = false; }

float RotationFilter::smoothing(float cutoff_hz) const {
  const float tau = 1.0f / (2.0f * 3.14159265f * std::max(1e-3f, cutoff_hz));
  const float period = static_cast<float>(1.0 / fps_);
  return 1.0f / (1.0f + tau / period);
}

void RotationFilter::step_one(int j, float* q) {
  // (w, x, y, z) in the vector's four components, in that order.
  glm::vec4 x(q[0], q[1], q[2], q[3]);
  if (!started_) {
    value_[j] = x;
    rate_[j] = glm::vec4(0.0f);
    return;
  }
  if (glm::dot(x, value_[j]) < 0.0f) x = -x;  // the previous output's hemisphere
  const glm::vec4 rate = (x - value_[j]) * static_cast<float>(fps_);
  rate_[j] += smoothing(options_.speed_cutoff_hz) * (rate - rate_[j]);
  const float cutoff = options_.min_cutoff_hz + options_.beta * glm::length(rate_[j]);
  value_[j] += smoothing(cutoff) * (x - value_[j]);
  const float len = glm::length(value_[j]);
  if (len > 1e-8f) value_[j] /= len;
  q[0] = value_[j][0];
  q[1] = value_[j][1];
  q[2] = value_[j][2];
  q[3] = value_[j][3];
}

void RotationFilter::step(float* data, int count) {
  const int n = std::min(count, joints_);
  for (int j = 0; j < n; ++j) step_one(j, data + 4 * j);
  started_ = true;
}

}  // namespace styleerd
