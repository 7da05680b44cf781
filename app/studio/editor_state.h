// EditorState: everything the panels read and write (STYLE.md "UI"). Panels change values and
// raise requests; the Editor (editor.h) carries the requests out (loading, stylizing,
// exporting) and fills in the results. Panels own neither clips nor GL objects.
#pragma once

#include <deque>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "app/studio/character.h"
#include "app/studio/clip_bin.h"
#include "app/studio/playback.h"
#include "app/studio/settings.h"
#include "app/studio/take_edits.h"
#include "core/model/stylizer.h"
#include "core/motion/humanoid_match.h"
#include "core/motion/joint_map.h"
#include "render/orbit_camera.h"

namespace styleerd::studio {

struct Message {
  enum class Level { kInfo, kWarning, kError };
  Level level = Level::kInfo;
  std::string text;
};

// What a panel asks the Editor to do this frame.
struct Requests {
  std::vector<std::string> open_files;  // load as input, in order (the last one stays)
  bool open_demo = false;
  bool restylize = false;                     // style values changed: run the cached decoder again
  bool reprepare = false;                     // input style or content changed
  bool use_detected_labels = false;           // input labels from the judges' reading
  std::optional<std::string> load_reference;  // a file for the Reference viewport
  bool rescan_references = false;             // the reference folder or style A changed
  std::optional<std::string> export_motion;   // .bvh / .gltf / .glb
  std::optional<std::string> export_frames_dir;
  std::string export_frames_format = "png";  // "png" or "exr"
  int export_frames_count = 0;               // 0: every frame, else the first N
  std::optional<std::string> screenshot;     // .png of the whole window
  bool frame_camera = false;
  bool mirror_take = false;  // Edit > Mirror take: the current take left for right, a new take
  bool undo = false;         // Ctrl+Z, Edit > Undo
  bool redo = false;         // Ctrl+Shift+Z, Ctrl+Y, Edit > Redo
  bool online_changed = false;
  bool cancel_export = false;  // stop a frame export or Export all (what is written stays)
  int select_take = -1;        // the clip bin's take to make current
  int remove_take = -1;        // the take to take out of the bin
  std::optional<std::string> export_all_dir;  // every take with its settings, into a folder
  // The Mapping panel: drive a model joint by a source joint (kSynthesize: none), and the map
  // buttons.
  std::optional<std::pair<std::string, std::string>> assign_joint;  // model joint, source joint
  bool reset_joint_map = false;               // back to the automatic matching
  bool forget_rig_map = false;                // the map remembered for this rig is dropped
  std::optional<std::string> save_joint_map;  // the mapping as a joint map file
  std::optional<std::string> load_joint_map;
  std::string export_all_extension;  // ".bvh", ".gltf", ".glb"; "": each input's
  // Style > Teach new style: open the dialog (with the bin's takes), start teaching with the
  // dialog's values, stop keeping the best so far, cancel keeping nothing.
  bool open_teach = false;
  bool start_teach = false;
  bool stop_teach = false;
  bool cancel_teach = false;
  std::optional<std::string> load_model;    // a model file to use (Style > Use default model)
  int window_width = 0, window_height = 0;  // > 0: resize the window (scripts' `window`)
  bool quit = false;
};

// The file browser's state (panels/file_browser_panel.cpp).
struct FileBrowser {
  enum class Purpose {
    kOpenMotion,
    kChooseReferenceFolder,
    kExportMotion,
    kExportFrames,
    kExportAll
  };
  bool open = false;
  Purpose purpose = Purpose::kOpenMotion;
  std::string folder;
  char file_name[256] = "";
  std::string frames_format = "png";  // for kExportFrames
  std::vector<std::string> selected;  // kOpenMotion: the files ticked with Ctrl+click
  int export_all_format = 0;          // kExportAll: 0 each input's, 1 BVH, 2 glTF, 3 GLB
  std::string error;
};

// The current take's settings (take_edits.h: the edits and where the labels came from) and the
// model's vocabularies they index.
struct StyleSettings : TakeEdits, LabelOrigin {
  std::vector<std::string> styles;  // the model's vocabulary (or the dataset's when no model)
  std::vector<std::string> contents;
  bool online = false;
  // The user's joint assignments for the current take (joint_mapping.h): overrides of the
  // automatic matching, empty for none; "" as a source: synthesized.
  JointMap joint_map;
};

struct ModelStatus {
  bool loaded = false;
  std::string path;
  std::string message;     // why no model is loaded, or what was loaded
  bool preparing = false;  // prepare() running for the current input
  bool prepared = false;   // the cache is ready: sliders are live
  bool stylizing = false;
  float fraction = 0.0f;         // of the running prepare or stylize pass
  double last_stylize_ms = 0.0;  // whole-clip decoder pass, wall time
  double last_prepare_ms = 0.0;
  double online_step_ms = 0.0;  // last online step
  double online_mean_ms = 0.0;  // running mean over the stream
  long long online_steps = 0;
  std::string error;  // last stylization error, shown in the style panel
};

struct ExportProgress {
  bool active = false;
  std::string label;
  float fraction = 0.0f;
};

// What Export > frames writes: a frame range and one viewport or all three side by side.
struct ExportSettings {
  int first_frame = 0;
  int last_frame = -1;  // inclusive; -1: the clip's last
  int viewport = -1;    // -1: all three side by side, 0 input, 1 stylized, 2 reference
};

struct ViewportLayout {
  // Window areas in ImGui coordinates (pixels, origin top-left).
  float menu_height = 0.0f;
  float x = 0, y = 0, width = 0, height = 0;  // the three viewports together
};

// The Mapping panel's view of the current take (filled by the Editor when the clip, the model
// or the take's map changes).
struct MappingView {
  bool show = false;             // the Mapping window is open
  bool available = false;        // a clip and a model: rows and source_joints are filled
  std::string error;             // why the take's map cannot be used (the matcher's message)
  std::string refused;           // the last reassignment or load that was refused, and why
  std::vector<JointMatch> rows;  // every model joint, in model order
  std::vector<bool> optional;    // per row: may be synthesized
  std::vector<std::string> source_joints;  // the source skeleton's, in order
  int source_joint_count = 0, model_joint_count = 0;
  bool remembered = false;  // a map is stored for this rig
  // Why the stored map was not used on this take (unreadable, or it does not fit the clip);
  // empty when it was used or none is stored.
  std::string remembered_problem;
  std::vector<std::string> warnings;  // anatomy_warnings() of the mapping in use
  std::string rig_key;
  char path[512] = "";  // the Save / Load path field
};

// The Teach new style dialog (panels/teach_panel.cpp; the Editor runs it through TeachJob).
struct TeachDialog {
  bool show = false;
  char name[64] = "";
  char out_path[512] = "";         // "": beside the model, <model>_<name>.model
  char neutral_dir[512] = "";      // "": the command's default (the shared bandai2/train)
  int steps = 400;                 // kDefaultTeachSteps
  int neutral_takes = 0;           // 0: the command's default
  std::vector<std::string> clips;  // the candidates: the bin's takes that have a file
  std::vector<char> use;           // per clip: ticked
  std::string problem;             // why Teach is refused (shown in red), "" when none
  // The run (filled by the Editor every frame).
  bool running = false;
  bool stopping = false;  // Stop or Cancel pressed, waiting for the child to end
  int step = 0, steps_total = 0;
  double seconds = 0.0;
  double seconds_left = -1.0;  // < 0: not known yet
  std::string status;          // the command's last line
  std::string result;          // the last run's end: "Taught ...", "Cancelled ...", "Failed: ..."
  bool result_ok = false;
  bool result_error = false;  // failed (a cancel is neither ok nor an error)
  std::string out_running;    // the file the run will write
};

// How characters are drawn: the file's skinned mesh (where it has one), the mesh with the bones
// showing through, or the bones (capsules) alone. Characters without a mesh always show bones.
enum class BodyDisplay { kMesh, kMeshAndBones, kBones };
const char* body_display_name(BodyDisplay display);  // "mesh", "mesh+bones", "bones"

struct EditorState {
  // Documents.
  ClipBin bin;  // the open takes; the current one's clip and settings are the ones below
  Character input;
  std::string input_name;  // shown in labels and used for export names
  Character stylized;      // on the input's source skeleton, from the cached decoder
  Character online;        // online mode: model skeleton, filled frame by frame
  int online_frames_done = 0;
  Character reference;
  bool loading = false;

