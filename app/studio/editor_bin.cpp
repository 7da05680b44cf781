// The Editor's clip bin (clip_bin.h): switching the current take (its clip, stylized result,
// settings and frame go into its slot, the chosen take's come out), removing takes, and
// Export all (batch_export.h), polled once a frame.
#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "app/studio/editor.h"
#include "app/studio/stylize_settings.h"
#include "core/io/motion_file.h"
#include "core/pipeline/batch_runner.h"

namespace styleerd::studio {

void Editor::stash_current_take() {
  const int current = state_.bin.current();
  if (current < 0) return;
  Take& t = state_.bin.take(static_cast<size_t>(current));
  t.settings = take_settings(state_.style);
  t.settings.chosen = chosen_labels_;
  t.settings.style_given = style_given_;
  t.settings.content_given = content_given_;
  t.frame_index = state_.playback.frame_index();
  t.character = std::move(state_.input);
  t.stylized = std::move(state_.stylized);
  state_.input = Character{};
  state_.stylized = Character{};
}

void Editor::show_take(int index) {
  Take& t = state_.bin.take(static_cast<size_t>(index));
  state_.input = std::move(t.character);
  state_.stylized = std::move(t.stylized);
  t.character = Character{};
  t.stylized = Character{};
  state_.input_name = t.name;
  state_.online = Character{};
  state_.model.prepared = false;
  state_.playback.set_clip(state_.input.num_frames(), state_.input.clip.fps);
  state_.playback.seek_frame(t.frame_index);
  apply_take_settings(t.settings, state_.style);
  chosen_labels_ = t.settings.chosen;
  style_given_ = t.settings.style_given;
  content_given_ = t.settings.content_given;
  ++input_generation_;
  frame_camera();
  // The take's last result shows at once; the cache is prepared again for its sliders.
  request_prepare();
  rescan_references();
}

void Editor::switch_take(int index) {
  if (index < 0 || index >= static_cast<int>(state_.bin.size())) return;
  if (index == state_.bin.current()) return;
  stash_current_take();
  state_.bin.select(index);
  show_take(index);
}

void Editor::remove_take(int index) {
  if (index < 0 || index >= static_cast<int>(state_.bin.size())) return;
  const bool was_current = index == state_.bin.current();
  const std::string name = state_.bin.take(static_cast<size_t>(index)).name;
  const int next = state_.bin.remove(index);
  state_.info("Removed " + name + " from the bin");
  if (!was_current) return;
  if (next >= 0) {
    show_take(next);
  } else {
    open_demo();  // an empty bin shows the demo walk, as a start without files does
  }
}

void Editor::export_all(const std::string& folder, const std::string& extension) {
  auto refuse = [&](const std::string& why) {
    state_.error("Export all: " + why);
    ++script_failures_;
  };
  if (!online_stylizer_) return refuse("no model is loaded");
  if (state_.progress.active) return refuse("another export is running");
  // Every take with its own settings; the current one's are the live ones.
  std::vector<ExportTake> takes;
  const int current = state_.bin.current();
  for (size_t i = 0; i < state_.bin.size(); ++i) {
    const Take& t = state_.bin.take(i);
    const bool live = static_cast<int>(i) == current;
    StyleSettings s = state_.style;
    bool style_given = style_given_, content_given = content_given_;
    if (!live) {
      apply_take_settings(t.settings, s);
      style_given = t.settings.style_given;
      content_given = t.settings.content_given;
    }
    ExportTake e;
    e.clip = live ? state_.input.clip : t.character.clip;
    e.path = t.path;
    e.name = t.name;
    e.extension = t.path.empty() ? ".bvh" : file_extension(t.path);
    e.labels = label_request(s, style_given, content_given, t.path.empty() ? t.name : t.path);
    e.settings = pipeline_settings(s);
    e.joint_map = s.joint_map;
    takes.push_back(std::move(e));
  }
  // One core stays with the editor (its worker re-stylizes while the export runs).
  const int threads = std::max(1, default_batch_threads() - 1);
  const size_t count = takes.size();
  if (Status s = batch_export_.start(online_stylizer_->shared_model(), detector_, std::move(takes),
                                     folder, extension, threads);
      !s) {
    return refuse(s.error());
  }
  export_all_reported_ = false;
  state_.progress = {true, "Export all: 0 of " + std::to_string(count) + " takes", 0.0f};
  state_.info("Export all: " + std::to_string(count) + " takes into " + folder);
}

void Editor::poll_export_all() {
  if (export_all_reported_) return;
  // A take that failed and the end of a cancelled export go to the status line too.
  auto show = [this](const std::vector<std::string>& lines) {
    for (const std::string& line : lines) {
      if (line.find(" failed: ") != std::string::npos) {
        state_.warn(line);
        ++script_failures_;
      } else if (line.starts_with("Export all cancelled")) {
        state_.warn(line);
      } else {
        state_.info(line);
      }
    }
  };
  show(batch_export_.messages());
  const BatchExport::Progress p = batch_export_.progress();
  if (p.running) {
    char label[160];
    std::snprintf(label, sizeof label, "Export all: %zu of %zu takes done, %.0f%%%s", p.done,
                  p.total, 100.0 * p.fraction, p.cancelled ? " (cancelling)" : "");
    state_.progress = {true, label, static_cast<float>(p.fraction)};
    return;
  }
  batch_export_.join();
  show(batch_export_.messages());
  state_.progress = {};
  export_all_reported_ = true;
  if (p.failed > 0) {
    state_.error("Export all: " + std::to_string(p.failed) + " of " + std::to_string(p.total) +
                 " takes failed (the Log says why)");
  }
}

}  // namespace styleerd::studio
