// Retargeting between a humanoid source skeleton and the model skeleton, both ways.
//
// Contract:
// - JointMap (joint_map.h) names, for each model joint, the source joint that drives it; its
//   JSON file is read and written by core/io/joint_map_file.h, for the CLI (--map) and the
//   editor.
// - match_joints() finds the map by names, hierarchy and rest pose (humanoid_match.h, which
//   also refuses what is not a humanoid biped); entries of `overrides` win. It fails with an
//   Error naming every required model joint it could not find.
// - Model joints the rig lacks (Spine, Neck, Shoulder_L/R, Toes_L/R) are synthesized from the
//   rig's geometry: a spine or neck turns halfway between the joints around it, a clavicle
//   rides on the chest, toes sit ahead of the foot (along its BVH End Site, else the body's
//   forward direction) and turn with it. They are never written back.
// - Rotations are retargeted in world space: each driven model joint turns from its aligned
//   rest orientation by the same world rotation as its source joint turns from the source
//   rest pose. The alignment compares rest bone directions (and a body-side axis for the
//   twist), so T-pose and A-pose rests, and rest poses lying on their side, line up.
// - Up: a source whose body stands along +-Z (Z-up files, such as Reallusion's BVH) is turned
//   so that it stands along +Y on the model (`source_up_rotation`), and back on the way out.
// - Size: root positions are scaled by model leg length / source leg length about the
//   source floor (`Retargeter::source_floor_y_m`, a height in the Y-up frame); world heading
//   and root path are kept.
// - Hinges (optional, set_hinge_axes): model joints that the training data turns about one
//   local axis only (bandai2's knees and toes) are turned about that axis alone, so a foreign
//   knee's small turns about other axes, which the data never has, do not reach the model.
// - to_source() writes a model-skeleton clip back onto the source skeleton: each driven source
//   joint turns from the input's pose by the world rotation its model joint turned from the
//   input's own retarget (to_model of `source_input`), every other source
//   joint (fingers, extra spine joints, zero-length helpers) keeps the input's animation,
//   and the source root is moved so the hips follow the model's root path. Without any
//   change in between, source -> model -> source reproduces the input (float rounding).
// - Positions in metres.
#pragma once

#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "core/motion/clip.h"
#include "core/motion/joint_map.h"
#include "core/motion/result.h"
#include "core/motion/skeleton.h"

namespace styleerd {

// The model joints that must be driven for a skeleton to be usable (bandai2 names).
const std::vector<std::string>& required_model_joints();

// Matches source joints to model joints (see the contract). Entries of `overrides` must name
// joints that exist in both skeletons, else an Error naming them.
Result<JointMap> match_joints(const Skeleton& source, const Skeleton& model,
                              const JointMap* overrides = nullptr);

// The rotation that stands a body upright along +Y: a quarter turn about X when the head is
// along +-Z from the hips (Z-up files: Reallusion, Unreal, Blender exports), else identity.
// Judged over `clip` (up to 32 of its frames) when given, else at rest. Retargeter uses it for
// source_up_rotation; the editor and `styleerd info` to show and measure Z-up files upright.
glm::quat upright_rotation(const Skeleton& skeleton, int hips, int head, const Clip* clip);
// The same with the hips and head found by find_humanoid_roles (identity when they are not).
glm::quat upright_rotation(const Clip& clip);

class Retargeter {
 public:
  // `map` as from match_joints. `reference` (optional) is a clip on `source` whose lowest
  // foot height over all frames gives the source floor; without one the floor is y = 0.
  static Result<Retargeter> create(const Skeleton& source, const Skeleton& model,
                                   const JointMap& map, const Clip* reference = nullptr);

  // The whole clip on the model skeleton (same frames and fps). The clip must be on the
  // source skeleton given to create().
  Result<Clip> to_model(const Clip& source_clip) const;
  // A model-skeleton clip back onto the source skeleton. `source_input` (same number of
  // frames, on the source skeleton) is what `model_clip` was made from: each driven source
  // joint turns from it by the world rotation its model joint turned from to_model of it
  // (retargeted again here, frame by frame), and undriven source joints keep its animation.
  Result<Clip> to_source(const Clip& model_clip, const Clip& source_input) const;

