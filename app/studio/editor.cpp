#include "app/studio/editor.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "app/studio/demo_walk.h"
#include "core/io/motion_file.h"
#include "core/model/clip_labels.h"
#include "core/pipeline/batch_plan.h"
#include "core/pipeline/mirror_take.h"
#include "render/shader_program.h"

namespace styleerd::studio {

namespace fs = std::filesystem;

namespace {

// First existing `relative` below the executable's folder or up to four folders above it,
// then below the source tree.
std::string find_beside_executable(const std::string& executable_path, const std::string& relative,
                                   bool want_directory) {
  std::error_code ec;
  std::vector<fs::path> roots;
  fs::path dir = fs::weakly_canonical(fs::path(executable_path), ec).parent_path();
  for (int up = 0; up < 5 && !dir.empty(); ++up) {
    roots.push_back(dir);
    dir = dir.parent_path();
  }
  roots.emplace_back(STYLEERD_SOURCE_DIR);
  for (const fs::path& root : roots) {
    const fs::path candidate = (root / relative).lexically_normal();
    if (want_directory ? fs::is_directory(candidate, ec) : fs::is_regular_file(candidate, ec))
      return candidate.string();
  }
  return "";
}

}  // namespace

void EditorState::info(std::string text) {
  messages.push_back({Message::Level::kInfo, std::move(text)});
  while (messages.size() > kMaxMessages) messages.pop_front();
}

void EditorState::warn(std::string text) {
  messages.push_back({Message::Level::kWarning, std::move(text)});
  while (messages.size() > kMaxMessages) messages.pop_front();
}

const char* body_display_name(BodyDisplay display) {
  switch (display) {
    case BodyDisplay::kMesh:
      return "mesh";
    case BodyDisplay::kMeshAndBones:
      return "mesh+bones";
    case BodyDisplay::kBones:
      return "bones";
  }
  return "mesh";
}

void EditorState::error(std::string text) {
  popup_error = text;
  messages.push_back({Message::Level::kError, std::move(text)});
  while (messages.size() > kMaxMessages) messages.pop_front();
}

Editor::Editor() = default;

Editor::~Editor() {
  // Quitting stops a long pass or write at once (the worker finishes only its running job);
  // a cancelled write leaves no file.
  if (worker_job_) worker_job_->cancel();
  if (motion_export_job_) motion_export_job_->cancel();
}

Status Editor::init(const EditorOptions& options) {
  options_ = options;
  fps_window_start_ = std::chrono::steady_clock::now();

  const std::string dir = config_dir();
  if (!dir.empty() && fs::exists(dir + "/settings.json")) {
    Result<Settings> loaded = Settings::load(dir + "/settings.json");
    if (loaded) {
      state_.settings = *loaded;
    } else {
      state_.error(loaded.error() + " (using defaults)");
    }
  }
  if (!dir.empty()) rig_maps_ = RigMapStore(dir + "/joint_maps");
  state_.follow_root = state_.settings.follow_root;
  state_.overlay = state_.settings.overlay;

  // Reference library: remembered, else the shared test split beside the checkout.
  state_.reference_folder = state_.settings.reference_folder;
  if (state_.reference_folder.empty() || !fs::is_directory(state_.reference_folder)) {
    std::string found;
    if (const char* env = std::getenv("STYLEERD_SHARED_DATA"); env && *env) {
      const fs::path p = fs::path(env) / "bandai2" / "test";
      if (fs::is_directory(p)) found = p.string();
    }
    if (found.empty()) {
      found = find_beside_executable(options.executable_path, "../shared/data/bandai2/test", true);
    }
    if (!found.empty()) state_.reference_folder = found;
  }
  state_.browser.folder =
      !state_.settings.browser_folder.empty() && fs::is_directory(state_.settings.browser_folder)
          ? state_.settings.browser_folder
          : fs::current_path().string();

  const std::string shader_dir = render::find_shader_dir(options.executable_path);
  if (shader_dir.empty()) {
    return Error{"cannot find the shaders/ folder (looked beside " + options.executable_path +
                 ", in the source tree and in $STYLEERD_SHADER_DIR)"};
  }
  if (Status s = renderer_.init(shader_dir); !s) return s;

  if (!options.script_path.empty()) {
    Result<std::vector<ScriptCommand>> script = load_script(options.script_path);
    if (!script) return Error{script.error()};
    script_ = std::move(script).value();
  }

  // --model, then $STYLEERD_MODEL (as for the CLI), then the last session's, then the
  // default beside the executable.
  std::string model = options.model_path;
  if (model.empty()) model = model_path_from_environment();
  if (model.empty()) model = state_.settings.model_path;
  state_.default_model_path = find_beside_executable(options.executable_path,
                                                     "assets/models/styleerd_default.model", false);
  if (model.empty()) model = state_.default_model_path;
  load_model(model);
  restore_session();

  // No file: the demo walk, for scripts too (a script's `open` replaces it).
  if (options.files.empty()) {
    open_demo();
  } else {
    for (const std::string& f : options.files) open_file(f);
  }
  return Status::Ok();
}

void Editor::begin_frame(double dt_seconds) {
  const int applied = jobs_.drain();
  pending_jobs_ = std::max(0, pending_jobs_ - applied);
  take_in_background_changes();
  update_mapping_view();

  if (script_play_frames_ > 0) {
    // Scripts step one clip frame per rendered frame, so results do not depend on speed.
    state_.playback.pause();
    const int next = state_.playback.frame_index() + 1;
    if (next >= state_.playback.num_frames() && state_.playback.loop()) {
      state_.playback.seek_frame(0);
    } else {
      state_.playback.seek_frame(next);
    }
    --script_play_frames_;
  } else {
    state_.playback.advance(dt_seconds);
  }
  if (state_.style.online) run_online();
  if (state_.follow_root && !state_.input.empty()) {
    // The camera target follows the input's root on the ground plane; each viewport adds
    // the offset of its own character when drawn.
    const glm::vec3 root =
        state_.input.root_position(state_.input.frame_at(state_.playback.time_seconds(), false));
    state_.camera.target.x = root.x;
    state_.camera.target.z = root.z;
  }
  if (worker_job_ && (state_.model.preparing || state_.model.stylizing))
    state_.model.fraction = static_cast<float>(worker_job_->fraction());
  if (frame_export_.active) continue_frame_export();
  if (motion_export_job_ && state_.progress.active) {
    const float f = static_cast<float>(motion_export_job_->fraction());
    char label[96];
    std::snprintf(label, sizeof label, "%.0f%%%s", 100.0 * f,
                  motion_export_job_->cancelled() ? " (cancelling)" : "");
    state_.progress.label = "Exporting " + motion_export_name_ + ": " + label;
    state_.progress.fraction = f;
  }
  poll_export_all();
  poll_teach();
  step_script();

  // Render rate over the last second.
  ++fps_window_frames_;
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - fps_window_start_).count();
  if (elapsed >= 1.0) {
    state_.render_fps = fps_window_frames_ / elapsed;
    fps_window_frames_ = 0;
    fps_window_start_ = now;
  }
}

