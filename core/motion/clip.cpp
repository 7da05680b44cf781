#include "core/motion/clip.h"

#include <cmath>

#include "core/motion/printable_text.h"

namespace styleerd {

void Clip::resize(int frames) {
  const size_t n = static_cast<size_t>(num_joints());
  const glm::vec3 root_rest = n > 0 ? skeleton.rest_offsets[0] : glm::vec3(0);
  root_translations.resize(frames, root_rest);
  local_rotations.resize(static_cast<size_t>(frames) * n, glm::quat(1, 0, 0, 0));
  if (!local_translations.empty()) {
    const size_t old_frames = n ? local_translations.size() / n : 0;
    local_translations.resize(static_cast<size_t>(frames) * n);
    for (size_t f = old_frames; f < static_cast<size_t>(frames); ++f) {
      for (size_t j = 0; j < n; ++j) local_translations[f * n + j] = skeleton.rest_offsets[j];
    }
  }
  if (!local_scales.empty()) local_scales.resize(static_cast<size_t>(frames) * n, glm::vec3(1));
}

glm::vec3 Clip::translation(int frame, int joint) const {
  if (joint == 0) return root_translations[frame];
  if (!local_translations.empty()) {
    return local_translations[static_cast<size_t>(frame) * num_joints() + joint];
  }
  return skeleton.rest_offsets[joint];
}

glm::vec3 Clip::scale(int frame, int joint) const {
  if (!local_scales.empty()) return local_scales[static_cast<size_t>(frame) * num_joints() + joint];
  return skeleton.rest_scales[joint];
}

std::string Clip::validate() const {
  if (std::string e = skeleton.validate(); !e.empty()) return e;
  if (!(fps > 0.0) || !std::isfinite(fps)) return "frame rate must be positive";
  const size_t frames = root_translations.size();
  const size_t n = static_cast<size_t>(num_joints());
  if (local_rotations.size() != frames * n) return "rotation count does not match frames x joints";
  if (!local_translations.empty() && local_translations.size() != frames * n) {
    return "translation count does not match frames x joints";
  }
  if (!local_scales.empty() && local_scales.size() != frames * n) {
    return "scale count does not match frames x joints";
  }
  for (size_t i = 0; i < local_rotations.size(); ++i) {
    const glm::quat& q = local_rotations[i];
    const float len = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
    if (!std::isfinite(len) || std::abs(len - 1.0f) > 1e-3f) {
      return "rotation of joint '" + printable_text(skeleton.names[i % n]) + "' at frame " +
             std::to_string(i / n) + " is not a unit quaternion";
    }
  }
  const auto finite = [](const glm::vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
  };
  for (const glm::vec3& t : root_translations) {
    if (!finite(t)) return "root translation is not finite";
  }
  // A reader can make these from finite keys: a CUBICSPLINE with huge tangents overflows.
  const auto not_finite = [&](const char* what, size_t i) {
    return std::string(what) + " of joint '" + printable_text(skeleton.names[i % n]) +
           "' at frame " + std::to_string(i / n) + " is not finite";
  };
  for (size_t i = 0; i < local_translations.size(); ++i) {
    if (!finite(local_translations[i])) return not_finite("translation", i);
  }
  for (size_t i = 0; i < local_scales.size(); ++i) {
    if (!finite(local_scales[i])) return not_finite("scale", i);
  }
  for (size_t j = 0; j < n; ++j) {
    if (!finite(skeleton.rest_offsets[j]) || !finite(skeleton.rest_scales[j])) {
      return "the rest pose of joint '" + printable_text(skeleton.names[j]) + "' is not finite";
    }
  }
  return {};
}

}  // namespace styleerd
