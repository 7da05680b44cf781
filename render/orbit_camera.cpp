#include "render/orbit_camera.h"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

namespace styleerd::render {

glm::vec3 OrbitCamera::eye() const {
  const float c = std::cos(pitch_rad);
  const glm::vec3 direction(c * std::sin(yaw_rad), std::sin(pitch_rad), c * std::cos(yaw_rad));
  return target + distance_m * direction;
}

glm::mat4 OrbitCamera::view() const { return glm::lookAt(eye(), target, glm::vec3(0, 1, 0)); }

glm::mat4 OrbitCamera::projection(float aspect) const {
  // Near and far follow the distance so that zooming far out keeps depth precision.
  const float near_m = std::max(0.02f, distance_m * 0.01f);
  const float far_m = distance_m * 20.0f + 50.0f;
  return glm::perspective(fov_y_rad, std::max(aspect, 1e-3f), near_m, far_m);
}

void OrbitCamera::orbit(float dx_px, float dy_px) {
  yaw_rad -= 0.01f * dx_px;
  pitch_rad = std::clamp(pitch_rad + 0.01f * dy_px, -kMaxPitch, kMaxPitch);
}

void OrbitCamera::pan(float dx_px, float dy_px, float viewport_height_px) {
  // World size of one pixel at the target's depth.
  const float metres_per_px =
      2.0f * distance_m * std::tan(fov_y_rad * 0.5f) / std::max(viewport_height_px, 1.0f);
  const glm::vec3 forward = glm::normalize(target - eye());
  const glm::vec3 right = glm::normalize(glm::cross(forward, glm::vec3(0, 1, 0)));
  const glm::vec3 up = glm::cross(right, forward);
  target += (-dx_px * right + dy_px * up) * metres_per_px;
}

void OrbitCamera::zoom(float steps) {
  distance_m = std::clamp(distance_m * std::pow(0.9f, steps), kMinDistance, kMaxDistance);
}

void OrbitCamera::frame(const glm::vec3& box_min, const glm::vec3& box_max) {
  target = 0.5f * (box_min + box_max);
  const float radius = std::max(0.5f * glm::length(box_max - box_min), 0.1f);
  distance_m = std::clamp(radius / std::sin(fov_y_rad * 0.5f), kMinDistance, kMaxDistance);
}

}  // namespace styleerd::render
