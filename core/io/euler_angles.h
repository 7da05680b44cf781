// Euler angles in the BVH sense: an order such as "ZXY" names rotations about the X, Y and Z
// axes left to right, R = R_Z(z) * R_X(x) * R_Y(y) (each a right-handed rotation, degrees).
#pragma once

#include <string_view>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace styleerd {

// True when order is "", or one to three distinct letters of "XYZ".
bool is_valid_euler_order(std::string_view order);

// True when order is a permutation of "XYZ".
bool is_full_euler_order(std::string_view order);

// The rotation for angles_degrees[i] about axis order[i]. order must be valid.
glm::dquat euler_to_quat(std::string_view order, const double* angles_degrees);

// Angles in degrees, in the given full order, whose rotation is q. When previous is given
// (the angles of the frame before), picks among the equivalent triples (a, b, c),
// (a + 180, 180 - b, c + 180) and their 360-degree shifts the one nearest to previous, so that
// a continuous motion gives continuous angles. Without previous, angles lie in [-180, 180]
// and the middle one in [-90, 90]. At gimbal lock (middle angle +-90) the last angle keeps
// its previous value (0 without previous).
glm::dvec3 quat_to_euler(const glm::dquat& q, std::string_view order,
                         const glm::dvec3* previous = nullptr);

}  // namespace styleerd
