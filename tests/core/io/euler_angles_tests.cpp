#include "core/io/euler_angles.h"

#include <catch2/catch.hpp>
#include <random>

using namespace styleerd;

namespace {

constexpr double kTolerance = 1e-9;
const char* const kOrders[] = {"XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"};

double rotation_distance(const glm::dquat& a, const glm::dquat& b) {
  return 1.0 - std::abs(glm::dot(glm::normalize(a), glm::normalize(b)));
}

}  // namespace

TEST_CASE("Euler orders: which are valid", "[euler]") {
  CHECK_FALSE(is_valid_euler_order("XX"));
  CHECK_FALSE(is_valid_euler_order("XYZW"));
  CHECK_FALSE(is_valid_euler_order("xyz"));
  CHECK(is_valid_euler_order(""));
  CHECK(is_valid_euler_order("Z"));
  CHECK(is_valid_euler_order("ZX"));
  CHECK_FALSE(is_full_euler_order("ZX"));
  for (const char* order : kOrders) CHECK(is_full_euler_order(order));
}

TEST_CASE("Euler angles: order names rotations left to right", "[euler]") {
  const double angles[3] = {90.0, 90.0, 0.0};
  const glm::dquat q = euler_to_quat("ZX", angles);
  // Rz(90) * Rx(90) * (0, 1, 0) = Rz(90) * (0, 0, 1) = (0, 0, 1).
  const glm::dvec3 v = q * glm::dvec3(0, 1, 0);
  CHECK(glm::length(v - glm::dvec3(0, 0, 1)) < kTolerance);
}

TEST_CASE("Euler angles: quaternion -> angles -> quaternion in every order", "[euler]") {
  std::mt19937 random(3);
  std::normal_distribution<double> normal;
  for (const char* order : kOrders) {
    for (int i = 0; i < 200; ++i) {
      const glm::dquat q = glm::normalize(
          glm::dquat(normal(random), normal(random), normal(random), normal(random)));
      const glm::dvec3 angles = quat_to_euler(q, order);
      CHECK(std::abs(angles[0]) <= 180.0 + kTolerance);
      CHECK(std::abs(angles[1]) <= 90.0 + kTolerance);
      CHECK(std::abs(angles[2]) <= 180.0 + kTolerance);
      const double a[3] = {angles[0], angles[1], angles[2]};
      CHECK(rotation_distance(euler_to_quat(order, a), q) < kTolerance);
    }
  }
}

TEST_CASE("Euler angles: gimbal lock keeps the last angle and the rotation", "[euler]") {
  for (const char* order : kOrders) {
    const double a[3] = {30.0, 90.0, 20.0};
    const glm::dquat q = euler_to_quat(order, a);
    const glm::dvec3 previous(10.0, 89.0, 20.0);
    const glm::dvec3 angles = quat_to_euler(q, order, &previous);
    const double b[3] = {angles[0], angles[1], angles[2]};
    CHECK(rotation_distance(euler_to_quat(order, b), q) < 1e-9);
    CHECK(angles[2] == Approx(20.0).margin(1e-3));
    CHECK(angles[0] == Approx(30.0).margin(1e-3));
  }
}

TEST_CASE("Euler angles: a spin stays continuous past 180 degrees", "[euler]") {
  // Orders with the spin axis (Y) first or last: with Y in the middle a spin passes through
  // gimbal lock, where no Euler angles are continuous.
  for (const char* order : {"YXZ", "YZX", "XZY", "ZXY"}) {
    glm::dvec3 previous(0.0);
    for (int f = 0; f <= 100; ++f) {
      // 11 degrees a frame about Y, with a small tilt so every angle moves.
      const glm::dquat q = glm::angleAxis(glm::radians(11.0 * f), glm::dvec3(0, 1, 0)) *
                           glm::angleAxis(glm::radians(10.0), glm::dvec3(1, 0, 0));
      const glm::dvec3 angles = quat_to_euler(q, order, f == 0 ? nullptr : &previous);
      if (f > 0) CHECK(glm::length(angles - previous) < 30.0);
      const double a[3] = {angles[0], angles[1], angles[2]};
      CHECK(rotation_distance(euler_to_quat(order, a), q) < kTolerance);
      previous = angles;
    }
  }
}
