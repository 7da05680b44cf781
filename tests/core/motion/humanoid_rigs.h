// The rig conventions users bring (Mixamo, Reallusion CC3/CC4, the Unreal mannequin, VRM,
// Rigify, HumanIK, Rokoko, Xsens, Perception Neuron, CMU/cgspeed, generic glTF), written here
// from their published naming schemes onto one made-up body (T-pose, metres), and a short
// synthetic walk for any of them. No file of any vendor is copied.
#pragma once

#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "core/motion/clip.h"
#include "core/motion/skeleton.h"

namespace styleerd::test {

// Parts of the body a rig may have. Side parts are named with side 0 = left, 1 = right.
enum class Part {
  kRoot,  // above the hips (RL_BoneRoot, root, Reference)
  kHips,
  kPelvis,  // a child of the hips holding the legs (CC3)
  kSpine,   // index 0..spine_count-1 bottom up; the last is where the arms meet
  kNeck,    // index 0..neck_count-1
  kHead,
  kHeadEnd,
  kEye,  // sided, under the head
  kClavicle,
  kUpperArm,
  kUpperArmTwist,
  kForeArm,
  kForeArmTwist,
  kHand,
  kFinger,  // index 1..2
  kThigh,
  kThighTwist,
  kCalf,
  kCalfTwist,
  kFoot,
  kToe,
  kToeEnd,
  kIkFoot,  // sided IK targets under the root (Unreal)
};

struct RigSpec {
  // Name of a part ("" = the rig does not have it). `side` 0 left, 1 right, -1 unsided;
  // `index` for spine, neck and fingers.
  std::function<std::string(Part part, int side, int index)> name;
  int spine_count = 3;
  int neck_count = 1;
  bool segments = false;  // Rigify: upper arm, forearm, thigh and shin in two parts (".001")
  bool z_up = false;      // Z up, facing -Y (Reallusion, Unreal, Blender exports)
};

struct Rig {
  Skeleton skeleton;
  std::vector<Part> part;  // per joint
  std::vector<int> side;   // per joint: 0 left, 1 right, -1 centre
  glm::vec3 up, forward;   // world axes
};

// Builds the rig: hips 0.95 m high, facing +Z (or -Y when z_up), left = +X.
inline Rig build_rig(const RigSpec& spec) {
  Rig rig;
  Skeleton& s = rig.skeleton;
  rig.up = spec.z_up ? glm::vec3(0, 0, 1) : glm::vec3(0, 1, 0);
  rig.forward = spec.z_up ? glm::vec3(0, -1, 0) : glm::vec3(0, 0, 1);
  Part current = Part::kRoot;
  int current_side = -1;
  // Y-up offsets turned into the rig's frame.
  const glm::quat frame =
      spec.z_up ? glm::angleAxis(1.5707964f, glm::vec3(1, 0, 0)) : glm::quat(1, 0, 0, 0);
  auto add = [&](const std::string& name, int parent, glm::vec3 offset_y_up) {
    rig.part.push_back(current);
    rig.side.push_back(current_side);
    return s.add_joint(name, parent, frame * offset_y_up);
  };
  auto as = [&](Part part, int side) {
    current = part;
    current_side = side;
  };
  int parent = kNoParent;
  if (std::string root = spec.name(Part::kRoot, -1, 0); !root.empty()) {
    parent = add(root, kNoParent, {0, 0, 0});
  }
  const int root = parent;
  as(Part::kHips, -1);
  const int hips = add(spec.name(Part::kHips, -1, 0), parent, {0, 0.95f, 0});
  int leg_parent = hips;
  if (std::string pelvis = spec.name(Part::kPelvis, -1, 0); !pelvis.empty()) {
    as(Part::kPelvis, -1);
    leg_parent = add(pelvis, hips, {0, -0.02f, 0});
  }
  // Spine: 0.45 m from hips to the chest top, split evenly.
  int chest = hips;
  for (int i = 0; i < spec.spine_count; ++i) {
    as(Part::kSpine, -1);
    chest = add(spec.name(Part::kSpine, -1, i), chest,
                {0, i == 0 ? 0.08f : 0.37f / std::max(1, spec.spine_count - 1), 0.0f});
  }
  int top = chest;
  for (int i = 0; i < spec.neck_count; ++i) {
    as(Part::kNeck, -1);
    top = add(spec.name(Part::kNeck, -1, i), top, {0, i == 0 ? 0.12f : 0.05f, 0.01f});
  }
  as(Part::kHead, -1);
  const int head = add(spec.name(Part::kHead, -1, 0), top, {0, spec.neck_count ? 0.06f : 0.2f, 0});
  if (std::string end = spec.name(Part::kHeadEnd, -1, 0); !end.empty()) {
    as(Part::kHeadEnd, -1);
    add(end, head, {0, 0.2f, 0});
  }
  for (int side = 0; side < 2; ++side) {
    if (std::string eye = spec.name(Part::kEye, side, 0); !eye.empty()) {
      as(Part::kEye, side);
      add(eye, head, {side == 0 ? 0.03f : -0.03f, 0.07f, 0.08f});
    }
  }
  // A limb part, optionally in two collinear segments, with an optional twist sibling.
  auto limb = [&](Part part, Part twist, int side, int from, glm::vec3 offset, glm::vec3 next) {
    const std::string name = spec.name(part, side, 0);
    as(part, side);
    int j = add(name, from, offset);
    if (std::string t = spec.name(twist, side, 0); !t.empty()) {
      as(twist, side);
      add(t, j, next * 0.5f);
      as(part, side);
    }
    if (spec.segments) {
      as(twist, side);  // the second segment: turned by nothing in the walk
      j = add(name + ".001", j, next * 0.5f);
    }
    return j;
  };
  for (int side = 0; side < 2; ++side) {
    const float x = side == 0 ? 1.0f : -1.0f;
    int arm_parent = chest;
    glm::vec3 shoulder_offset{0.17f * x, 0.02f, 0};
    if (std::string c = spec.name(Part::kClavicle, side, 0); !c.empty()) {
      as(Part::kClavicle, side);
      arm_parent = add(c, chest, {0.03f * x, 0.0f, 0.02f});
      shoulder_offset = {0.14f * x, 0.02f, -0.02f};
    }
    const glm::vec3 upper{0.28f * x, 0, 0}, fore{0.25f * x, 0, 0};
    const int up =
        limb(Part::kUpperArm, Part::kUpperArmTwist, side, arm_parent, shoulder_offset, upper);
    const int lo = limb(Part::kForeArm, Part::kForeArmTwist, side, up,
                        spec.segments ? upper * 0.5f : upper, fore);
    as(Part::kHand, side);
    const int hand = add(spec.name(Part::kHand, side, 0), lo, spec.segments ? fore * 0.5f : fore);
    int finger = hand;
    for (int i = 1; i <= 2; ++i) {
      if (std::string f = spec.name(Part::kFinger, side, i); !f.empty()) {
        as(Part::kFinger, side);
        finger = add(f, finger, {(i == 1 ? 0.09f : 0.03f) * x, 0, 0.01f});
      }
    }
  }
  for (int side = 0; side < 2; ++side) {
    const float x = side == 0 ? 1.0f : -1.0f;
    const glm::vec3 thigh{0, -0.44f, 0}, shin{0, -0.42f, -0.02f};
    const int up =
        limb(Part::kThigh, Part::kThighTwist, side, leg_parent,
             leg_parent == hips ? glm::vec3(0.09f * x, -0.05f, 0) : glm::vec3(0.09f * x, -0.03f, 0),
             thigh);
    const int knee =
        limb(Part::kCalf, Part::kCalfTwist, side, up, spec.segments ? thigh * 0.5f : thigh, shin);
    as(Part::kFoot, side);
    const int foot = add(spec.name(Part::kFoot, side, 0), knee, spec.segments ? shin * 0.5f : shin);
    if (std::string toe = spec.name(Part::kToe, side, 0); !toe.empty()) {
      as(Part::kToe, side);
      const int t = add(toe, foot, {0, -0.06f, 0.13f});
      if (std::string end = spec.name(Part::kToeEnd, side, 0); !end.empty()) {
        as(Part::kToeEnd, side);
        add(end, t, {0, 0, 0.06f});
      }
    } else {
      // The BVH End Site of a toe-less foot points at the tip of the foot.
      s.end_sites[foot] = frame * glm::vec3(0, -0.07f, 0.15f);
    }
    if (std::string ik = spec.name(Part::kIkFoot, side, 0); !ik.empty() && root >= 0) {
      as(Part::kIkFoot, side);
      add(ik, root, {0.1f * x, 0.05f, 0.05f});
    }
  }
  return rig;
}

// A short walk on a rig, made by turning joints about world axes (so it means the same on
// every rest convention): thighs swing forward and back in opposition, knees bend on the
// back swing, arms hang and counter-swing, the spine sways, the root moves forward 1.2 m/s
// and bobs.
inline Clip walk_clip(const Rig& rig, int frames = 30, double fps = 30.0) {
  const Skeleton& skeleton = rig.skeleton;
  const glm::vec3 up = rig.up, forward = rig.forward;
  Clip clip;
  clip.name = "walk";
  clip.skeleton = skeleton;
  clip.fps = fps;
  clip.resize(frames);
  const int n = skeleton.num_joints();
  const glm::vec3 left = glm::cross(up, forward);
  std::vector<glm::quat> rest_world(n), delta(n);
  for (int j = 0; j < n; ++j) {
    const int p = skeleton.parents[j];
    rest_world[j] =
        p >= 0 ? rest_world[p] * skeleton.rest_rotations[j] : skeleton.rest_rotations[j];
  }
  for (int f = 0; f < frames; ++f) {
    const float phase = static_cast<float>(2.0 * 3.14159265 * f / fps);  // one stride a second
    std::span<glm::quat> local = clip.rotations(f);
    for (int j = 0; j < n; ++j) {
      const int p = skeleton.parents[j];
      const float side = rig.side[j] == 0 ? 1.0f : (rig.side[j] == 1 ? -1.0f : 0.0f);
      glm::quat swing(1, 0, 0, 0);
      switch (rig.part[j]) {
        case Part::kThigh:  // forward swing: the foot moves along +forward, a turn about -left
          swing = glm::angleAxis(0.4f * side * std::sin(phase), -left);
          break;
        case Part::kCalf:
          swing = glm::angleAxis(0.5f * std::max(0.0f, side * -std::sin(phase)), left);
          break;
        case Part::kUpperArm:
          swing = glm::angleAxis(-0.3f * side * std::sin(phase), -left) *
                  glm::angleAxis(-1.2f * side, forward);  // arms down from the T-pose
          break;
        case Part::kSpine:
          swing = glm::angleAxis(0.05f * std::sin(phase), up);
          break;
        default:
          break;
      }
      delta[j] = p >= 0 ? delta[p] * swing : swing;
      const glm::quat world = delta[j] * rest_world[j];
      const glm::quat parent_world = p >= 0 ? delta[p] * rest_world[p] : glm::quat(1, 0, 0, 0);
      local[j] = glm::normalize(glm::conjugate(parent_world) * world);
    }
    clip.root_translations[f] = skeleton.rest_offsets[0] +
                                forward * (1.2f * static_cast<float>(f / fps)) +
                                up * (0.02f * std::cos(2 * phase));
  }
  return clip;
}

}  // namespace styleerd::test

