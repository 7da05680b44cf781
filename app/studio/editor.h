// Editor: carries out what the panels ask for (EditorState::requests): loading files on the
// worker thread, stylizing with the cached whole-clip decoder or online frame by frame,
// finding references, exporting, drawing the viewports and running scripts.
//
// Threading: the worker thread (JobQueue) owns `worker_stylizer_`; the main thread owns
// everything else, including `online_stylizer_` and every GL object. Results come back through
// the queue and are applied in begin_frame().
#pragma once

#include <array>
#include <atomic>
#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/studio/batch_export.h"
#include "app/studio/editor_state.h"
#include "app/studio/job_queue.h"
#include "app/studio/joint_mapping.h"
#include "app/studio/script.h"
#include "app/studio/teach_job.h"
#include "app/studio/undo_history.h"
#include "core/model/stylizer.h"
#include "core/pipeline/stylize_pipeline.h"
#include "render/offscreen_target.h"
#include "render/scene_renderer.h"

namespace styleerd::studio {

struct EditorOptions {
  std::string executable_path;
  std::vector<std::string> files;  // to open at start; empty: the demo
  std::string script_path;         // "" for interactive use
  std::string model_path;          // "" for settings / the default model
  std::string status_path;         // JSON written at exit (layout, model, counts), for tests
};

// The built-in demo walk's name (its take in the bin has no path).
inline constexpr const char* kDemoName = "demo_walk_normal";

class Editor {
 public:
  Editor();
  ~Editor();

  // Needs the GL context current. Loads settings, shaders, the model (in the background) and
  // the first files. Fails only when the shaders cannot be found or compiled, or the script
  // has an error.
  Status init(const EditorOptions& options);

  EditorState& state() { return state_; }
  // Files dropped onto the window (the GLFW drop callback, and the script's `drop`): opened
  // in order on the next frame, as from the file browser; the last one stays the input.
  void drop_files(const std::vector<std::string>& paths);

  // Start of a frame: applies finished background work, advances playback by dt_seconds (or
  // one clip frame when a script plays), runs the online stream, and steps the script.
  void begin_frame(double dt_seconds);
  // After the panels: carries out state().requests.
  void process_requests();
  // Draws the viewports into the window's framebuffer (size in pixels; scale = framebuffer
  // pixels per ImGui unit).
  void render_viewports(int framebuffer_width, int framebuffer_height, float scale);
  // After ImGui drew, before the swap: screenshots and frame exports read the framebuffer.
  void end_frame(int framebuffer_width, int framebuffer_height, float scale);

  bool should_quit() const { return quit_; }
  // While `measure-fps` times the parts of a frame: main.cpp times ImGui's draw too.
  bool profiling() const { return profile_frames_ > 0; }
  void add_imgui_ms(double ms) { profile_.imgui_ms += ms; }
  int exit_code() const { return exit_code_; }
  // Saves settings (and writes the status file when asked for).
  void shutdown(int window_width, int window_height);

