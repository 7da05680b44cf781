#include "render/orbit_camera.h"

#include <cmath>

#include <catch2/catch.hpp>

using styleerd::render::OrbitCamera;

TEST_CASE("OrbitCamera clamps pitch, distance and degenerate boxes", "[orbit_camera]") {
  OrbitCamera c;
  c.orbit(0.0f, 1e6f);
  CHECK(c.pitch_rad == OrbitCamera::kMaxPitch);
  c.orbit(0.0f, -1e6f);
  CHECK(c.pitch_rad == -OrbitCamera::kMaxPitch);
  c.zoom(1000.0f);
  CHECK(c.distance_m == OrbitCamera::kMinDistance);
  c.zoom(-1000.0f);
  CHECK(c.distance_m == OrbitCamera::kMaxDistance);
  c.frame(glm::vec3(1.0f), glm::vec3(1.0f));  // a point: still a usable distance
  CHECK(c.distance_m >= OrbitCamera::kMinDistance);
  CHECK(std::isfinite(c.projection(0.0f)[0][0]));
}

TEST_CASE("OrbitCamera looks at its target from yaw, pitch and distance", "[orbit_camera]") {
  const float tol = 1e-5f;
  OrbitCamera c;
  c.target = glm::vec3(1, 1, 1);
  c.yaw_rad = 0.0f;
  c.pitch_rad = 0.0f;
  c.distance_m = 2.0f;
  const glm::vec3 eye = c.eye();
  CHECK(eye.x == Approx(1.0f).margin(tol));
  CHECK(eye.y == Approx(1.0f).margin(tol));
  CHECK(eye.z == Approx(3.0f).margin(tol));
  // The target projects to the centre of the view.
  const glm::vec4 clip = c.projection(1.5f) * c.view() * glm::vec4(c.target, 1.0f);
  CHECK(clip.x / clip.w == Approx(0.0f).margin(tol));
  CHECK(clip.y / clip.w == Approx(0.0f).margin(tol));
  // Zooming one step in multiplies the distance by 0.9.
  c.zoom(1.0f);
  CHECK(c.distance_m == Approx(1.8f).margin(tol));
  // Panning right by a viewport height moves the target by the view's height at the target.
  OrbitCamera p = c;
  p.pan(-100.0f, 0.0f, 100.0f);
  const float view_height = 2.0f * c.distance_m * std::tan(c.fov_y_rad * 0.5f);
  CHECK(glm::length(p.target - c.target) == Approx(view_height).epsilon(1e-4));
  CHECK(p.target.y == Approx(c.target.y).margin(tol));
  // Framing a 2 m box puts the target at its centre with the box inside the view.
  c.frame(glm::vec3(-0.5f, 0.0f, -0.5f), glm::vec3(0.5f, 2.0f, 0.5f));
  CHECK(c.target.y == Approx(1.0f).margin(tol));
  const float radius = 0.5f * std::sqrt(1.0f + 4.0f + 1.0f);
  CHECK(c.distance_m * std::sin(c.fov_y_rad * 0.5f) == Approx(radius).epsilon(1e-4));
}
