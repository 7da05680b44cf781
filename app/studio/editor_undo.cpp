// The Editor's undo and redo (undo_history.h): what a snapshot holds, restoring one (switching
// to the take it names first when that differs, or reopening a take no longer in the bin), and
// watching for edits once a frame.
#include "app/studio/editor.h"

namespace styleerd::studio {

EditSnapshot Editor::edit_snapshot() const {
  const StyleSettings& s = state_.style;
  EditSnapshot e;
  e.clip_path = state_.input.path;
  e.clip_name = state_.input_name;
  static_cast<TakeEdits&>(e) = s;
  e.joint_map = s.joint_map.model_to_source;
  return e;
}

void Editor::restore_settings(const EditSnapshot& e) {
  StyleSettings& s = state_.style;
  const bool map = s.joint_map.model_to_source != e.joint_map;
  const bool labels = s.input_style != e.input_style || s.content != e.content ||
                      s.foot_lock != e.foot_lock || s.follow_stride != e.follow_stride ||
                      s.smooth_output != e.smooth_output || map;
  const bool references = s.content != e.content || s.style_a != e.style_a;
  static_cast<TakeEdits&>(s) = e;
  s.joint_map.model_to_source = e.joint_map;
  if (map) {
    state_.mapping.refused.clear();
    remember_map();  // the rig remembers the map the take has again
  }
  if (labels) {
    state_.requests.reprepare = true;  // prepare stylizes too
  } else {
    state_.requests.restylize = true;
  }
  if (references) state_.requests.rescan_references = true;
}

void Editor::restore_snapshot(const EditSnapshot& e) {
  if (e.same_clip(edit_snapshot())) {
    restore_settings(e);
    return;
  }
  // Another take still in the bin: switch to it and put the snapshot's settings back.
  if (const int take = state_.bin.find(e.clip_path, e.clip_name); take >= 0) {
    switch_take(take);
    restore_settings(e);
    return;
  }
  // Another clip (a take removed since): open it again, and put its settings back once it is
  // loaded (begin_frame).
  pending_restore_ = e;
  if (e.clip_path.empty()) {
    open_demo();
  } else {
    open_file(e.clip_path);
  }
}

void Editor::take_in_background_changes() {
  if (pending_restore_) {
    const EditSnapshot& e = *pending_restore_;
    if (state_.input.path == e.clip_path && state_.input_name == e.clip_name) {
      restore_settings(e);
      history_.rebase(e);
      pending_restore_.reset();
    } else if (!state_.loading) {
      pending_restore_.reset();  // the clip could not be opened again (the error says why)
      history_.rebase(edit_snapshot());
    }
    return;
  }
  // The first clip is where history starts: there is nothing before it to go back to.
  const EditSnapshot now = edit_snapshot();
  if (history_.baseline().clip_name.empty()) {
    history_.reset(now);
    return;
  }
  // Labels read by the detector, a model's vocabulary: the editor's doing, not an edit. A new
  // clip arriving is an edit ("open ..."), recorded at the end of the frame.
  if (now.same_clip(history_.baseline()) && !(now == history_.baseline())) history_.rebase(now);
}

void Editor::record_edits() {
  if (pending_restore_) return;
  const StyleSettings& s = state_.style;
  history_.observe(edit_snapshot(), state_.ui_active, s.styles, s.contents);
  state_.undo_label = history_.undo_label();
  state_.redo_label = history_.redo_label();
}

void Editor::undo() {
  if (pending_restore_) return;
  history_.observe(edit_snapshot(), false, state_.style.styles, state_.style.contents);
  if (std::optional<EditSnapshot> e = history_.undo(edit_snapshot())) {
    state_.info("Undo " + history_.redo_label());
    restore_snapshot(*e);
  }
}

void Editor::redo() {
  if (pending_restore_) return;
  // An edit not yet recorded clears what could be redone.
  history_.observe(edit_snapshot(), false, state_.style.styles, state_.style.contents);
  if (std::optional<EditSnapshot> e = history_.redo(edit_snapshot())) {
    state_.info("Redo " + history_.undo_label());
    restore_snapshot(*e);
  }
}

}  // namespace styleerd::studio
