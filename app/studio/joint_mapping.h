// The Mapping panel's logic (issue 13 item 8): how the current take's skeleton maps onto the
// model's, a user's reassignment of one model joint, and the maps remembered per rig.
//
// - A take keeps the user's assignments as a JointMap of overrides (StyleSettings::joint_map):
//   empty is the automatic matching; an entry with an empty source name is an optional joint
//   left to be synthesized from the rig's geometry. The pipeline's prepare() takes it as is.
// - check_joint_map() is what the CLI's `styleerd map` and prepare() check: match_humanoid
//   with the overrides, then the retargeter built from the result, so a map that would fail
//   to prepare is refused here with the same message.
// - A map the user made is remembered for the rig: one JSON file (the joint map format) per
//   skeleton hierarchy, named by rig_key(), under the editor's settings folder. The next clip
//   on the same rig (same joint names and parents) maps itself.
//
// No window and no GL: unit tests drive it directly.
#pragma once

#include <optional>
#include <string>

#include "core/motion/clip.h"
#include "core/motion/humanoid_match.h"
#include "core/motion/joint_map.h"
#include "core/motion/result.h"
#include "core/motion/skeleton.h"

namespace styleerd::studio {

// "synthesize" in the panel and in scripts: the model joint gets no source joint and is made
// from the rig's geometry (only for optional roles, humanoid_role_optional).
inline constexpr const char* kSynthesize = "synthesize";

// The match of `source` (a clip on the source skeleton, its first frame read where the rest
// pose says nothing) onto `model` with the user's overrides (null or empty: automatic), as
// stylizing would make it; the error is the matcher's or the retargeter's.
Result<HumanoidMatch> check_joint_map(const Clip& source, const Skeleton& model,
                                      const JointMap* overrides);

// The overrides with `model_joint` driven by `source_joint` ("" or kSynthesize: synthesized).
// Nothing is checked here (check_joint_map does).
JointMap with_assignment(const JointMap& overrides, const std::string& model_joint,
                         const std::string& source_joint);

// Whether a model joint may be synthesized (an optional role of the model skeleton).
bool model_joint_optional(const Skeleton& model, const std::string& model_joint);

// A stable key for a skeleton's hierarchy: 64-bit FNV-1a over every joint's name and parent
// index, in order, as 16 hex digits. The same names and parents give the same key in every
// run and on every machine; a renamed, reparented, added or removed joint gives another.
std::string rig_key(const Skeleton& skeleton);

// Maps remembered per rig: `folder`/<rig_key>.json, each a joint map file.
class RigMapStore {
 public:
  RigMapStore() = default;
  explicit RigMapStore(std::string folder) : folder_(std::move(folder)) {}

  bool enabled() const { return !folder_.empty(); }
  const std::string& folder() const { return folder_; }
  std::string path_for(const Skeleton& skeleton) const;
  bool has(const Skeleton& skeleton) const;
  // The rig's map, nothing when none is stored, or an error naming the file (unreadable, not
  // a joint map).
  Result<std::optional<JointMap>> load(const Skeleton& skeleton) const;
  // Atomically, creating the folder.
  Status save(const Skeleton& skeleton, const JointMap& map) const;
  // Removes the rig's map; forgetting a map that is not there is not an error.
  Status forget(const Skeleton& skeleton) const;

 private:
  std::string folder_;
};

}  // namespace styleerd::studio
