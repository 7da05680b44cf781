#include "core/judge/perturbation.h"

#include <algorithm>
#include <random>

namespace styleerd {

Clip add_rotation_noise(const Clip& clip, float sigma_degrees, uint32_t seed) {
  Clip out = clip;
  std::mt19937 rng(seed);
  std::normal_distribution<float> normal(0.0f, 1.0f);
  const float sigma_rad = glm::radians(sigma_degrees);
  for (glm::quat& q : out.local_rotations) {
    glm::vec3 axis(normal(rng), normal(rng), normal(rng));
    const float length = glm::length(axis);
    if (length < 1e-6f) continue;
    q = glm::normalize(glm::angleAxis(sigma_rad * normal(rng), axis / length) * q);
  }
  return out;
}

Clip blur_clip(const Clip& clip, int frames) {
  Clip out = clip;
  const int half = std::max(0, frames / 2);
  const int n = clip.num_frames();
  const int joints = clip.num_joints();
  for (int f = 0; f < n; ++f) {
    const int a = std::max(0, f - half);
    const int b = std::min(n - 1, f + half);
    glm::vec3 root(0);
    for (int k = a; k <= b; ++k) root += clip.root_translations[k];
    out.root_translations[f] = root / static_cast<float>(b - a + 1);
    for (int j = 0; j < joints; ++j) {
      const glm::quat centre = clip.rotations(f)[j];
      glm::vec4 sum(0);
      for (int k = a; k <= b; ++k) {
        const glm::quat q = clip.rotations(k)[j];
        // q and -q are the same rotation; average on the centre frame's hemisphere.
        const float sign = glm::dot(q, centre) < 0.0f ? -1.0f : 1.0f;
        sum += sign * glm::vec4(q.x, q.y, q.z, q.w);
      }
      out.rotations(f)[j] = glm::normalize(glm::quat(sum.w, sum.x, sum.y, sum.z));
    }
  }
  return out;
}

}  // namespace styleerd
