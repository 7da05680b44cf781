// Undo and redo for the editor's edits (Ctrl+Z, Ctrl+Shift+Z / Ctrl+Y, the Edit menu), by
// snapshots: an EditSnapshot holds everything a user edits (the open clip, its labels, the
// target styles, alpha, mix, the alpha keys, foot lock, the joint map). The Editor shows the
// history the current snapshot once a frame; whatever changed since the last one becomes one step,
// named after what changed. While a control is held (a slider or key being dragged) nothing is
// recorded, so a whole drag is one step. Changes the editor makes by itself (labels read
// from a file name or by the detector) are taken in with rebase(), not recorded.
//
// No window and no GL: unit tests drive it directly.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "app/studio/take_edits.h"

namespace styleerd::studio {

struct EditSnapshot : TakeEdits {
  std::string clip_path;  // "" for the built-in demo walk
  std::string clip_name;
  std::map<std::string, std::string> joint_map;  // StyleSettings::joint_map's overrides

  bool same_clip(const EditSnapshot& other) const {
    return clip_path == other.clip_path && clip_name == other.clip_name;
  }
  bool operator==(const EditSnapshot& other) const;
};

// What changed from `before` to `after`, for the Edit menu: "alpha 0.80", "style A elderly",
// "open walk.bvh", "alpha keys", "map Hand_L to LeftWrist", "joint map", "2 settings". `styles` and
// `contents` name the indices.
std::string describe_change(const EditSnapshot& before, const EditSnapshot& after,
                            const std::vector<std::string>& styles,
                            const std::vector<std::string>& contents);

class UndoHistory {
 public:
  static constexpr size_t kMaxSteps = 200;

  // Starts over from `current` (no steps to undo or redo).
  void reset(const EditSnapshot& current);
  // Records a step when `current` differs from the last snapshot seen and `interacting` is
  // false (no control held). Returns true when a step was recorded.
  bool observe(const EditSnapshot& current, bool interacting,
               const std::vector<std::string>& styles, const std::vector<std::string>& contents);
  // Takes `current` as the state to return to without recording a step.
  void rebase(const EditSnapshot& current) { baseline_ = current; }

  // The snapshot to restore, or nothing when there is no step. `current` is what the editor
  // shows now (it becomes the redo / undo target).
  std::optional<EditSnapshot> undo(const EditSnapshot& current);
  std::optional<EditSnapshot> redo(const EditSnapshot& current);

  bool can_undo() const { return !undo_.empty(); }
  bool can_redo() const { return !redo_.empty(); }
  // Names of the steps undo() and redo() would take back or do again ("" when none).
  std::string undo_label() const { return undo_.empty() ? "" : undo_.back().label; }
  std::string redo_label() const { return redo_.empty() ? "" : redo_.back().label; }
  size_t num_undo() const { return undo_.size(); }
  size_t num_redo() const { return redo_.size(); }
  const EditSnapshot& baseline() const { return baseline_; }

 private:
  struct Step {
    std::string label;
    EditSnapshot state;  // the state to go back (undo_) or forward (redo_) to
  };
  EditSnapshot baseline_;
  std::vector<Step> undo_, redo_;
};

}  // namespace styleerd::studio