void Editor::process_requests() {
  for (const std::string& label : state_.clipped_labels) {
    if (std::find(clipped_seen_.begin(), clipped_seen_.end(), label) == clipped_seen_.end())
      clipped_seen_.push_back(label);
  }
  Requests r = std::move(state_.requests);
  state_.requests = Requests{};
  // The window belongs to main.cpp, which reads these after the frame.
  state_.requests.window_width = r.window_width;
  state_.requests.window_height = r.window_height;
  if (r.open_demo) open_demo();
  for (const std::string& path : r.open_files) open_file(path);
  if (r.use_detected_labels && apply_detected_labels()) r.reprepare = true;
  // A new joint map re-prepares the take (prepare stylizes too); a refused one changes nothing.
  if (r.assign_joint && assign_joint(r.assign_joint->first, r.assign_joint->second))
    r.reprepare = true;
  if (r.load_joint_map && load_joint_map_file(*r.load_joint_map)) r.reprepare = true;
  if (r.reset_joint_map) {
    const bool had_map = !state_.style.joint_map.model_to_source.empty();
    reset_joint_map();
    r.reprepare = r.reprepare || had_map;
  }
  if (r.forget_rig_map) forget_rig_map();
  if (r.save_joint_map) save_joint_map_file(*r.save_joint_map);
  if (r.reprepare) request_prepare();
  if (r.restylize) request_stylize();
  if (r.online_changed) reset_online();
  if (r.rescan_references) rescan_references();
  if (r.load_reference) load_reference(*r.load_reference);
  if (r.export_motion) export_motion(*r.export_motion);
  if (r.export_frames_dir)
    start_frame_export(*r.export_frames_dir, r.export_frames_format, r.export_frames_count);
  if (r.screenshot) {
    state_.requests.screenshot = r.screenshot;  // taken in end_frame, after ImGui drew
  }
  if (r.frame_camera) frame_camera();
  if (r.mirror_take) mirror_take();
  if (r.select_take >= 0) switch_take(r.select_take);
  if (r.remove_take >= 0) remove_take(r.remove_take);
  if (r.export_all_dir) export_all(*r.export_all_dir, r.export_all_extension);
  if (r.cancel_export) batch_export_.cancel();
  if (r.cancel_export && motion_export_job_) motion_export_job_->cancel();
  if (r.cancel_export && frame_export_.active) {
    // Frames already handed to the worker are finished; none is started after this.
    frame_export_.end = frame_export_.next;
    frame_export_.total = frame_export_.next - frame_export_.first;
    frame_export_.cancelled = true;
  }
  if (r.open_teach) open_teach_dialog();
  if (r.start_teach) start_teach();
  if (r.stop_teach && state_.teach.running) {
    teach_job_.stop_and_keep();
    state_.teach.stopping = true;
    state_.info("Teach new style: stopping; the best state so far is kept");
  }
  if (r.cancel_teach && state_.teach.running) {
    teach_job_.cancel();
    state_.teach.stopping = true;
  }
  if (r.load_model && !state_.teach.running) {
    model_after_load_.remember = true;
    model_after_load_.fallback = state_.model.path;
    load_model(*r.load_model);
  }
  if (r.undo) undo();
  if (r.redo) redo();
  if (r.quit) quit_ = true;
  record_edits();
  update_mapping_view();
}