 private:
  // Files and references (editor.cpp).
  void open_file(const std::string& path);
  void open_demo();
  // The current take mirrored left for right (mirror_take.h), written under the editor's
  // config folder (mirrored/, a new name, never over a file) and opened as a new take.
  void mirror_take();
  void restore_session();  // the last session's styles, alpha, mix, speed, display, camera
  void set_input(Character input, const std::string& name);
  void rescan_references();
  void load_reference(const std::string& path);
  void export_motion(const std::string& path);
  // The clip bin (editor_bin.cpp): the current take's clip and settings into its slot, another
  // take out of its slot, removing one, and Export all.
  void stash_current_take();
  void switch_take(int index);
  void show_take(int index);  // makes a take that is out of its slot the live one
  void remove_take(int index);
  void export_all(const std::string& folder, const std::string& extension);
  void poll_export_all();
  // Model and stylization (editor_stylize.cpp). Loading another model keeps the old one's
  // vocabulary until the new one is read; then every style index (the live settings and every
  // take's) follows its style's name into the new vocabulary.
  void load_model(const std::string& path);
  void apply_vocabulary(const std::vector<std::string>& styles,
                        const std::vector<std::string>& contents, int neutral);
  void remap_styles(const std::vector<std::string>& from, const std::vector<std::string>& to,
                    int neutral);
  void guess_input_labels();  // a new input: the file name's labels until prepared
  std::string label_file_name() const;
  void show_labels(const InputLabels& labels);  // the pipeline's choice, into the panel
  // How far the prepared input is from the training data, into the panel; a message the first
  // time it is far (kFarFromTrainingData).
  void show_distance(const FeatureDistance& distance);
  // The last run's held frames and the clip's (held_frames below), to the Style panel; warns
  // once when a lock that lets go where the stylized foot lifts held nothing.
  void show_held(std::pair<int, int> held);
  bool apply_detected_labels();  // "Use": true when they changed the input labels
  void request_prepare();
  void request_stylize();
  // The progress of the worker's next prepare or stylize pass (state_.model.fraction); the
  // pass before it, now stale, is cancelled.
  void start_worker_job(int64_t units);
  void reset_online();
  void run_online();
  // Drawing (editor_render.cpp).
  // The three viewports side by side in the rectangle, or only viewport `only` (0-2) filling it.
  void draw_scene(int x, int y, int width, int height, bool export_mode, int only = -1);
  void start_frame_export(const std::string& folder, const std::string& format, int count);
  void continue_frame_export();
  void write_screenshot(const std::string& path, int width, int height);
  void frame_camera();
  // The joint mapping (editor_mapping.cpp). The changes return false, with the reason in the
  // Mapping panel and the log, when the new map is refused; the take's map is kept then.
  void update_mapping_view();  // state_.mapping, when the clip, the model or the map changed
  bool assign_joint(const std::string& model_joint, const std::string& source_joint);
  bool load_joint_map_file(const std::string& path);
  void save_joint_map_file(const std::string& path);
  void reset_joint_map();
  void forget_rig_map();
  bool change_joint_map(JointMap next, const std::string& what);
  bool refuse_mapping(const std::string& message);
  void remember_map();          // the take's map for its rig (an empty one: forgotten)
  void apply_remembered_map();  // a new clip: the map remembered for its rig, if any
  // Teach new style (editor_teach.cpp). start_teach returns false, with the reason in the
  // dialog and the log, when it refuses.
  void open_teach_dialog();
  bool start_teach();
  bool refuse_teach(const std::string& message);
  void poll_teach();
  std::string teach_output_path() const;  // the dialog's, else beside the model
  // Undo and redo (editor_undo.cpp).
  EditSnapshot edit_snapshot() const;
  void restore_settings(const EditSnapshot& snapshot);
  void restore_snapshot(const EditSnapshot& snapshot);
  void take_in_background_changes();  // after the job results, before the panels
  void record_edits();                // after the panels' requests
  void undo();
  void redo();
  // Scripts (editor_script.cpp).
  void step_script();
  bool script_waiting() const;
  bool busy() const;
  void write_status_file() const;

  EditorState state_;
  EditorOptions options_;
  render::SceneRenderer renderer_;
  render::OffscreenTarget offscreen_;

  // Worker-thread objects (touched only inside jobs). The pipeline's label detector is the
  // motion judges beside the model, when they are there.
  std::unique_ptr<Stylizer> worker_stylizer_;
  std::unique_ptr<StylizePipeline> worker_pipeline_;
  // Main-thread objects.
  std::shared_ptr<Stylizer> online_stylizer_;
  std::unique_ptr<StylizeStream> online_stream_;
  std::shared_ptr<const PreparedInput> prepared_;  // the worker's last prepare, shared
  std::shared_ptr<JobProgress> worker_job_;        // the latest prepare or stylize pass
  LabelDetector detector_;  // the worker pipeline's label detector, for Export all's threads
  BatchExport batch_export_;
  std::shared_ptr<JobProgress> motion_export_job_;  // the single-take export being written
  std::string motion_export_name_;                  // its file name, for the progress label
  bool export_all_reported_ = true;                 // the last Export all's end has been shown
  InputLabels chosen_labels_;                       // what the pipeline chose for the current input
  bool style_given_ = false, content_given_ = false;  // picked by the user since it opened
  int neutral_style_ = -1;
  Skeleton model_skeleton_;
  std::vector<glm::vec3> fk_positions_;
  std::vector<glm::quat> fk_rotations_;
  Clip online_pose_;