  Playback playback;
  render::OrbitCamera camera;
  bool follow_root = true;
  bool overlay = false;
  BodyDisplay body_display = BodyDisplay::kMesh;
  bool show_log = false;
  bool show_export = false;

  StyleSettings style;
  ModelStatus model;

  std::string reference_folder;
  std::vector<std::string> reference_files;  // matching content and style A, full paths
  int reference_index = -1;

  Settings settings;
  FileBrowser browser;
  ExportProgress progress;
  ExportSettings export_settings;
  MappingView mapping;
  TeachDialog teach;
  std::string default_model_path;  // the shipped model beside the editor ("" when not found)
  std::deque<Message> messages;    // newest last, at most kMaxMessages
  static constexpr size_t kMaxMessages = 200;
  std::string popup_error;  // shown in a modal until dismissed

  ViewportLayout layout;
  double render_fps = 0.0;  // measured over the last second
  bool ui_active = false;   // a control is held (a drag in progress): no undo step yet
  std::vector<std::string> clipped_labels;  // this frame's text that did not fit (check_fit)
  std::string undo_label, redo_label;       // the steps Edit > Undo / Redo would take ("": none)
  Requests requests;

  void info(std::string text);
  void warn(std::string text);   // in the log and the status line, no popup
  void error(std::string text);  // also raises the popup
};

}  // namespace styleerd::studio