void Editor::restore_session() {
  const Settings& saved = state_.settings;
  StyleSettings& st = state_.style;
  auto index = [](const std::vector<std::string>& names, const std::string& name) {
    const auto it = std::find(names.begin(), names.end(), name);
    return it == names.end() ? -1 : static_cast<int>(it - names.begin());
  };
  if (const int a = index(st.styles, saved.style_a); a >= 0) st.style_a = a;
  st.style_b = index(st.styles, saved.style_b);
  st.alpha = saved.alpha;
  st.mix = saved.mix;
  state_.playback.set_speed(saved.speed);
  for (BodyDisplay d : {BodyDisplay::kMesh, BodyDisplay::kMeshAndBones, BodyDisplay::kBones})
    if (saved.body_display == body_display_name(d)) state_.body_display = d;
  state_.camera.yaw_rad = saved.camera_yaw_rad;
  state_.camera.pitch_rad = saved.camera_pitch_rad;
  session_zoom_ = saved.camera_zoom;
}

void Editor::drop_files(const std::vector<std::string>& paths) {
  for (const std::string& path : paths) state_.requests.open_files.push_back(path);
}

void Editor::open_file(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    // A folder (dropped, or from the file browser): every motion file in it, by name.
    Result<std::vector<BatchSource>> files = expand_batch_inputs({path}, false);
    if (!files) {
      state_.error("Cannot open " + files.error());
      ++script_failures_;
      return;
    }
    for (const BatchSource& f : *files) open_file(f.path);
    return;
  }
  // A take already in the bin is switched to, not read again.
  if (const int open = state_.bin.find(path, fs::path(path).stem().string()); open >= 0) {
    switch_take(open);
    return;
  }
  state_.loading = true;
  ++pending_jobs_;
  jobs_.submit([this, path] {
    Result<Clip> clip = read_motion(path);
    std::string error;
    Character character;
    if (!clip) {
      error = clip.error();
    } else if (clip->num_frames() < 2) {
      error = path + ": the clip has " + std::to_string(clip->num_frames()) +
              " frame(s); at least 2 are needed";
    } else if (std::string problem = clip->validate(); !problem.empty()) {
      error = path + ": " + problem;
    } else {
      character = make_character(std::move(clip).value(), path);
      load_character_mesh(character);
    }
    jobs_.post([this, path, error, c = std::move(character)]() mutable {
      state_.loading = false;
      if (!error.empty()) {
        state_.error("Cannot open " + error);
        ++script_failures_;  // counts only when a script runs
        return;
      }
      state_.settings.add_recent(path);
      const std::string problem = c.mesh_problem;
      const bool has_mesh = c.mesh != nullptr;
      const size_t triangles = has_mesh ? c.mesh->num_triangles() : 0;
      set_input(std::move(c), fs::path(path).stem().string());
      state_.info("Opened " + path +
                  (has_mesh ? " (skinned mesh, " + std::to_string(triangles) + " triangles)" : ""));
      if (!problem.empty()) state_.warn("Drawing bones only: " + problem);
    });
  });
}