  std::atomic<int> stylize_generation_{0};
  std::atomic<int> prepare_generation_{0};
  int pending_jobs_ = 0;
  bool restylize_after_prepare_ = false;  // jobs whose results have not been applied yet
  int input_generation_ = 0;              // bumped by set_input, to drop stale detections

  float framed_distance_m_ = 0.0f;  // the camera distance the last framing chose
  float session_zoom_ = 1.0f;       // the saved zoom, applied at the first framing

  RigMapStore rig_maps_;         // the maps remembered per rig, in the settings folder
  int mapping_generation_ = -1;  // what state_.mapping was made from
  bool mapping_model_ = false;
  JointMap mapping_map_;

  // Teach new style: the child process, and what follows the next model load (a taught
  // model: remember it in the settings, make its new style style A, and fall back to the model
  // it was taught from if it cannot be read).
  TeachJob teach_job_;
  struct ModelAfterLoad {
    bool remember = false;
    std::string select_style, fallback;
  } model_after_load_;

  UndoHistory history_;
  std::optional<EditSnapshot> pending_restore_;  // settings to restore once its clip is open

  // Frame export.
  struct FrameExport {
    bool active = false;
    std::string folder, format;
    int first = 0, next = 0, end = 0;  // frames [first, end); [next, end) still to draw
    int planned_end = 0;               // end before a cancel
    int total = 0, written = 0;
    int viewport = -1;  // -1: all three side by side
    bool cancelled = false;
    int width = 0, height = 0;
    std::string error;
  } frame_export_;
  std::vector<float> export_rgba_, export_depth_;
  struct DrawnViewport {
    int x_px = 0, width_px = 0;      // in the drawn rectangle
    float depth_a = 0, depth_b = 0;  // projection[2][2], [3][2]
    bool drawn = false;
  };
  std::array<DrawnViewport, 3> drawn_viewports_;
  // Scratch for posing skinned meshes (sized once per rig, reused every frame).
  std::vector<glm::mat4> joint_world_, skinning_, ghost_skinning_;

  // Script.
  std::vector<ScriptCommand> script_;
  size_t script_pc_ = 0;
  int script_play_frames_ = 0;
  int frames_rendered_ = 0;
  long long last_mesh_triangles_ = 0;      // skinned-mesh triangles in the last window frame
  std::vector<std::string> clipped_seen_;  // every label found cut off during the run
  int script_failures_ = 0;
  bool script_wait_teach_ = false;  // `wait`: until teaching ends too
  int script_wait_teach_step_ = 0;  // `teach-wait-step N`: until step N or the end
  double script_cancel_at_ = -1.0;  // `export-cancel-at X`: < 0 when none is set
  std::string script_cancel_screenshot_;
  bool screenshot_pending_ = false;
  int measure_frames_ = 0;
  std::chrono::steady_clock::time_point measure_start_;
  int measure_total_ = 0;
  double measured_fps_ = 0.0;
  double measure_cpu_start_s_ = 0.0;  // process CPU time (all threads) when measuring began
  double measured_cpu_ms_ = 0.0;      // CPU milliseconds a frame over the timed frames
  int profile_frames_ = 0;
  struct Profile {
    double skinning_ms = 0, imgui_ms = 0;
  } profile_;
  std::array<double, 6> measured_parts_ms_{};

  // Frame-rate meter.
  std::chrono::steady_clock::time_point fps_window_start_;
  int fps_window_frames_ = 0;

  bool quit_ = false;
  int exit_code_ = 0;

  // Last, so it is destroyed first: the worker stops before anything its jobs touch goes.
  JobQueue jobs_;
};

}  // namespace styleerd::studio
