#include "core/io/euler_angles.h"

#include <cassert>
#include <cmath>

#include <glm/gtc/constants.hpp>

namespace styleerd {

namespace {

int axis_index(char c) { return c - 'X'; }

glm::dvec3 unit_axis(int axis) {
  glm::dvec3 v(0.0);
  v[axis] = 1.0;
  return v;
}

// Element (row, column) of the rotation matrix; GLM stores columns.
double element(const glm::dmat3& m, int row, int column) { return m[column][row]; }

// Shifts angle by whole turns to lie within 180 degrees of reference.
double nearest_turn(double angle, double reference) {
  return angle - 360.0 * std::round((angle - reference) / 360.0);
}

double distance(const glm::dvec3& a, const glm::dvec3& b) {
  const glm::dvec3 d = a - b;
  return glm::dot(d, d);
}

}  // namespace

bool is_valid_euler_order(std::string_view order) {
  if (order.size() > 3) return false;
  bool seen[3] = {false, false, false};
  for (char c : order) {
    if (c != 'X' && c != 'Y' && c != 'Z') return false;
    if (seen[axis_index(c)]) return false;
    seen[axis_index(c)] = true;
  }
  return true;
}

bool is_full_euler_order(std::string_view order) {
  return order.size() == 3 && is_valid_euler_order(order);
}

glm::dquat euler_to_quat(std::string_view order, const double* angles_degrees) {
  assert(is_valid_euler_order(order));
  glm::dquat q(1.0, 0.0, 0.0, 0.0);
  for (size_t i = 0; i < order.size(); ++i) {
    q = q * glm::angleAxis(glm::radians(angles_degrees[i]), unit_axis(axis_index(order[i])));
  }
  return q;
}

glm::dvec3 quat_to_euler(const glm::dquat& q, std::string_view order, const glm::dvec3* previous) {
  assert(is_full_euler_order(order));
  const int i = axis_index(order[0]);
  const int j = axis_index(order[1]);
  const int k = axis_index(order[2]);
  // Even permutations of XYZ (XYZ, YZX, ZXY) have sign +1. For R = R_i(a) R_j(b) R_k(c):
  // R[i][k] = s sin b, R[j][k] = -s sin a cos b, R[k][k] = cos a cos b,
  // R[i][j] = -s cos b sin c, R[i][i] = cos b cos c.
  const double s = ((j - i + 3) % 3 == 1) ? 1.0 : -1.0;
  const glm::dmat3 r = glm::mat3_cast(glm::normalize(q));
  const double sin_b = glm::clamp(s * element(r, i, k), -1.0, 1.0);
  double a = 0.0, b = std::asin(sin_b), c = 0.0;
  const double cos_b = std::sqrt(std::max(0.0, 1.0 - sin_b * sin_b));
  if (cos_b > 1e-6) {
    a = std::atan2(-s * element(r, j, k), element(r, k, k));
    c = std::atan2(-s * element(r, i, j), element(r, i, i));
  } else {
    // Gimbal lock: only a combination of a and c is defined. Keep c, solve a from
    // R_i(a) = R * R_k(c)^T * R_j(b)^T.
    c = previous ? glm::radians((*previous)[2]) : 0.0;
    const glm::dmat3 m = r * glm::transpose(glm::mat3_cast(glm::angleAxis(c, unit_axis(k)))) *
                         glm::transpose(glm::mat3_cast(glm::angleAxis(b, unit_axis(j))));
    a = std::atan2(element(m, (i + 2) % 3, (i + 1) % 3), element(m, (i + 1) % 3, (i + 1) % 3));
  }
  glm::dvec3 first(glm::degrees(a), glm::degrees(b), glm::degrees(c));
  if (!previous) return first;
  glm::dvec3 second(first.x + 180.0, 180.0 - first.y, first.z + 180.0);
  for (int n = 0; n < 3; ++n) {
    first[n] = nearest_turn(first[n], (*previous)[n]);
    second[n] = nearest_turn(second[n], (*previous)[n]);
  }
  return distance(first, *previous) <= distance(second, *previous) ? first : second;
}

}  // namespace styleerd
