// KeyframeTrack: one glTF animation sampler's keys, sampled at any time (glTF 2.0 spec,
// section 3.11 "Animations" and appendix C "Interpolation").
//
// Contract:
// - times: seconds, strictly increasing, finite. Before the first key the first value holds,
//   after the last key the last value holds.
// - values: components (3 for translation and scale, 4 for rotation, in glTF's x, y, z, w
//   order) floats per key for kLinear and kStep; for kCubicSpline three entries per key,
//   in-tangent, value, out-tangent, as glTF stores them.
// - Rotation tracks are prepared once with align_quaternions(): keys normalized and their
//   signs flipped so that neighbouring keys lie in the same hemisphere, which makes linear and
//   cubic interpolation take the short way round.
// - Units are whatever the keys are in; the reader converts translations to metres.
#pragma once

#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace styleerd {

enum class Interpolation { kLinear, kStep, kCubicSpline };

struct KeyframeTrack {
  Interpolation interpolation = Interpolation::kLinear;
  int components = 3;
  std::vector<float> times;
  std::vector<float> values;

  int num_keys() const { return static_cast<int>(times.size()); }

  // An empty string when the track can be sampled, otherwise what is wrong (no keys, value
  // count not matching the key count, times not increasing or not finite, values not finite).
  std::string validate() const;

  // Rotation tracks (components == 4): normalizes every key and makes neighbouring keys'
  // dot product non-negative; cubic tangents follow their key's sign. Returns false when a
  // key has zero length (it cannot be a rotation).
  bool align_quaternions();

  // Samples at time_seconds. The track must be valid (validate() empty) and have 3 or 4
  // components respectively.
  glm::vec3 sample_vec3(double time_seconds) const;
  // Linear: slerp; step: the earlier key; cubic spline: Hermite on the components, then
  // normalized. Always a unit quaternion.
  glm::quat sample_quat(double time_seconds) const;

 private:
  // Key index k and the fraction u in [0, 1] of the way to key k + 1 (u == 0 and
  // k == last outside the keys' range).
  void locate(double time_seconds, int* key, float* fraction) const;
  // Pointer to the value (not the tangents) of key k.
  const float* value(int key) const;
};

}  // namespace styleerd