void Editor::mirror_take() {
  if (state_.input.empty()) {
    state_.error("Mirror take: no take is open");
    ++script_failures_;
    return;
  }
  const std::string dir = config_dir();
  if (dir.empty()) {
    state_.error("Mirror take: no folder to write the mirrored take to (no config folder)");
    ++script_failures_;
    return;
  }
  const std::string source = state_.input.path.empty() ? state_.input_name : state_.input.path;
  // glTF takes keep their document (mesh, skin) in a .glb; a BVH stays a BVH.
  std::string name = mirrored_file_name(state_.input.path.empty() ? state_.input_name + ".bvh"
                                                                  : state_.input.path);
  if (fs::path(name).extension() == ".gltf") name = fs::path(name).replace_extension(".glb");
  const std::string model = state_.model.loaded ? state_.model.path : state_.default_model_path;
  state_.loading = true;
  ++pending_jobs_;
  jobs_.submit([this, clip = state_.input.clip, source, name, model, dir] {
    Result<MirroredClip> mirrored = mirror_for_user(clip, model);
    std::string path, error;
    if (!mirrored) {
      error = source + ": " + mirrored.error();
    } else {
      std::error_code ec;
      const fs::path folder = fs::path(dir) / "mirrored";
      fs::create_directories(folder, ec);
      // A new name: a file already there (an earlier mirror) is never written over.
      const fs::path stem = fs::path(name).stem(), ext = fs::path(name).extension();
      fs::path target = folder / name;
      for (int k = 2; fs::exists(target, ec); ++k) {
        target = folder / (stem.string() + "_" + std::to_string(k) + ext.string());
      }
      path = target.string();
      if (Status s = write_motion(mirrored->clip, path); !s) error = s.error();
    }
    jobs_.post([this, path, error, source, how = mirrored ? mirrored->how : std::string()] {
      state_.loading = false;
      if (!error.empty()) {
        state_.error("Cannot mirror " + error);
        ++script_failures_;
        return;
      }
      state_.info("Mirrored " + source + " left for right (" + how + "): " + path);
      open_file(path);
    });
  });
}