  // What to_source() retargets of `source_input` every call, per frame: its model world
  // rotations (to_model's) and its source world rotations (in the Y-up frame). Kept by a
  // caller that writes many clips back onto one input (the editor's slider), so each
  // to_source() is a third cheaper; the result is the same to the bit.
  struct InputPoses {
    int num_frames = 0;
    std::vector<glm::quat> model_world;   // num_frames * model joints
    std::vector<glm::quat> source_world;  // num_frames * source joints
  };
  InputPoses input_poses(const Clip& source_input) const;
  // to_source() with `poses` = input_poses(source_input) (refused when they do not match its
  // frames and joints).
  Result<Clip> to_source(const Clip& model_clip, const Clip& source_input,
                         const InputPoses& poses) const;

  // Hinge joints: per model joint, the unit axis in its local frame about which the training
  // data turns it alone, or zero where it is not a hinge (hinge_axes() of core/model/features.h
  // finds them in a model file's statistics). Then to_model() turns each hinge about its axis
  // only:
  // - one with a child joint (a knee) by the angle that keeps the child's distance from the
  //   hinge's parent (hip to ankle), that parent turned so that it, the hinge and the child
  //   land where they would have without the hinge (on a straight leg the hinge axis is kept
  //   where the turn would have put it), the child and every joint below keeping their world
  //   rotations;
  // - one without a child (a toe) by its rotation's twist about the axis.
  // A hinge on the root, or axes of another size than the model's joints, is refused (false,
  // nothing changed). Empty (the default): no hinges.
  bool set_hinge_axes(std::vector<glm::vec3> axes);

  const JointMap& map() const { return map_; }
  // model leg length / source leg length
  float scale() const { return scale_; }
  float source_floor_y_m() const { return source_floor_y_m_; }
  // Index of the source joint driving model joint m, or -1 (also for synthesized joints).
  int source_of(int model_joint) const { return source_of_[model_joint]; }
  // Source world -> the Y-up frame the model sees (identity unless the source is Z-up).
  glm::quat source_up_rotation() const { return up_; }

 private:
  Skeleton source_, model_;
  JointMap map_;
  float scale_ = 1.0f;
  float source_floor_y_m_ = 0.0f;
  std::vector<int> source_of_;  // per model joint
  // Per model joint, what drives it: the world rotation change of source joint a, slerped
  // toward b's by t (a == b, t == 0 for a real joint; -1 when undriven).
  struct Driver {
    int a = -1, b = -1;
    float t = 0.0f;
  };
  std::vector<Driver> driver_;
  struct Hinge {
    int joint = -1, parent = -1, child = -1;  // child -1: none (a toe)
    glm::vec3 axis{0};
  };
  std::vector<Hinge> hinges_;
  Result<Clip> to_source_impl(const Clip& model_clip, const Clip& source_input,
                              const InputPoses* poses) const;
  // One frame of to_model(): the model's world and local rotations and its root translation.
  // `s_pos`, `s_rot` (source joints) and `m_pos` (model joints) are scratch.
  void model_pose(const Clip& source_clip, int frame, std::vector<glm::vec3>& s_pos,
                  std::vector<glm::quat>& s_rot, std::vector<glm::vec3>& m_pos,
                  std::span<glm::quat> world, std::span<glm::quat> local, glm::vec3& root) const;
  void straighten_hinges(glm::vec3 root, std::vector<glm::vec3>& m_pos, std::span<glm::quat> world,
                         std::span<glm::quat> local) const;
  // Synthesized toes: (model joint, foot source joint, toe offset from the foot at rest in
  // the Y-up frame), for the floor.
  struct SynthesizedToe {
    int foot = -1;
    glm::vec3 offset_m{0};
  };
  std::vector<SynthesizedToe> synthesized_toes_;
  glm::quat up_{1, 0, 0, 0};
  std::vector<int> model_of_;     // per source joint, -1 when undriven
  std::vector<glm::quat> align_;  // per model joint: A, aligned rest = A * model rest world
  std::vector<glm::quat> source_rest_world_, model_rest_world_;
  int source_hips_ = -1;
};

}  // namespace styleerd