namespace styleerd::test {

// "Left"/"Right" words for a side.
inline std::string side_word(int side) { return side == 0 ? "Left" : "Right"; }

// Mixamo (X Bot): any "mixamorigN:" prefix or none, eyes, HeadTop_End, fingers, toe ends.
inline RigSpec mixamo_spec(const std::string& prefix) {
  RigSpec spec;
  spec.spine_count = 3;
  spec.name = [prefix](Part part, int side, int index) -> std::string {
    const std::string s = side >= 0 ? side_word(side) : "";
    switch (part) {
      case Part::kHips:
        return prefix + "Hips";
      case Part::kSpine:
        return prefix + (index == 0 ? "Spine" : "Spine" + std::to_string(index));
      case Part::kNeck:
        return prefix + "Neck";
      case Part::kHead:
        return prefix + "Head";
      case Part::kHeadEnd:
        return prefix + "HeadTop_End";
      case Part::kEye:
        return prefix + s + "Eye";
      case Part::kClavicle:
        return prefix + s + "Shoulder";
      case Part::kUpperArm:
        return prefix + s + "Arm";
      case Part::kForeArm:
        return prefix + s + "ForeArm";
      case Part::kHand:
        return prefix + s + "Hand";
      case Part::kFinger:
        return prefix + s + "HandIndex" + std::to_string(index);
      case Part::kThigh:
        return prefix + s + "UpLeg";
      case Part::kCalf:
        return prefix + s + "Leg";
      case Part::kFoot:
        return prefix + s + "Foot";
      case Part::kToe:
        return prefix + s + "ToeBase";
      case Part::kToeEnd:
        return prefix + s + "Toe_End";
      default:
        return "";
    }
  };
  return spec;
}

// Reallusion CC3/CC4: CC_Base_* with a bone root, hip and pelvis, twist and share bones, Z up.
inline RigSpec reallusion_spec(bool cc4) {
  RigSpec spec;
  spec.spine_count = 3;
  spec.neck_count = 2;
  spec.z_up = true;
  spec.name = [cc4](Part part, int side, int index) -> std::string {
    const std::string p = "CC_Base_";
    const std::string s = side == 0 ? "L_" : "R_";
    switch (part) {
      case Part::kRoot:
        return cc4 ? "RL_BoneRoot" : "CC_Base_BoneRoot";
      case Part::kHips:
        return p + "Hip";
      case Part::kPelvis:
        return p + "Pelvis";
      case Part::kSpine:
        return index == 0 ? p + "Waist" : p + "Spine0" + std::to_string(index);
      case Part::kNeck:
        return p + "NeckTwist0" + std::to_string(index + 1);
      case Part::kHead:
        return p + "Head";
      case Part::kEye:
        return p + s + "Eye";
      case Part::kClavicle:
        return p + s + "Clavicle";
      case Part::kUpperArm:
        return p + s + "Upperarm";
      case Part::kUpperArmTwist:
        return p + s + "UpperarmTwist01";
      case Part::kForeArm:
        return p + s + "Forearm";
      case Part::kForeArmTwist:
        return p + s + "ElbowShareBone";
      case Part::kHand:
        return p + s + "Hand";
      case Part::kFinger:
        return p + s + "Index" + std::to_string(index);
      case Part::kThigh:
        return p + s + "Thigh";
      case Part::kThighTwist:
        return p + s + "ThighTwist01";
      case Part::kCalf:
        return p + s + "Calf";
      case Part::kCalfTwist:
        return p + s + "KneeShareBone";
      case Part::kFoot:
        return p + s + "Foot";
      case Part::kToe:
        return p + s + "ToeBase";
      case Part::kToeEnd:
        return p + s + "BigToe1";
      default:
        return "";
    }
  };
  return spec;
}

// The Unreal mannequin: root, pelvis, spine_01..05, neck_01/02, twist bones, IK bones, Z up.
inline RigSpec unreal_spec() {
  RigSpec spec;
  spec.spine_count = 5;
  spec.neck_count = 2;
  spec.z_up = true;
  spec.name = [](Part part, int side, int index) -> std::string {
    const std::string s = side == 0 ? "_l" : "_r";
    switch (part) {
      case Part::kRoot:
        return "root";
      case Part::kHips:
        return "pelvis";
      case Part::kSpine:
        return "spine_0" + std::to_string(index + 1);
      case Part::kNeck:
        return "neck_0" + std::to_string(index + 1);
      case Part::kHead:
        return "head";
      case Part::kClavicle:
        return "clavicle" + s;
      case Part::kUpperArm:
        return "upperarm" + s;
      case Part::kUpperArmTwist:
        return "upperarm_twist_01" + s;
      case Part::kForeArm:
        return "lowerarm" + s;
      case Part::kForeArmTwist:
        return "lowerarm_twist_01" + s;
      case Part::kHand:
        return "hand" + s;
      case Part::kFinger:
        return "index_0" + std::to_string(index) + s;
      case Part::kThigh:
        return "thigh" + s;
      case Part::kThighTwist:
        return "thigh_twist_01" + s;
      case Part::kCalf:
        return "calf" + s;
      case Part::kCalfTwist:
        return "calf_twist_01" + s;
      case Part::kFoot:
        return "foot" + s;
      case Part::kToe:
        return "ball" + s;
      case Part::kIkFoot:
        return "ik_foot" + s;
      default:
        return "";
    }
  };
  return spec;
}

// VRM / Unity humanoid: J_Bip_C_*, J_Bip_L_*, an upper chest.
inline RigSpec vrm_spec() {
  RigSpec spec;
  spec.spine_count = 3;
  spec.name = [](Part part, int side, int index) -> std::string {
    const std::string s = side == 0 ? "J_Bip_L_" : "J_Bip_R_";
    switch (part) {
      case Part::kHips:
        return "J_Bip_C_Hips";
      case Part::kSpine:
        return index == 0 ? "J_Bip_C_Spine" : (index == 1 ? "J_Bip_C_Chest" : "J_Bip_C_UpperChest");
      case Part::kNeck:
        return "J_Bip_C_Neck";
      case Part::kHead:
        return "J_Bip_C_Head";
      case Part::kEye:
        return side == 0 ? "J_Adj_L_FaceEye" : "J_Adj_R_FaceEye";
      case Part::kClavicle:
        return s + "Shoulder";
      case Part::kUpperArm:
        return s + "UpperArm";
      case Part::kForeArm:
        return s + "LowerArm";
      case Part::kHand:
        return s + "Hand";
      case Part::kFinger:
        return s + "Index" + std::to_string(index);
      case Part::kThigh:
        return s + "UpperLeg";
      case Part::kCalf:
        return s + "LowerLeg";
      case Part::kFoot:
        return s + "Foot";
      case Part::kToe:
        return s + "ToeBase";
      default:
        return "";
    }
  };
  return spec;
}

// Blender Rigify deform bones: DEF-spine (the hips) .. DEF-spine.006 (the head, no "head" in
// its name), limbs in two segments (DEF-upper_arm.L, DEF-upper_arm.L.001), Z up.
inline RigSpec rigify_spec() {
  RigSpec spec;
  spec.spine_count = 3;
  spec.neck_count = 2;
  spec.segments = true;
  spec.z_up = true;
  spec.name = [](Part part, int side, int index) -> std::string {
    const std::string s = side == 0 ? ".L" : ".R";
    switch (part) {
      case Part::kHips:
        return "DEF-spine";
      case Part::kSpine:
        return "DEF-spine.00" + std::to_string(index + 1);
      case Part::kNeck:
        return "DEF-spine.00" + std::to_string(index + 4);
      case Part::kHead:
        return "DEF-spine.006";
      case Part::kClavicle:
        return "DEF-shoulder" + s;
      case Part::kUpperArm:
        return "DEF-upper_arm" + s;
      case Part::kForeArm:
        return "DEF-forearm" + s;
      case Part::kHand:
        return "DEF-hand" + s;
      case Part::kThigh:
        return "DEF-thigh" + s;
      case Part::kCalf:
        return "DEF-shin" + s;
      case Part::kFoot:
        return "DEF-foot" + s;
      case Part::kToe:
        return "DEF-toe" + s;
      default:
        return "";
    }
  };
  return spec;
}

// MotionBuilder HumanIK: Character1_ prefix, a Reference root, roll bones.
inline RigSpec humanik_spec() {
  RigSpec spec;
  spec.spine_count = 4;
  spec.name = [](Part part, int side, int index) -> std::string {
    const std::string p = "Character1_";
    const std::string s = side >= 0 ? side_word(side) : "";
    switch (part) {
      case Part::kRoot:
        return p + "Reference";
      case Part::kHips:
        return p + "Hips";
      case Part::kSpine:
        return p + (index == 0 ? "Spine" : "Spine" + std::to_string(index));
      case Part::kNeck:
        return p + "Neck";
      case Part::kHead:
        return p + "Head";
      case Part::kClavicle:
        return p + s + "Shoulder";
      case Part::kUpperArm:
        return p + s + "Arm";
      case Part::kUpperArmTwist:
        return p + s + "ArmRoll";
      case Part::kForeArm:
        return p + s + "ForeArm";
      case Part::kForeArmTwist:
        return p + s + "ForeArmRoll";
      case Part::kHand:
        return p + s + "Hand";
      case Part::kThigh:
        return p + s + "UpLeg";
      case Part::kThighTwist:
        return p + s + "UpLegRoll";
      case Part::kCalf:
        return p + s + "Leg";
      case Part::kCalfTwist:
        return p + s + "LegRoll";
      case Part::kFoot:
        return p + s + "Foot";
      case Part::kToe:
        return p + s + "ToeBase";
      default:
        return "";
    }
  };
  return spec;
}

// Rokoko: Thigh/Shin, four spine joints, toe ends.
inline RigSpec rokoko_spec() {
  RigSpec spec;
  spec.spine_count = 4;
  spec.name = [](Part part, int side, int index) -> std::string {
    const std::string s = side >= 0 ? side_word(side) : "";
    switch (part) {
      case Part::kHips:
        return "Hips";
      case Part::kSpine:
        return "Spine" + std::to_string(index + 1);
      case Part::kNeck:
        return "Neck";
      case Part::kHead:
        return "Head";
      case Part::kClavicle:
        return s + "Shoulder";
      case Part::kUpperArm:
        return s + "Arm";
      case Part::kForeArm:
        return s + "ForeArm";
      case Part::kHand:
        return s + "Hand";
      case Part::kThigh:
        return s + "Thigh";
      case Part::kCalf:
        return s + "Shin";
      case Part::kFoot:
        return s + "Foot";
      case Part::kToe:
        return s + "Toe";
      case Part::kToeEnd:
        return s + "ToeEnd";
      default:
        return "";
    }
  };
  return spec;
}

// Xsens MVN segments: Pelvis, L5, L3, T12, T8 (vertebrae, not sides), UpperLeg/LowerLeg.
inline RigSpec xsens_spec() {
  RigSpec spec;
  spec.spine_count = 4;
  spec.name = [](Part part, int side, int index) -> std::string {
    const std::string s = side >= 0 ? side_word(side) : "";
    static const char* const kSpine[] = {"L5", "L3", "T12", "T8"};
    switch (part) {
      case Part::kHips:
        return "Pelvis";
      case Part::kSpine:
        return kSpine[index];
      case Part::kNeck:
        return "Neck";
      case Part::kHead:
        return "Head";
      case Part::kClavicle:
        return s + "Shoulder";
      case Part::kUpperArm:
        return s + "UpperArm";
      case Part::kForeArm:
        return s + "ForeArm";
      case Part::kHand:
        return s + "Hand";
      case Part::kThigh:
        return s + "UpperLeg";
      case Part::kCalf:
        return s + "LowerLeg";
      case Part::kFoot:
        return s + "Foot";
      case Part::kToe:
        return s + "Toe";
      default:
        return "";
    }
  };
  return spec;
}

// Perception Neuron BVH: no toes (the foot ends in an End Site), InHand finger roots.
inline RigSpec neuron_spec() {
  RigSpec spec;
  spec.spine_count = 4;
  spec.name = [](Part part, int side, int index) -> std::string {
    const std::string s = side >= 0 ? side_word(side) : "";
    switch (part) {
      case Part::kHips:
        return "Hips";
      case Part::kSpine:
        return index == 0 ? "Spine" : "Spine" + std::to_string(index);
      case Part::kNeck:
        return "Neck";
      case Part::kHead:
        return "Head";
      case Part::kClavicle:
        return s + "Shoulder";
      case Part::kUpperArm:
        return s + "Arm";
      case Part::kForeArm:
        return s + "ForeArm";
      case Part::kHand:
        return s + "Hand";
      case Part::kFinger:
        return index == 1 ? s + "InHandIndex" : s + "HandIndex1";
      case Part::kThigh:
        return s + "UpLeg";
      case Part::kCalf:
        return s + "Leg";
      case Part::kFoot:
        return s + "Foot";
      default:
        return "";
    }
  };
  return spec;
}

// cgspeed's CMU conversion without toes and without a neck (Hips, Chest, Chest2, LeftCollar,
// LeftShoulder, LeftElbow, LeftWrist, LeftHip, LeftKnee, LeftAnkle, Head).
inline RigSpec cgspeed_no_toes_spec() {
  RigSpec spec;
  spec.spine_count = 2;
  spec.neck_count = 0;
  spec.name = [](Part part, int side, int index) -> std::string {
    const std::string s = side >= 0 ? side_word(side) : "";
    switch (part) {
      case Part::kHips:
        return "Hips";
      case Part::kSpine:
        return index == 0 ? "Chest" : "Chest2";
      case Part::kHead:
        return "Head";
      case Part::kClavicle:
        return s + "Collar";
      case Part::kUpperArm:
        return s + "Shoulder";
      case Part::kForeArm:
        return s + "Elbow";
      case Part::kHand:
        return s + "Wrist";
      case Part::kThigh:
        return s + "Hip";
      case Part::kCalf:
        return s + "Knee";
      case Part::kFoot:
        return s + "Ankle";
      default:
        return "";
    }
  };
  return spec;
}

// Names that say nothing (joint_0, joint_1, ...): hierarchy and rest pose only, one spine
// joint, no clavicles.
inline RigSpec nameless_spec() {
  RigSpec spec;
  spec.spine_count = 1;
  auto counter = std::make_shared<int>(0);
  spec.name = [counter](Part part, int, int) -> std::string {
    switch (part) {
      case Part::kRoot:
      case Part::kPelvis:
      case Part::kHeadEnd:
      case Part::kEye:
      case Part::kClavicle:
      case Part::kUpperArmTwist:
      case Part::kForeArmTwist:
      case Part::kThighTwist:
      case Part::kCalfTwist:
      case Part::kToeEnd:
      case Part::kIkFoot:
      case Part::kFinger:
        return "";
      default:
        return "joint_" + std::to_string((*counter)++);
    }
  };
  return spec;
}

// A four-legged animal standing at rest: the spine runs level along +Z, back legs hang from
// the hips, front legs from the chest, a tail goes back. Names in the Khronos Fox's scheme
// (b_Hip_01, b_LeftUpperArm_09, ...) or human names on all fours.
inline Skeleton quadruped_skeleton(bool human_names) {
  auto nm = [&](const std::string& fox, const std::string& human) {
    return human_names ? human : fox;
  };
  Skeleton s;
  const int root = s.add_joint(nm("b_Root_00", "Root"), kNoParent, {0, 0, 0});
  const int hips = s.add_joint(nm("b_Hip_01", "Hips"), root, {0, 0.6f, 0});
  const int spine = s.add_joint(nm("b_Spine01_02", "Spine"), hips, {0, 0.02f, 0.25f});
  const int chest = s.add_joint(nm("b_Spine02_03", "Chest"), spine, {0, 0.01f, 0.25f});
  const int neck = s.add_joint(nm("b_Neck_04", "Neck"), chest, {0, 0.12f, 0.12f});
  s.add_joint(nm("b_Head_05", "Head"), neck, {0, 0.1f, 0.12f});
  for (int side = 0; side < 2; ++side) {
    const float x = side == 0 ? 1.0f : -1.0f;
    const std::string sw = side == 0 ? "Left" : "Right";
    const int up =
        s.add_joint(nm("b_" + sw + "UpperArm_0" + std::to_string(6 + 3 * side), sw + "Arm"), chest,
                    {0.1f * x, -0.05f, 0});
    const int fore =
        s.add_joint(nm("b_" + sw + "ForeArm_0" + std::to_string(7 + 3 * side), sw + "ForeArm"), up,
                    {0, -0.25f, 0});
    s.add_joint(nm("b_" + sw + "Hand_0" + std::to_string(8 + 3 * side), sw + "Hand"), fore,
                {0, -0.28f, 0.02f});
  }
  const int tail = s.add_joint(nm("b_Tail01_012", "Tail"), hips, {0, 0, -0.2f});
  s.add_joint(nm("b_Tail02_013", "Tail1"), tail, {0, -0.05f, -0.2f});
  for (int side = 0; side < 2; ++side) {
    const float x = side == 0 ? 1.0f : -1.0f;
    const std::string sw = side == 0 ? "Left" : "Right";
    const int l1 =
        s.add_joint(nm("b_" + sw + "Leg01_0" + std::to_string(15 + 4 * side), sw + "UpLeg"), hips,
                    {0.1f * x, -0.05f, 0});
    const int l2 =
        s.add_joint(nm("b_" + sw + "Leg02_0" + std::to_string(16 + 4 * side), sw + "Leg"), l1,
                    {0, -0.25f, -0.05f});
    const int f1 =
        s.add_joint(nm("b_" + sw + "Foot01_0" + std::to_string(17 + 4 * side), sw + "Foot"), l2,
                    {0, -0.25f, 0});
    s.add_joint(nm("b_" + sw + "Foot02_0" + std::to_string(18 + 4 * side), sw + "ToeBase"), f1,
                {0, -0.05f, 0.05f});
  }
  return s;
}

// Every convention above by the name the tests and tests/tools/rig_walks print.
struct Convention {
  const char* name;
  RigSpec spec;
};

inline std::vector<Convention> conventions() {
  return {{"Mixamo", mixamo_spec("mixamorig:")},
          {"Mixamo without prefix", mixamo_spec("")},
          {"Reallusion CC3", reallusion_spec(false)},
          {"Reallusion CC4", reallusion_spec(true)},
          {"Unreal mannequin", unreal_spec()},
          {"VRM", vrm_spec()},
          {"Rigify", rigify_spec()},
          {"HumanIK", humanik_spec()},
          {"Rokoko", rokoko_spec()},
          {"Xsens", xsens_spec()},
          {"Perception Neuron", neuron_spec()},
          {"cgspeed without toes or neck", cgspeed_no_toes_spec()},
          {"nameless", nameless_spec()}};
}

}  // namespace styleerd::test
