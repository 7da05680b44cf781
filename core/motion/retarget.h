// Retargeting between a humanoid source skeleton and the model skeleton, both ways.
//
// Contract:
// - JointMap names, for each model joint, the source joint that drives it. Model joints
//   without an entry are not driven (they keep the model's rest local rotation). The map
//   can be saved and loaded as JSON ({"joints": {"Hips": "mixamorig:Hips", ...}}) so the
//   CLI (--map) and the editor share it.
// - match_joints() finds the map by name (Mixamo `mixamorig:` and other namespace prefixes,
//   CMU/cgspeed names such as LeftUpLeg / LeftHip / LHipJoint / LowerBack, Bandai names
//   UpperLeg_L, and common variants such as `thigh_l`, `L_Knee`), falling back on the chain
//   structure below the hips for the spine and limbs when names say nothing; entries of
//   `overrides` win. Fails with an Error listing every required model joint it could not
//   find (hips, spine or chest, neck or head, upper/lower arm, hand, upper/lower leg, foot
//   and toes on both sides).
// - Rotations are retargeted in world space: each driven model joint turns from its aligned
//   rest orientation by the same world rotation as its source joint turns from the source
//   rest pose. The alignment compares rest bone directions (and a body-side axis for the
//   twist), so T-pose and A-pose rests, and rest poses lying on their side, line up.
// - Size: root positions are scaled by model leg length / source leg length about the
//   source floor (`Retargeter::source_floor_y_m`); world heading and root path are kept.
// - to_source() writes a model-skeleton clip back onto the source skeleton: driven source
//   joints get the model's world rotations (through the same alignment), every other source
//   joint (fingers, extra spine joints, zero-length helpers) keeps the input's animation,
//   and the source root is moved so the hips follow the model's root path. Without any
//   change in between, source -> model -> source reproduces the input (float rounding).
// - Positions in metres; Y up.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "core/motion/clip.h"
#include "core/motion/result.h"
#include "core/motion/skeleton.h"

namespace styleerd {

struct JointMap {
  std::map<std::string, std::string> model_to_source;  // model joint name -> source joint name

  // JSON text {"joints": {"<model joint>": "<source joint>", ...}}; `name` for messages.
  static Result<JointMap> parse(const std::string& json_text, const std::string& name);
  static Result<JointMap> load(const std::string& path);
  std::string to_json() const;
  Status save(const std::string& path) const;  // written atomically
};

// The model joints that must be driven for a skeleton to be usable (bandai2 names).
const std::vector<std::string>& required_model_joints();

// Matches source joints to model joints (see the contract). Entries of `overrides` must name
// joints that exist in both skeletons, else an Error naming them.
Result<JointMap> match_joints(const Skeleton& source, const Skeleton& model,
                              const JointMap* overrides = nullptr);

class Retargeter {
 public:
  // `map` as from match_joints. `reference` (optional) is a clip on `source` whose lowest
  // foot height over all frames gives the source floor; without one the floor is y = 0.
  static Result<Retargeter> create(const Skeleton& source, const Skeleton& model,
                                   const JointMap& map, const Clip* reference = nullptr);

  // The whole clip on the model skeleton (same frames and fps). The clip must be on the
  // source skeleton given to create().
  Result<Clip> to_model(const Clip& source_clip) const;
  // A model-skeleton clip back onto the source skeleton; `source_input` (same number of
  // frames, on the source skeleton) gives the animation of undriven source joints.
  Result<Clip> to_source(const Clip& model_clip, const Clip& source_input) const;

  const JointMap& map() const { return map_; }
  // model leg length / source leg length
  float scale() const { return scale_; }
  float source_floor_y_m() const { return source_floor_y_m_; }
  // Index of the source joint driving model joint m, or -1.
  int source_of(int model_joint) const { return source_of_[model_joint]; }

 private:
  Skeleton source_, model_;
  JointMap map_;
  float scale_ = 1.0f;
  float source_floor_y_m_ = 0.0f;
  std::vector<int> source_of_;    // per model joint
  std::vector<int> model_of_;     // per source joint, -1 when undriven
  std::vector<glm::quat> align_;  // per model joint: A, aligned rest = A * model rest world
  std::vector<glm::quat> source_rest_world_, model_rest_world_;
  int source_hips_ = -1;
};

}  // namespace styleerd
