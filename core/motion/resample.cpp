#include "core/motion/resample.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace styleerd {

Clip resample(const Clip& clip, double fps_out) {
  assert(fps_out > 0.0);
  if (clip.num_frames() < 2) {
    Clip out = clip;
    out.fps = fps_out;
    return out;
  }
  // Small epsilon so 4 s at 30 fps gives exactly 121 frames at 30 fps.
  const int frames_out = static_cast<int>(std::floor(clip.duration_seconds() * fps_out + 1e-6)) + 1;
  return resample(clip, fps_out, frames_out);
}

Clip resample(const Clip& clip, double fps_out, int frames_out) {
  assert(fps_out > 0.0 && frames_out >= 0);
  Clip out = clip;
  out.fps = fps_out;
  const int frames_in = clip.num_frames();
  if (frames_in < 2) return out;
  const int n = clip.num_joints();
  out.root_translations.assign(frames_out, glm::vec3(0));
  out.local_rotations.assign(static_cast<size_t>(frames_out) * n, glm::quat(1, 0, 0, 0));
  if (clip.has_local_translations()) out.local_translations.assign(out.local_rotations.size(), {});
  if (clip.has_local_scales()) out.local_scales.assign(out.local_rotations.size(), {});

  for (int k = 0; k < frames_out; ++k) {
    const double src = std::min(k / fps_out * clip.fps, static_cast<double>(frames_in - 1));
    const int a = std::min(static_cast<int>(std::floor(src)), frames_in - 2);
    const float t = static_cast<float>(src - a);
    const int b = a + 1;
    out.root_translations[k] = glm::mix(clip.root_translations[a], clip.root_translations[b], t);
    for (int j = 0; j < n; ++j) {
      const size_t ia = static_cast<size_t>(a) * n + j;
      const size_t ib = static_cast<size_t>(b) * n + j;
      const size_t io = static_cast<size_t>(k) * n + j;
      glm::quat qa = clip.local_rotations[ia];
      glm::quat qb = clip.local_rotations[ib];
      if (glm::dot(qa, qb) < 0.0f) qb = -qb;
      out.local_rotations[io] = glm::normalize(glm::slerp(qa, qb, t));
      if (clip.has_local_translations()) {
        out.local_translations[io] =
            glm::mix(clip.local_translations[ia], clip.local_translations[ib], t);
      }
      if (clip.has_local_scales()) {
        out.local_scales[io] = glm::mix(clip.local_scales[ia], clip.local_scales[ib], t);
      }
    }
  }
  return out;
}

}  // namespace styleerd