void Editor::open_demo() {
  if (const int open = state_.bin.find("", kDemoName); open >= 0) {
    switch_take(open);
    return;
  }
  Character demo = make_character(make_demo_walk(), "");
  set_input(std::move(demo), kDemoName);
  state_.info("Built-in demo: a procedural neutral walk");
}

void Editor::set_input(Character input, const std::string& name) {
  // A new take in the bin, current from now on. The demo walk only stands in for a file: the
  // first file opened takes its place (undo brings it back).
  stash_current_take();
  if (const int demo = state_.bin.find("", kDemoName); demo >= 0 && !input.path.empty()) {
    state_.bin.remove(demo);
  }
  Take take;
  take.path = input.path;
  take.name = name;
  take.num_frames = input.num_frames();
  take.fps = input.clip.fps;
  state_.bin.add(std::move(take));
  state_.input = std::move(input);
  state_.input_name = name;
  state_.stylized = Character{};
  state_.online = Character{};
  state_.model.prepared = false;
  state_.playback.set_clip(state_.input.num_frames(), state_.input.clip.fps);
  state_.playback.seek_frame(0);
  state_.style.curve_keys.clear();
  state_.style.use_curve = false;
  state_.style.detected = LabelReading{};
  ++input_generation_;
  guess_input_labels();
  apply_remembered_map();
  frame_camera();
  request_prepare();
  rescan_references();
}

void Editor::rescan_references() {
  state_.reference_files.clear();
  state_.reference_index = -1;
  const std::string& folder = state_.reference_folder;
  std::error_code ec;
  const StyleSettings& s = state_.style;
  std::vector<std::string> same_content, same_style;
  const bool has_folder = !folder.empty() && fs::is_directory(folder, ec);
  for (const fs::directory_entry& e :
       has_folder ? fs::directory_iterator(folder, ec) : fs::directory_iterator()) {
    if (!e.is_regular_file(ec) || !is_motion_file(e.path().string())) continue;
    const GuessedLabels labels = guess_labels(e.path().string(), s.styles, s.contents);
    if (s.style_a < 0 || labels.style != s.style_a) continue;
    (labels.content == s.content && s.content >= 0 ? same_content : same_style)
        .push_back(e.path().string());
  }
  std::sort(same_content.begin(), same_content.end());
  std::sort(same_style.begin(), same_style.end());
  // A taught style's own teaching clips first (the settings remember them per taught model);
  // then the folder's, same content first, other clips of the style after them.
  if (const auto model = state_.settings.taught_clips.find(state_.model.path);
      s.style_a >= 0 && model != state_.settings.taught_clips.end()) {
    if (const auto clips = model->second.find(s.styles[static_cast<size_t>(s.style_a)]);
        clips != model->second.end()) {
      for (const std::string& clip : clips->second)
        if (fs::is_regular_file(clip, ec)) state_.reference_files.push_back(clip);
    }
  }
  state_.reference_files.insert(state_.reference_files.end(), same_content.begin(),
                                same_content.end());
  state_.reference_files.insert(state_.reference_files.end(), same_style.begin(), same_style.end());
  if (!state_.reference_files.empty()) {
    state_.reference_index = 0;
    if (state_.reference.path != state_.reference_files[0])
      load_reference(state_.reference_files[0]);
  } else {
    state_.reference = Character{};
  }
}

void Editor::load_reference(const std::string& path) {
  ++pending_jobs_;
  jobs_.submit([this, path] {
    Result<Clip> clip = read_motion(path);
    std::string error = clip ? "" : clip.error();
    Character c;
    if (clip && clip->num_frames() > 0) {
      c = make_character(std::move(clip).value(), path);
      load_character_mesh(c);
    }
    jobs_.post([this, path, error, c = std::move(c)]() mutable {
      if (!error.empty()) {
        state_.error("Cannot open reference " + error);
        return;
      }
      if (!c.mesh_problem.empty()) state_.warn("Reference drawn as bones: " + c.mesh_problem);
      state_.reference = std::move(c);
      auto it = std::find(state_.reference_files.begin(), state_.reference_files.end(), path);
      if (it != state_.reference_files.end())
        state_.reference_index = static_cast<int>(it - state_.reference_files.begin());
    });
  });
}

