// Settings that persist between runs, as JSON in the config folder
// ($STYLEERD_STUDIO_CONFIG_DIR, else $XDG_CONFIG_HOME/styleerd-studio, else
// ~/.config/styleerd-studio); imgui.ini (panel layout) lives beside settings.json.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "core/motion/result.h"

namespace styleerd::studio {

struct Settings {
  static constexpr int kMaxRecentFiles = 10;

  std::string reference_folder;           // "" until chosen or found
  std::vector<std::string> recent_files;  // most recent first
  std::string browser_folder;             // where the file browser last was
  std::string model_path;                 // "" = the default model (a taught model once taught)
  // The clips each taught style was taught from, per taught model file (the Reference panel
  // shows them for that style).
  std::map<std::string, std::map<std::string, std::vector<std::string>>> taught_clips;
  int window_width = 1280;
  int window_height = 800;
  float side_panel_width = 330.0f;  // pixels
  float timeline_height = 170.0f;   // pixels
  bool follow_root = true;
  bool overlay = false;
  // The last session's look, restored at start: target styles by name ("" = the default /
  // none), alpha and mix in [0, 1], playback speed, how characters are drawn
  // ("mesh", "mesh+bones", "bones"), the camera's angles (radians) and its zoom (distance over
  // the distance that frames the character).
  std::string style_a, style_b;
  float alpha = 1.0f, mix = 0.5f, speed = 1.0f;
  std::string body_display = "mesh";
  float camera_yaw_rad = 0.6f, camera_pitch_rad = 0.18f, camera_zoom = 1.0f;

  // Puts path first in recent_files (once), keeping at most kMaxRecentFiles.
  void add_recent(const std::string& path);

  std::string to_json() const;
  // Unknown keys are ignored and missing ones keep their defaults; wrong types are an error
  // naming the key. `name` is used in messages.
  static Result<Settings> parse(const std::string& json_text, const std::string& name);
  static Result<Settings> load(const std::string& path);
  Status save(const std::string& path) const;  // atomically, creating the folder
};

// The config folder (see above); "" when no home folder is known.
std::string config_dir();

}  // namespace styleerd::studio
