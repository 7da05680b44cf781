// ClipBin: the takes open in the editor (issue 15 item 4). Each take keeps its own clip, its
// labels and its style settings (target styles, alpha or alpha curve, mix, foot lock, the
// detector's reading, its joint map) and the frame it was left at; selecting a take makes it the
// current clip. The current take's clip and settings are live in EditorState (input, stylized,
// style) while it is current: its slot here holds them only while another take is current
// (Editor::switch_take moves them in and out).
//
// No window and no GL: unit tests drive it directly.
#pragma once

#include <string>
#include <vector>

#include "app/studio/character.h"
#include "app/studio/take_edits.h"
#include "core/motion/joint_map.h"
#include "core/pipeline/batch_plan.h"
#include "core/pipeline/stylize_pipeline.h"

namespace styleerd::studio {

// What a take keeps of StyleSettings (editor_state.h): everything but the vocabularies and the
// online view (stylize_settings.h copies it in and out).
struct TakeSettings : TakeEdits, LabelOrigin {
  JointMap joint_map;  // the user's joint assignments (joint_mapping.h); empty: automatic
  // The pipeline's label choice for the take and whether the user picked its labels.
  InputLabels chosen;
  bool style_given = false, content_given = false;
};

struct Take {
  std::string path;  // "" for the built-in demo walk
  std::string name;  // shown in the bin, the viewports' labels and export names
  int num_frames = 0;
  double fps = 0.0;
  TakeSettings settings;  // while another take is current
  int frame_index = 0;    // where playback was
  Character character;    // the clip, while another take is current
  Character stylized;     // its last stylized result, shown at once when it comes back
};

class ClipBin {
 public:
  size_t size() const { return takes_.size(); }
  bool empty() const { return takes_.empty(); }
  const Take& take(size_t index) const { return takes_[index]; }
  Take& take(size_t index) { return takes_[index]; }
  const std::vector<Take>& takes() const { return takes_; }
  // The current take, -1 while the bin is empty.
  int current() const { return current_; }

  // The take opened from `path` with that name ("" path: the demo), or -1.
  int find(const std::string& path, const std::string& name) const;
  // Appends a take and makes it current; returns its index.
  int add(Take take);
  // Makes `index` current (the caller has stored the old current's state in its slot).
  void select(int index);
  // Removes a take. When it was current, the take after it (else before it) becomes current,
  // or none when the bin is left empty; returns the new current.
  int remove(int index);

  // What Export all reads: each take's path (or none), its name as the output's stem, and its
  // input's extension (".bvh" for the demo, which has no file).
  std::vector<BatchSource> batch_sources() const;

 private:
  std::vector<Take> takes_;
  int current_ = -1;
};

}  // namespace styleerd::studio