void Editor::export_motion(const std::string& path) {
  if (state_.stylized.empty()) {
    state_.error("Nothing to export: no stylized clip yet" +
                 std::string(state_.model.loaded ? "" : " (no model is loaded)"));
    ++script_failures_;
    return;
  }
  if (state_.progress.active) {
    state_.error("Export: another export is running");
    ++script_failures_;
    return;
  }
  motion_export_name_ = fs::path(path).filename().string();
  state_.progress = {true, "Exporting " + motion_export_name_, 0.0f};
  ++pending_jobs_;
  // The pipeline's clip as it is (named after the input), so `styleerd stylize` with the same
  // settings writes the same bytes. Frame by frame progress; Cancel stops the write.
  Clip clip = state_.stylized.clip;
  motion_export_job_ = std::make_shared<JobProgress>();
  motion_export_job_->add_total(clip.num_frames());
  if (script_cancel_at_ >= 0.0) {
    // A script's `export-cancel-at`: a take's write may end within one rendered frame, so the
    // writer's own report cancels it at the share asked for, at a point that does not depend on
    // the frame rate.
    const int64_t at = static_cast<int64_t>(script_cancel_at_ * clip.num_frames());
    JobProgress* job = motion_export_job_.get();
    job->on_report = [job, at](int64_t done) {
      if (done >= at) job->cancel();
    };
    std::printf("script: cancelling at %.1f%%: %s\n", 100.0 * script_cancel_at_,
                ("Exporting " + motion_export_name_).c_str());
    std::fflush(stdout);
    script_cancel_at_ = -1.0;
    script_cancel_screenshot_.clear();
  }
  jobs_.submit([this, path, clip = std::move(clip), job = motion_export_job_] {
    const bool existed = fs::exists(path);
    Status status = write_motion(clip, path, job.get());
    jobs_.post([this, path, status, existed] {
      state_.progress = {};
      motion_export_job_.reset();
      if (is_cancelled(status)) {
        state_.warn("Export cancelled: " + path + " not written" +
                    (existed ? " (the file there is as it was)" : ""));
      } else if (!status) {
        state_.error("Export failed: " + status.error());
        ++script_failures_;
      } else {
        state_.info("Exported " + path);
      }
    });
  });
}

void Editor::shutdown(int window_width, int window_height) {
  write_status_file();
  state_.settings.reference_folder = state_.reference_folder;
  state_.settings.browser_folder = state_.browser.folder;
  state_.settings.follow_root = state_.follow_root;
  state_.settings.overlay = state_.overlay;
  const StyleSettings& st = state_.style;
  auto name = [](const std::vector<std::string>& names, int i) {
    return i >= 0 && i < static_cast<int>(names.size()) ? names[static_cast<size_t>(i)]
                                                        : std::string();
  };
  state_.settings.style_a = name(st.styles, st.style_a);
  state_.settings.style_b = name(st.styles, st.style_b);
  state_.settings.alpha = st.alpha;
  state_.settings.mix = st.mix;
  state_.settings.speed = state_.playback.speed();
  state_.settings.body_display = body_display_name(state_.body_display);
  state_.settings.camera_yaw_rad = state_.camera.yaw_rad;
  state_.settings.camera_pitch_rad = state_.camera.pitch_rad;
  state_.settings.camera_zoom =
      framed_distance_m_ > 0.0f ? state_.camera.distance_m / framed_distance_m_ : 1.0f;
  state_.settings.window_width = window_width;
  state_.settings.window_height = window_height;
  const std::string dir = config_dir();
  if (!dir.empty()) {
    if (Status s = state_.settings.save(dir + "/settings.json"); !s)
      std::fprintf(stderr, "styleerd-studio: %s\n", s.error().c_str());
  }
}

}  // namespace styleerd::studio
