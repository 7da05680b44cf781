// OrbitCamera: a camera turning around a target point, as animation tools do (Maya's
// tumble / track / dolly). Y is up; angles in radians; lengths in metres.
//
// - yaw_rad: rotation about +Y of the eye around the target; 0 puts the eye on +Z.
// - pitch_rad: elevation of the eye above the target's horizontal plane, kept in
//   [-kMaxPitch, kMaxPitch] so the view never flips.
// - distance_m: eye to target, kept in [kMinDistance, kMaxDistance].
#pragma once

#include <glm/glm.hpp>

namespace styleerd::render {

struct OrbitCamera {
  static constexpr float kMaxPitch = 1.5f;
  static constexpr float kMinDistance = 0.2f;
  static constexpr float kMaxDistance = 200.0f;

  glm::vec3 target{0.0f, 0.9f, 0.0f};
  float yaw_rad = 0.6f;
  float pitch_rad = 0.18f;
  float distance_m = 4.5f;
  float fov_y_rad = 0.75f;

  glm::vec3 eye() const;
  glm::mat4 view() const;
  // aspect = width / height > 0.
  glm::mat4 projection(float aspect) const;

  // Mouse drags in pixels: orbit turns about the target (0.01 rad per pixel); pan moves the
  // target in the view plane so that the point under the cursor follows it in a viewport
  // viewport_height_px tall; zoom multiplies the distance by 0.9 per step (negative: out).
  void orbit(float dx_px, float dy_px);
  void pan(float dx_px, float dy_px, float viewport_height_px);
  void zoom(float steps);

  // Places the target at the centre of the box and backs off until a sphere around it fits
  // the vertical field of view, keeping yaw and pitch.
  void frame(const glm::vec3& box_min, const glm::vec3& box_max);
};

}  // namespace styleerd::render
