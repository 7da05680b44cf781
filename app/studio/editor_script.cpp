// The Editor's script runner (script.h) and the status file that tests read.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "app/studio/alpha_curve.h"
#include "app/studio/editor.h"
#include "core/io/atomic_file.h"

namespace styleerd::studio {

namespace {

int find_name(const std::vector<std::string>& names, const std::string& name) {
  auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

// CPU time of the whole process (every thread, software GL's rasterizer threads too).
double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

}  // namespace

bool Editor::busy() const {
  // Requests raised outside the panels (an undo's restylize) wait for the next frame.
  return pending_jobs_ > 0 || !state_.requests.open_files.empty() || state_.requests.reprepare ||
         state_.requests.restylize || state_.loading || state_.model.preparing ||
         state_.model.stylizing || frame_export_.active || screenshot_pending_ ||
         !export_all_reported_ || script_play_frames_ > 0 || measure_frames_ > 0 ||
         profile_frames_ > 0;
}

bool Editor::script_waiting() const { return busy() || frames_rendered_ < 3; }

void Editor::step_script() {
  if (measure_frames_ > 0 && --measure_frames_ == 0) {
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - measure_start_).count();
    measured_fps_ = seconds > 0 ? measure_total_ / seconds : 0.0;
    measured_cpu_ms_ = (process_cpu_seconds() - measure_cpu_start_s_) * 1e3 / measure_total_;
    const int meshes = (state_.input.mesh ? 1 : 0) + (state_.reference.mesh ? 1 : 0) +
                       (state_.input.mesh && !state_.stylized.empty() ? 1 : 0);
    std::printf(
        "render rate: %.1f fps over %d frames (window %.0fx%.0f, 3 viewports, %d skinned "
        "meshes, %lld mesh triangles a frame)\n"
        "CPU time: %.1f ms a frame, all threads (software GL's included; varies less with "
        "the machine's load than the rate)\n",
        measured_fps_, measure_total_, state_.layout.width + state_.settings.side_panel_width,
        state_.layout.y + state_.layout.height + state_.settings.timeline_height, meshes,
        last_mesh_triangles_, measured_cpu_ms_);
    std::fflush(stdout);
    // Then as many frames again with each part timed (glFinish after each: slower).
    profile_frames_ = measure_total_ + 1;
    profile_ = {};
    renderer_.reset_part_times();
    renderer_.set_profiling(true);
  } else if (profile_frames_ > 0 && --profile_frames_ == 0) {
    renderer_.set_profiling(false);
    const render::SceneRenderer::PartTimes& t = renderer_.part_times();
    const double n = std::max(1, measure_total_);
    std::printf(
        "frame parts, ms a frame (each part finished with glFinish): skinning matrices %.2f, "
        "floor %.2f, contact shadows %.2f, meshes %.2f, bones %.2f, ImGui %.2f\n",
        profile_.skinning_ms / n, t.floor_ms / n, t.shadows_ms / n, t.meshes_ms / n, t.bones_ms / n,
        profile_.imgui_ms / n);
    std::fflush(stdout);
    measured_parts_ms_ = {profile_.skinning_ms / n, t.floor_ms / n, t.shadows_ms / n,
                          t.meshes_ms / n,          t.bones_ms / n, profile_.imgui_ms / n};
  }
  if (script_.empty() || quit_) return;
  // `export-cancel-at`: the running export has got far enough; cancel it as Esc would.
  if (script_cancel_at_ >= 0.0 && state_.progress.active &&
      state_.progress.fraction >= script_cancel_at_) {
    std::printf("script: cancelling at %.1f%%: %s\n", 100.0 * state_.progress.fraction,
                state_.progress.label.c_str());
    std::fflush(stdout);
    state_.requests.cancel_export = true;
    if (!script_cancel_screenshot_.empty()) {
      state_.requests.screenshot = script_cancel_screenshot_;
      screenshot_pending_ = true;
    }
    script_cancel_at_ = -1.0;
    script_cancel_screenshot_.clear();
  }
  // One command per frame at most, once earlier work has finished, so every command sees the
  // results of the one before it on screen. Teaching runs beside the script until `wait` or
  // `teach-wait-step` waits for it.
  if (script_waiting()) return;
  if (state_.teach.running && (script_wait_teach_ || state_.teach.step < script_wait_teach_step_))
    return;
  script_wait_teach_ = false;
  script_wait_teach_step_ = 0;
  if (script_pc_ >= script_.size()) {
    quit_ = true;
    exit_code_ = script_failures_ > 0 ? 1 : 0;
    return;
  }
  const ScriptCommand& c = script_[script_pc_++];
  const std::string where = options_.script_path + ":" + std::to_string(c.line) + ": ";
  auto fail = [&](const std::string& message) {
    state_.error(where + message);
    std::fprintf(stderr, "styleerd-studio: %s%s\n", where.c_str(), message.c_str());
    ++script_failures_;
  };
  StyleSettings& s = state_.style;
  const std::string arg = c.args.empty() ? "" : c.args[0];
  const bool on = arg == "on";
  if (c.verb == "open") {
    open_file(arg);
  } else if (c.verb == "drop") {
    drop_files({arg});
  } else if (c.verb == "demo") {
    open_demo();
  } else if (c.verb == "input-style" || c.verb == "style" || c.verb == "style-b") {
    const int index = find_name(s.styles, arg);
    if (index < 0 && !(c.verb == "style-b" && arg == "none")) {
      fail("unknown style '" + arg + "'");
      return;
    }
    if (c.verb == "input-style") {
      s.input_style = index;
      state_.requests.reprepare = true;
    } else if (c.verb == "style") {
      s.style_a = index;
      state_.requests.restylize = true;
      state_.requests.rescan_references = true;
    } else {
      s.style_b = index;
      state_.requests.restylize = true;
    }
  } else if (c.verb == "content") {
    const int index = find_name(s.contents, arg);
    if (index < 0) {
      fail("unknown content '" + arg + "'");
      return;
    }
    s.content = index;
    state_.requests.reprepare = true;
    state_.requests.rescan_references = true;
  } else if (c.verb == "alpha") {
    s.alpha = std::clamp(static_cast<float>(c.number(0)), 0.0f, 1.0f);
    state_.requests.restylize = true;
  } else if (c.verb == "mix") {
    s.mix = std::clamp(static_cast<float>(c.number(0)), 0.0f, 1.0f);
    state_.requests.restylize = true;
  } else if (c.verb == "curve-key") {
    add_key(s.curve_keys, c.number(0), static_cast<float>(c.number(1)));
    s.use_curve = true;
    state_.requests.restylize = true;
  } else if (c.verb == "curve") {
    s.use_curve = on;
    state_.requests.restylize = true;
  } else if (c.verb == "online") {
    s.online = on;
    state_.requests.online_changed = true;
  } else if (c.verb == "foot-lock") {
    s.foot_lock = on;
    state_.requests.reprepare = true;
  } else if (c.verb == "pace") {
    s.follow_stride = on;
    state_.requests.reprepare = true;
  } else if (c.verb == "smooth") {
    s.smooth_output = on;
    state_.requests.reprepare = true;
  } else if (c.verb == "via-neutral") {
    s.via_neutral = on;
    state_.requests.restylize = true;
  } else if (c.verb == "own-stance") {
    s.lock_own_stance = on;
    state_.requests.restylize = true;
  } else if (c.verb == "feet-follow") {
    s.feet_follow_input = on;
    state_.requests.restylize = true;
  } else if (c.verb == "input-detail") {
    const std::optional<InputResidual> residual = parse_input_residual(arg);
    if (!residual) {
      fail("unknown input detail '" + arg + "' (full, fade or off)");
      return;
    }
    s.input_residual = *residual;
    state_.requests.restylize = true;
  } else if (c.verb == "display") {
    if (arg == "mesh") {
      state_.body_display = BodyDisplay::kMesh;
    } else if (arg == "mesh+bones") {
      state_.body_display = BodyDisplay::kMeshAndBones;
    } else if (arg == "bones") {
      state_.body_display = BodyDisplay::kBones;
    } else {
      fail("unknown display '" + arg + "' (mesh, mesh+bones or bones)");
    }
  } else if (c.verb == "overlay") {
    state_.overlay = on;
  } else if (c.verb == "follow") {
    state_.follow_root = on;
  } else if (c.verb == "loop") {
    state_.playback.set_loop(on);
  } else if (c.verb == "speed") {
    state_.playback.set_speed(static_cast<float>(c.number(0)));
  } else if (c.verb == "reference-folder") {
    state_.reference_folder = arg;
    state_.requests.rescan_references = true;
  } else if (c.verb == "reference") {
    state_.requests.load_reference = arg;
  } else if (c.verb == "seek") {
    state_.playback.seek_frame(static_cast<int>(c.number(0)));
  } else if (c.verb == "play") {
    script_play_frames_ = static_cast<int>(c.number(0));
  } else if (c.verb == "wait") {
    // The next command waits for idle anyway; and for a teach to end.
    script_wait_teach_ = true;
  } else if (c.verb == "teach") {
    open_teach_dialog();
    std::snprintf(state_.teach.name, sizeof state_.teach.name, "%s", arg.c_str());
    if (!start_teach())
      std::fprintf(stderr, "styleerd-studio: %s%s\n", where.c_str(), state_.teach.problem.c_str());
  } else if (c.verb == "teach-steps") {
    state_.teach.steps = static_cast<int>(c.number(0));
  } else if (c.verb == "teach-neutral-takes") {
    state_.teach.neutral_takes = static_cast<int>(c.number(0));
  } else if (c.verb == "teach-neutral") {
    std::snprintf(state_.teach.neutral_dir, sizeof state_.teach.neutral_dir, "%s", arg.c_str());
  } else if (c.verb == "teach-output") {
    std::snprintf(state_.teach.out_path, sizeof state_.teach.out_path, "%s", arg.c_str());
  } else if (c.verb == "teach-wait-step") {
    script_wait_teach_step_ = static_cast<int>(c.number(0));
  } else if (c.verb == "teach-stop") {
    state_.requests.stop_teach = true;
  } else if (c.verb == "teach-cancel") {
    state_.requests.cancel_teach = true;
  } else if (c.verb == "export-cancel-at") {
    script_cancel_at_ = c.number(0);
    script_cancel_screenshot_ = c.args.size() > 1 ? c.args[1] : "";
  } else if (c.verb == "screenshot") {
    state_.requests.screenshot = arg;
    screenshot_pending_ = true;
  } else if (c.verb == "export") {
    state_.requests.export_motion = arg;
  } else if (c.verb == "export-all") {
    state_.requests.export_all_dir = arg;
  } else if (c.verb == "take") {
    int index = -1;
    for (size_t i = 0; i < state_.bin.size(); ++i)
      if (state_.bin.take(i).name == arg) index = static_cast<int>(i);
    char* end = nullptr;
    const long n = std::strtol(arg.c_str(), &end, 10);
    if (index < 0 && end && *end == '\0' && n >= 1 && n <= static_cast<long>(state_.bin.size()))
      index = static_cast<int>(n - 1);
    if (index < 0) {
      fail("no take '" + arg + "' in the bin (" + std::to_string(state_.bin.size()) + " takes)");
      return;
    }
    state_.requests.select_take = index;
  } else if (c.verb == "remove-take") {
    state_.requests.remove_take = state_.bin.current();
  } else if (c.verb == "mirror-take") {
    state_.requests.mirror_take = true;
  } else if (c.verb == "export-frames") {
    state_.requests.export_frames_dir = arg;
    state_.requests.export_frames_format = c.args[1];
    state_.requests.export_frames_count = c.args.size() > 2 ? static_cast<int>(c.number(2)) : 0;
  } else if (c.verb == "measure-fps") {
    measure_total_ = std::max(1, static_cast<int>(c.number(0)));
    measure_frames_ = measure_total_ + 1;
    measure_start_ = std::chrono::steady_clock::now();
    measure_cpu_start_s_ = process_cpu_seconds();
    state_.playback.play();
  } else if (c.verb == "show") {
    if (arg == "browser") {
      state_.browser.open = true;
    } else if (arg == "export") {
      state_.show_export = true;
    } else if (arg == "log") {
      state_.show_log = true;
    } else if (arg == "mapping") {
      state_.mapping.show = true;
    } else if (arg == "teach") {
      open_teach_dialog();
    } else {
      fail("unknown window '" + arg + "' (browser, export, log, mapping or teach)");
    }
  } else if (c.verb == "export-range") {
    state_.export_settings.first_frame = std::max(0, static_cast<int>(c.number(0)));
    state_.export_settings.last_frame = std::max(-1, static_cast<int>(c.number(1)));
  } else if (c.verb == "export-view") {
    const char* names[] = {"all", "input", "stylized", "reference"};
    const auto it = std::find(std::begin(names), std::end(names), arg);
    if (it == std::end(names)) {
      fail("unknown view '" + arg + "' (all, input, stylized or reference)");
      return;
    }
    state_.export_settings.viewport = static_cast<int>(it - std::begin(names)) - 1;
  } else if (c.verb == "window") {
    state_.requests.window_width = static_cast<int>(c.number(0));
    state_.requests.window_height = static_cast<int>(c.number(1));
  } else if (c.verb == "map-joint") {
    state_.requests.assign_joint = std::make_pair(c.args[0], c.args[1]);
  } else if (c.verb == "map-load") {
    state_.requests.load_joint_map = arg;
  } else if (c.verb == "map-save") {
    state_.requests.save_joint_map = arg;
  } else if (c.verb == "map-reset") {
    state_.requests.reset_joint_map = true;
  } else if (c.verb == "map-forget") {
    state_.requests.forget_rig_map = true;
  } else if (c.verb == "undo") {
    state_.requests.undo = true;
  } else if (c.verb == "redo") {
    state_.requests.redo = true;
  } else if (c.verb == "quit") {
    quit_ = true;
    exit_code_ = script_failures_ > 0 ? 1 : 0;
  }
}

void Editor::write_status_file() const {
  if (options_.status_path.empty()) return;
  nlohmann::json j;
  j["model_loaded"] = state_.model.loaded;
  j["model_message"] = state_.model.message;
  j["input_frames"] = state_.input.num_frames();
  j["input_name"] = state_.input_name;
  nlohmann::json takes = nlohmann::json::array();
  for (const Take& t : state_.bin.takes()) takes.push_back(t.name);
  j["takes"] = takes;
  j["current_take"] = state_.bin.current();
  const StyleSettings& labels = state_.style;
  auto label = [](const std::vector<std::string>& names, int i) {
    return i >= 0 && i < static_cast<int>(names.size()) ? names[static_cast<size_t>(i)]
                                                        : std::string();
  };
  j["input_style"] = label(labels.styles, labels.input_style);
  j["input_content"] = label(labels.contents, labels.content);
  j["foot_lock"] = labels.foot_lock;
  j["pace_from_stride"] = labels.follow_stride;
  j["smooth"] = labels.smooth_output;
  j["input_detail"] = input_residual_name(labels.input_residual);
  j["via_neutral"] = labels.via_neutral;
  j["lock_own_stance"] = labels.lock_own_stance;
  j["feet_follow_input"] = labels.feet_follow_input;
  j["feet_held_frames"] = labels.feet_held_frames;
  j["detected_style"] = labels.detected.style;
  j["detected_content"] = labels.detected.content;
  j["detected_style_uncertain"] = labels.detected.style_uncertain;
  j["detected_content_uncertain"] = labels.detected.content_uncertain;
  int errors = 0;
  std::string last_error;
  for (const Message& m : state_.messages) {
    if (m.level != Message::Level::kError) continue;
    ++errors;
    last_error = m.text;
  }
  j["errors"] = errors;
  j["last_error"] = last_error;
  std::string last_warning;
  for (const Message& m : state_.messages)
    if (m.level == Message::Level::kWarning) last_warning = m.text;
  j["last_warning"] = last_warning;
  nlohmann::json log = nlohmann::json::array();  // the Log window's lines, oldest first
  for (const Message& m : state_.messages) log.push_back(m.text);
  j["log"] = log;
  j["stylized_frames"] = state_.stylized.num_frames();
  j["body_display"] = body_display_name(state_.body_display);
  j["input_mesh_triangles"] = state_.input.mesh ? state_.input.mesh->num_triangles() : 0;
  j["input_mesh_problem"] = state_.input.mesh_problem;
  j["mesh_triangles_drawn"] = last_mesh_triangles_;
  j["alpha"] = labels.alpha;
  j["style_a"] = label(labels.styles, labels.style_a);
  j["undo_steps"] = history_.num_undo();
  j["redo_steps"] = history_.num_redo();
  j["undo_label"] = history_.undo_label();
  j["clipped_labels"] = clipped_seen_;
  j["online_frames"] = state_.online_frames_done;
  j["reference"] = state_.reference.path;
  j["reference_folder"] = state_.reference_folder;
  j["measured_fps"] = measured_fps_;
  j["measured_cpu_ms_per_frame"] = measured_cpu_ms_;
  j["measured_parts_ms"] = {{"skinning", measured_parts_ms_[0]}, {"floor", measured_parts_ms_[1]},
                            {"shadows", measured_parts_ms_[2]},  {"meshes", measured_parts_ms_[3]},
                            {"bones", measured_parts_ms_[4]},    {"imgui", measured_parts_ms_[5]}};
  // The Mapping panel's view: each model joint, its source joint and how it was chosen.
  nlohmann::json mapping = nlohmann::json::array();
  for (const JointMatch& row : state_.mapping.rows) {
    mapping.push_back({{"model", row.model_joint},
                       {"source", row.source_joint},
                       {"method", match_method_name(row.method)}});
  }
  j["mapping"] = mapping;
  j["joint_map"] = state_.style.joint_map.model_to_source;
  j["mapping_error"] = state_.mapping.error;
  j["mapping_refused"] = state_.mapping.refused;
  j["map_remembered"] = state_.mapping.remembered;
  j["map_remembered_problem"] = state_.mapping.remembered_problem;
  j["map_warnings"] = state_.mapping.warnings;
  j["script_failures"] = script_failures_;
  j["model_path"] = state_.model.path;
  j["styles"] = state_.style.styles;
  j["reference_files"] = state_.reference_files;
  const TeachDialog& teach = state_.teach;
  j["teach"] = {{"running", teach.running},   {"step", teach.step},
                {"steps", teach.steps_total}, {"status", teach.status},
                {"result", teach.result},     {"result_ok", teach.result_ok},
                {"problem", teach.problem},   {"clips", teach.clips}};
  j["last_stylize_ms"] = state_.model.last_stylize_ms;
  j["online_mean_ms"] = state_.model.online_mean_ms;
  // Viewport rectangles in window pixels, origin top-left, as in a screenshot.
  const ViewportLayout& l = state_.layout;
  const int width = static_cast<int>(l.width), gap = 2;
  const int column = std::max(1, (width - 2 * gap) / 3);
  nlohmann::json rects = nlohmann::json::array();
  for (int i = 0; i < 3; ++i) {
    rects.push_back({static_cast<int>(l.x) + i * (column + gap), static_cast<int>(l.y), column,
                     static_cast<int>(l.height)});
  }
  j["viewports"] = rects;
  if (Status s = write_file_atomically(options_.status_path, j.dump(2) + "\n"); !s)
    std::fprintf(stderr, "styleerd-studio: %s\n", s.error().c_str());
}

}  // namespace styleerd::studio
