// Clip: an animation on a Skeleton.
//
// Contract:
// - fps > 0; num_frames() >= 0. Frame k is at time k / fps seconds.
// - root_translations[k]: the root joint's local translation at frame k, metres. It replaces
//   the root's rest offset.
// - local_rotations[k * num_joints + j]: joint j's local rotation at frame k, a unit
//   quaternion, applied after the joint's translation (parent * T * R * S).
// - local_translations: empty, or num_frames * num_joints entries that replace the rest
//   offsets of every non-root joint (BVH 6-channel joints, glTF translation channels). For
//   the root the value equals root_translations. Writers keep them animated when present.
// - local_scales: empty, or num_frames * num_joints entries (glTF scale channels).
// - source: where the clip came from, so that writers can give back what they were given
//   (unit, BVH channel orders, glTF meshes and skin).
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "core/motion/skeleton.h"

namespace styleerd {

enum class SourceFormat { kNone, kBvh, kGltf };

struct ClipSource {
  SourceFormat format = SourceFormat::kNone;
  std::string path;
  // Metres per unit of the file (0.01 for centimetres). Writers divide by it.
  float metres_per_unit = 1.0f;
  // BVH: per joint, the rotation channel order as written in the file ("ZXY"), and the
  // number of channels (0, 3 or 6). Empty when the clip did not come from a BVH file.
  std::vector<std::string> bvh_rotation_orders;
  std::vector<int> bvh_channel_counts;
  // BVH: per joint, the name written after `End Site` (usually empty).
  std::vector<std::string> bvh_end_site_names;
  // glTF: the parsed document (owned and interpreted only by core/io/gltf_*.cpp) and the
  // node index of each joint, so that meshes, materials and skin can be written back.
  std::shared_ptr<const void> gltf_document;
  std::vector<int> gltf_joint_nodes;
  // glTF: the animation the clip was read from (-1: none), so that a write-back keeps what the
  // clip does not carry (morph weights, props that are not joints).
  int gltf_animation = -1;
};

struct Clip {
  std::string name;
  Skeleton skeleton;
  double fps = 30.0;
  std::vector<glm::vec3> root_translations;
  std::vector<glm::quat> local_rotations;
  std::vector<glm::vec3> local_translations;
  std::vector<glm::vec3> local_scales;
  ClipSource source;

  int num_joints() const { return skeleton.num_joints(); }
  int num_frames() const { return static_cast<int>(root_translations.size()); }
  double duration_seconds() const { return num_frames() > 1 ? (num_frames() - 1) / fps : 0.0; }
  bool has_local_translations() const { return !local_translations.empty(); }
  bool has_local_scales() const { return !local_scales.empty(); }

  // Sizes the per-frame arrays for num_frames frames: rotations set to identity, root
  // translations to the root's rest offset. Translations and scales stay as they are
  // (resized if already in use).
  void resize(int num_frames);

  std::span<glm::quat> rotations(int frame) {
    return {local_rotations.data() + static_cast<size_t>(frame) * num_joints(),
            static_cast<size_t>(num_joints())};
  }
  std::span<const glm::quat> rotations(int frame) const {
    return {local_rotations.data() + static_cast<size_t>(frame) * num_joints(),
            static_cast<size_t>(num_joints())};
  }
  // Joint j's local translation at a frame: the animated one when present, else the rest
  // offset (for the root: root_translations).
  glm::vec3 translation(int frame, int joint) const;
  glm::vec3 scale(int frame, int joint) const;

  // An empty string when sizes agree, every rotation is finite and unit length (1e-3) and
  // every translation, scale and rest offset is finite, otherwise what is wrong.
  std::string validate() const;
};

}  // namespace styleerd
