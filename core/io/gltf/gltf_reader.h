// glTF 2.0 reader for .gltf (embedded or external buffers) and .glb (see issue 2).
//
// Contract:
// - Skeleton: the joints of the skin (the first skin a node uses, else skin 0) plus the nodes
//   that connect them, rooted at their lowest common ancestor; with no skin, the whole node
//   tree that holds the animated nodes (or the first scene root). Parents before children:
//   node index order when that already holds, else depth-first. Unnamed nodes are called
//   "node_<index>"; a repeated name gets "_<index>" appended.
// - Rest pose from each node's TRS (or its matrix, decomposed). The world transform of the
//   nodes above the skeleton root (e.g. a Z-up "Armature") is folded into the root joint,
//   frame by frame when they are animated, so world positions match a glTF viewer.
// - One animation (ReadOptions::animation_index, default the first) sampled at frame k,
//   t = k / fps, from 0 to its last key: translation, rotation and scale channels under
//   LINEAR (slerp for rotations), STEP and CUBICSPLINE; rotation keys are normalized and
//   sign-aligned first; output rotations keep a continuous sign. A file without animations
//   gives one frame at rest. Morph-weight channels are ignored.
// - Units: glTF is metres; ReadOptions::metres_per_unit (0: 1) scales every translation.
// - ClipSource gets the parsed document (gltf_document) and each joint's node index
//   (gltf_joint_nodes), which GltfWriter uses to write meshes, materials and skins back.
// - Every problem (unreadable or truncated file, bad JSON, no nodes, node cycles, accessors
//   out of range, bad samplers, unsupported interpolation, absurd durations) is an Error that
//   starts with the path; nothing is allocated from a count before it is bounds-checked.
#pragma once

#include <string>
#include <vector>

#include "core/io/motion_file.h"
#include "core/motion/skinned_mesh.h"

namespace styleerd {

class GltfReader {
 public:
  static Result<Clip> read_file(const std::string& path, const ReadOptions& options = {});
  // Every animation's name, in file order; unnamed ones are "animation_<index>".
  static Result<std::vector<std::string>> animation_names(const std::string& path);
  // The skinned mesh of a clip this reader read (from the document it carries, not the file):
  // every triangle primitive of every mesh on a node with the skeleton's skin, with its
  // base colour and base-colour texture (decoded to RGBA). Lengths in metres (times
  // ClipSource::metres_per_unit). An empty mesh, not an error, when no node is skinned.
  // Errors start with the path: missing JOINTS_0/WEIGHTS_0, accessors out of range, joints
  // past the skin, an image that cannot be decoded, a clip that carries no document.
  static Result<SkinnedMesh> read_skinned_mesh(const Clip& clip);
};

}  // namespace styleerd
