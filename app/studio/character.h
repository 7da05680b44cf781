// Character: a clip prepared for display: world joint positions of every frame, computed once
// when the clip arrives, so drawing a frame is a lookup.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "core/motion/clip.h"
#include "core/motion/skinned_mesh.h"

namespace styleerd::studio {

constexpr int kHiddenJoint = -2;

struct Character {
  Clip clip;
  std::string path;              // file it came from, "" for generated clips
  std::vector<glm::vec3> world;  // [frame * num_joints + joint], metres
  // Parents for drawing: the skeleton's, except that joints above the display root are
  // hidden (kHiddenJoint) and the display root has no parent. The display root is the first
  // joint with two or more children (the hips): a chain of helpers above it, such as
  // bandai2's always-zero joint_Root, would otherwise draw a bone from the origin.
  std::vector<int> parents;
  int display_root = 0;
  float bone_radius_m = 0.03f;
  float size_m = 1.7f;  // largest extent of the first frame: frames the viewport, sizes the grid
  glm::vec3 offset_m{0.0f};  // added to every position when drawn (reference alignment)
  // Turns the clip's world upright for display (upright_rotation: a quarter turn about X for a
  // Z-up file, else identity); `world` and the mesh's pose are turned by it.
  glm::quat upright{1.0f, 0.0f, 0.0f, 0.0f};
  // The file's skinned mesh (glTF with a skin), or null (BVH, no skin, or it failed to load:
  // mesh_problem says why). Shared with characters on the same skeleton (the stylized clip).
  std::shared_ptr<const SkinnedMesh> mesh;
  std::string mesh_problem;

  bool empty() const { return clip.num_frames() == 0; }
  int num_frames() const { return clip.num_frames(); }
  // The frame shown at time t (seconds): frame k covers [k / fps, (k + 1) / fps); clamped,
  // or wrapped around the clip's length when `wrap`.
  int frame_at(double time_seconds, bool wrap) const;
  std::span<const glm::vec3> positions(int frame) const;
  glm::vec3 root_position(int frame) const;  // with offset_m
  // Bounds of every joint over the frame, with offset_m.
  void frame_bounds(int frame, glm::vec3& lo, glm::vec3& hi) const;
};

// Builds the display data for a clip (bone radius from the rest height), stood upright.
Character make_character(Clip clip, std::string path);

// Reads the skinned mesh of a character read from glTF (GltfReader::read_skinned_mesh) into
// c.mesh; on failure c.mesh stays null and c.mesh_problem names the file and the problem.
// Nothing happens for other sources or files without a skinned mesh.
void load_character_mesh(Character& c);

// Fills `skinning` with the mesh's skinning matrices at a frame (`joint_world` is scratch of
// num_joints entries), with the character's offset_m plus `offset` applied. Both buffers are
// resized, so they allocate only while they grow. False when c has no mesh that fits its
// skeleton.
bool pose_character_mesh(const Character& c, const SkinnedMesh& mesh, int frame, glm::vec3 offset,
                         std::vector<glm::mat4>& joint_world, std::vector<glm::mat4>& skinning);

}  // namespace styleerd::studio
