#include "core/io/keyframe_track.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace styleerd {

namespace {

int values_per_key(const KeyframeTrack& track) {
  return track.interpolation == Interpolation::kCubicSpline ? 3 * track.components
                                                            : track.components;
}

glm::quat quat_from_xyzw(const float* v) { return glm::quat(v[3], v[0], v[1], v[2]); }

}  // namespace

std::string KeyframeTrack::validate() const {
  if (components != 3 && components != 4) return "keys must have 3 or 4 components";
  if (times.empty()) return "sampler has no keys";
  const size_t expected = times.size() * static_cast<size_t>(values_per_key(*this));
  if (values.size() != expected) {
    return "sampler output has " + std::to_string(values.size()) + " numbers, expected " +
           std::to_string(expected) + " for " + std::to_string(times.size()) + " keys" +
           (interpolation == Interpolation::kCubicSpline ? " (CUBICSPLINE: 3 per key)" : "");
  }
  for (size_t i = 0; i < times.size(); ++i) {
    if (!std::isfinite(times[i])) return "key time " + std::to_string(i) + " is not finite";
    if (i > 0 && !(times[i] > times[i - 1])) {
      return "key times are not strictly increasing at key " + std::to_string(i);
    }
  }
  for (size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      return "value of key " + std::to_string(i / values_per_key(*this)) + " is not finite";
    }
  }
  return {};
}

bool KeyframeTrack::align_quaternions() {
  assert(components == 4);
  const int stride = values_per_key(*this);
  const int offset = interpolation == Interpolation::kCubicSpline ? 4 : 0;
  glm::vec4 previous(0.0f);
  for (int k = 0; k < num_keys(); ++k) {
    float* key = values.data() + static_cast<size_t>(k) * stride;
    glm::vec4 q(key[offset], key[offset + 1], key[offset + 2], key[offset + 3]);
    const float length = glm::length(q);
    if (!(length > 1e-12f)) return false;
    float factor = 1.0f / length;
    // Same hemisphere as the previous key: q and -q are the same rotation, but interpolating
    // between keys of opposite sign would take the long way round.
    if (k > 0 && glm::dot(q, previous) < 0.0f) factor = -factor;
    for (int i = 0; i < stride; ++i) key[i] *= factor;
    previous = q * factor;
  }
  return true;
}

void KeyframeTrack::locate(double time_seconds, int* key, float* fraction) const {
  const int n = num_keys();
  if (n == 1 || !(time_seconds > times.front())) {
    *key = 0;
    *fraction = 0.0f;
    return;
  }
  if (time_seconds >= times.back()) {
    *key = n - 1;
    *fraction = 0.0f;
    return;
  }
  // First key strictly after t; the interval starts one before it.
  const auto after = std::upper_bound(times.begin(), times.end(), time_seconds,
                                      [](double t, float key_time) { return t < key_time; });
  const int k = static_cast<int>(after - times.begin()) - 1;
  const double span = static_cast<double>(times[k + 1]) - times[k];
  *key = k;
  *fraction = static_cast<float>(std::clamp((time_seconds - times[k]) / span, 0.0, 1.0));
}

const float* KeyframeTrack::value(int key) const {
  const int stride = values_per_key(*this);
  const int offset = interpolation == Interpolation::kCubicSpline ? components : 0;
  return values.data() + static_cast<size_t>(key) * stride + offset;
}

glm::vec3 KeyframeTrack::sample_vec3(double time_seconds) const {
  assert(components == 3);
  int k = 0;
  float u = 0.0f;
  locate(time_seconds, &k, &u);
  const glm::vec3 a = glm::vec3(value(k)[0], value(k)[1], value(k)[2]);
  if (u == 0.0f || interpolation == Interpolation::kStep) return a;
  const glm::vec3 b = glm::vec3(value(k + 1)[0], value(k + 1)[1], value(k + 1)[2]);
  if (interpolation == Interpolation::kLinear) return glm::mix(a, b, u);
  // Cubic Hermite spline, glTF 2.0 appendix C: tangents are scaled by the key interval.
  const float span = times[k + 1] - times[k];
  const float* out_tangent = value(k) + 3;
  const float* in_tangent = value(k + 1) - 3;
  const float u2 = u * u, u3 = u2 * u;
  const glm::vec3 m0 = span * glm::vec3(out_tangent[0], out_tangent[1], out_tangent[2]);
  const glm::vec3 m1 = span * glm::vec3(in_tangent[0], in_tangent[1], in_tangent[2]);
  return (2 * u3 - 3 * u2 + 1) * a + (u3 - 2 * u2 + u) * m0 + (-2 * u3 + 3 * u2) * b +
         (u3 - u2) * m1;
}

glm::quat KeyframeTrack::sample_quat(double time_seconds) const {
  assert(components == 4);
  int k = 0;
  float u = 0.0f;
  locate(time_seconds, &k, &u);
  const glm::quat a = quat_from_xyzw(value(k));
  if (u == 0.0f || interpolation == Interpolation::kStep) return glm::normalize(a);
  const glm::quat b = quat_from_xyzw(value(k + 1));
  if (interpolation == Interpolation::kLinear) return glm::normalize(glm::slerp(a, b, u));
  const float span = times[k + 1] - times[k];
  const glm::vec4 va(a.x, a.y, a.z, a.w), vb(b.x, b.y, b.z, b.w);
  const float* o = value(k) + 4;
  const float* i = value(k + 1) - 4;
  const glm::vec4 m0 = span * glm::vec4(o[0], o[1], o[2], o[3]);
  const glm::vec4 m1 = span * glm::vec4(i[0], i[1], i[2], i[3]);
  const float u2 = u * u, u3 = u2 * u;
  const glm::vec4 q = (2 * u3 - 3 * u2 + 1) * va + (u3 - 2 * u2 + u) * m0 +
                      (-2 * u3 + 3 * u2) * vb + (u3 - u2) * m1;
  const float length = glm::length(q);
  // A spline through unit keys can pass near zero only with absurd tangents; fall back to
  // the nearer key rather than return a non-rotation.
  if (!(length > 1e-6f)) return glm::normalize(u < 0.5f ? a : b);
  return glm::quat(q.w / length, q.x / length, q.y / length, q.z / length);
}

}  // namespace styleerd
