// Forward kinematics: local joint transforms of one frame to world positions and rotations.
//
// World = parent_world * T(translation) * R(rotation) * S(scale). Positions in metres.
// Non-uniform scale is applied to child offsets (as glTF does) but world_rotations carry
// rotation only.
#pragma once

#include <span>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "core/motion/clip.h"

namespace styleerd {

// Fills world_positions and world_rotations (each num_joints long) for one frame.
void forward_kinematics(const Clip& clip, int frame, std::span<glm::vec3> world_positions,
                        std::span<glm::quat> world_rotations);

// The same for the skeleton's rest pose.
void rest_pose_kinematics(const Skeleton& skeleton, std::span<glm::vec3> world_positions,
                          std::span<glm::quat> world_rotations);

// World positions of every joint at every frame: [frame * num_joints + joint].
std::vector<glm::vec3> world_positions_all_frames(const Clip& clip);

// Height of the character in metres: the extent along `up` (unit length; Y, or Z for a Z-up
// file) of the rest pose joints.
float rest_height_m(const Skeleton& skeleton, glm::vec3 up = glm::vec3(0.0f, 1.0f, 0.0f));

}  // namespace styleerd
