// Mirroring a clip left for right on its own skeleton: the motion as seen in a mirror, with
// each left joint playing its right partner's motion and the other way round (a raised left
// hand becomes a raised right hand, a left turn a right turn). Training uses it to double its
// data with the labels swapped (DatasetOptions::mirror).
//
// The world is reflected through the plane x = 0 (x -> -x), or through the plane normal to
// the axis along which the reference pose's left and right joints stand apart (a rig that
// faces +x at rest is mirrored z -> -z; below, m and "x" stand for that axis). A joint's frame is
// generally not the reflection of its partner's (bandai2's left arm points along +x, its right arm
// along -x, and its hips and chest are a quarter turn apart about the spine), so each joint j gets
// a fixed rotation r_j from a reference pose in which the body stands symmetric about x = 0:
//   r_j = conj(m(g_p(j))) * g_j
// where g are the reference pose's world rotations, p(j) the partner (j itself for the joints
// on the body's middle) and m(q) the reflected rotation (w, x, -y, -z). The mirrored clip's
// local rotations are then
//   root:  m(q_root) * r_root          others:  conj(r_parent) * m(q_p(j)) * r_j
// and its root translations reflected. World positions are then exactly the reflection of the
// partners' (whatever the reference), and the reference pose mirrors onto itself, so mirrored
// rotations stay in the data's own range. Each r_j within 20 degrees of a quarter-turn
// rotation (the axis conventions rigs are built with) is snapped to it.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "core/motion/clip.h"
#include "core/motion/result.h"

namespace styleerd {

struct MirrorMap {
  std::vector<int> partners;           // per joint: its other-side joint, or itself
  std::vector<glm::quat> corrections;  // per joint: r_j above
  int pairs = 0;                       // left/right pairs found
  int axis = 0;  // the world axis reflected (0 x, 1 y, 2 z): the reference pose's left-right
};

// Left/right partners by name (parse_joint_name: the same words but for the side, which is
// the other: "UpperArm_L"/"UpperArm_R", "LeftHand"/"RightHand", "lhand"/"rhand"); a sided
// joint the names do not pair takes the one unpaired joint of the other side that hangs from
// its parent's partner (chains numbered differently on the two sides), or an error
// naming the skeleton's joint that has a side but no partner, or whose partner's parent is not
// its parent's partner.
Result<std::vector<int>> mirror_partners(const Skeleton& skeleton);

// The map for `skeleton`, from `reference_pose` (local rotations, one per joint, in which the
// body stands symmetric: a rig's T-pose, or the model's canonical_pose, whose root faces +z
// with its left and right along x). Fails with a message naming the joint when the skeleton has no
// left/right pairs, or when a joint's rest offset does not mirror onto its partner's (within
// 15% of the bone and 1 cm, as real rigs are a little lopsided: the mirrored joints then land
// within about that of the partners' reflection): a skeleton whose two sides are not built
// alike.
Result<MirrorMap> mirror_map(const Skeleton& skeleton, std::span<const glm::quat> reference_pose);

// The mirrored clip (same skeleton, rate and frame count). Local translations, when the clip
// has them, are mirrored as the offsets are; local scales are taken from the partner.
Clip mirror_clip(const Clip& clip, const MirrorMap& map);

// A label with "left" and "right" swapped where they stand as words ("raise-up-left-hand" ->
// "raise-up-right-hand", "walk_turn_Right" -> "walk_turn_Left"); other labels unchanged.
std::string mirrored_label(const std::string& label);

}  // namespace styleerd
