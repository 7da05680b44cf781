// Finding the humanoid in a skeleton: which joint is the hips, the chest, each arm and leg
// joint, by names, hierarchy and rest pose, and refusing skeletons that are not humanoid
// bipeds. Used by match_joints() / Retargeter (retarget.h) and by `styleerd map`.
//
// Contract:
// - Roles are the model (bandai2) joints: Hips, Spine, Chest, Neck, Head, Shoulder/UpperArm/
//   LowerArm/Hand and UpperLeg/LowerLeg/Foot/Toes on each side (_L, _R).
// - find_humanoid_roles() reads names only for what they say reliably: a hand (hand, wrist),
//   a foot (foot, ankle), toes (toe, ball), the head and sides (Left/L/l/.L/_l/...), after
//   dropping namespaces ("mixamorig7:", "Armature|") and splitting at separators and case
//   changes, the same way for every vendor. Twist, roll, share, IK, end and helper joints are
//   never chosen. Everything else comes from the hierarchy: the hips are where the legs and
//   the spine part, the chest where the arms meet, each limb joint is the joint that moves
//   the next bone up from the hand or foot (zero-length helpers skipped, Rigify-style
//   ".001" segments folded into their first part). Where names say nothing (generic glTF
//   rigs), the legs are the chains below the hips whose bones go down, the arms the two
//   branches of the first spine joint that splits in three, and left is told from the facing
//   direction (toes forward, else +Z for Y-up and -Y for Z-up rigs).
// - Spine, Neck, Shoulder and Toes may be missing (-1): the retargeter synthesizes them from
//   the rig's geometry and never writes them back. Every other role is required.
// - A skeleton that is not a humanoid biped gets an Error "not a humanoid biped: <why>":
//   fewer than 15 joints, no two legs or arms or no head, legs not below the spine (an animal
//   on four legs), arms reaching down to the feet. Only the pose's shape is used, so a rest
//   pose lying on its side or Z-up is fine.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/motion/clip.h"
#include "core/motion/joint_map.h"
#include "core/motion/result.h"
#include "core/motion/skeleton.h"

namespace styleerd {

enum HumanoidRole : int {
  kRoleHips,
  kRoleSpine,
  kRoleChest,
  kRoleNeck,
  kRoleHead,
  kRoleShoulderL,
  kRoleUpperArmL,
  kRoleLowerArmL,
  kRoleHandL,
  kRoleShoulderR,
  kRoleUpperArmR,
  kRoleLowerArmR,
  kRoleHandR,
  kRoleUpperLegL,
  kRoleLowerLegL,
  kRoleFootL,
  kRoleToesL,
  kRoleUpperLegR,
  kRoleLowerLegR,
  kRoleFootR,
  kRoleToesR,
  kNumHumanoidRoles
};

// The model joint name of a role ("UpperArm_L").
const char* humanoid_role_name(int role);
// Spine, Neck, Shoulder_L/R and Toes_L/R: synthesized when the rig has none.
bool humanoid_role_optional(int role);

// How a role's source joint was chosen.
enum class MatchMethod {
  kName,         // its name says what it is (LeftHand, thigh_l, CC_Base_Head)
  kStructure,    // the hierarchy and rest pose (the joint where the arms meet, ...)
  kGiven,        // a joint map file
  kSynthesized,  // the rig has none; made from the rig's geometry, never written back
  kUndriven,     // a model joint no role covers and no map drives
};
const char* match_method_name(MatchMethod method);  // "name", "structure", ...

using RoleJoints = std::array<int, kNumHumanoidRoles>;  // joint index per role, -1 if none

struct HumanoidRoles {
  RoleJoints joint;
  std::array<MatchMethod, kNumHumanoidRoles> method;
};

// The roles of a skeleton (see the contract), or "not a humanoid biped: <why>". When the rest
// pose is refused and `pose` (a clip on the skeleton) is given, its first frame is tried: some
// rest poses say nothing of the body (bandai2's bones all lie along X at rest).
Result<HumanoidRoles> find_humanoid_roles(const Skeleton& skeleton, const Clip* pose = nullptr);
// The same for the model skeleton, whose names are trusted: no check of the rest pose's shape.
Result<HumanoidRoles> find_model_roles(const Skeleton& model);

// One line of a mapping: a model joint, the source joint that drives it and how it was
// chosen. For a synthesized joint `source_joint` is empty and `detail` says from what.
struct JointMatch {
  std::string model_joint;
  std::string source_joint;
  MatchMethod method = MatchMethod::kUndriven;
  std::string detail;
};

struct HumanoidMatch {
  JointMap map;                    // real source joints only (what --save-map writes)
  std::vector<JointMatch> joints;  // every model joint, in model order
};

// Matches source joints to the model's. Entries of `overrides` win (an empty source name
// gives the model joint no source joint: an optional role is synthesized, any other model
// joint undriven); they must name joints that exist in both skeletons. With overrides
// covering every required role, a skeleton the finder refuses is still mapped.
// `pose`: a clip on the source skeleton, for find_humanoid_roles.
Result<HumanoidMatch> match_humanoid(const Skeleton& source, const Skeleton& model,
                                     const JointMap* overrides = nullptr,
                                     const Clip* pose = nullptr);

// Assignments the matcher accepts but no body has, one sentence each (empty: none), for the
// editor's Mapping panel and `styleerd map` to show beside a map that is used anyway:
// - a model joint whose source joint is not below the source joint of its nearest driven
//   model ancestor (Chest = LeftShoulder puts the neck and the right arm outside the chest);
// - one source joint driving two model joints.
// Synthesized and undriven model joints are skipped; `joints` is HumanoidMatch::joints.
std::vector<std::string> anatomy_warnings(const Skeleton& model, const Skeleton& source,
                                          const std::vector<JointMatch>& joints);

}  // namespace styleerd
