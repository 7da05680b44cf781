#include "app/studio/settings.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "app/studio/playback.h"
#include "core/io/atomic_file.h"

namespace styleerd::studio {

namespace {

using nlohmann::json;

template <typename T>
Status read_key(const json& j, const char* key, T& value, const std::string& name) {
  auto it = j.find(key);
  if (it == j.end() || it->is_null()) return Status::Ok();
  try {
    value = it->get<T>();
  } catch (const json::exception&) {
    return Error{name + ": setting '" + key + "' has the wrong type"};
  }
  return Status::Ok();
}

}  // namespace

void Settings::add_recent(const std::string& path) {
  recent_files.erase(std::remove(recent_files.begin(), recent_files.end(), path),
                     recent_files.end());
  recent_files.insert(recent_files.begin(), path);
  if (recent_files.size() > kMaxRecentFiles) recent_files.resize(kMaxRecentFiles);
}

std::string Settings::to_json() const {
  json j;
  j["reference_folder"] = reference_folder;
  j["recent_files"] = recent_files;
  j["browser_folder"] = browser_folder;
  j["model_path"] = model_path;
  j["taught_clips"] = taught_clips;
  j["window_width"] = window_width;
  j["window_height"] = window_height;
  j["side_panel_width"] = side_panel_width;
  j["timeline_height"] = timeline_height;
  j["follow_root"] = follow_root;
  j["overlay"] = overlay;
  j["style_a"] = style_a;
  j["style_b"] = style_b;
  j["alpha"] = alpha;
  j["mix"] = mix;
  j["speed"] = speed;
  j["body_display"] = body_display;
  j["camera_yaw_rad"] = camera_yaw_rad;
  j["camera_pitch_rad"] = camera_pitch_rad;
  j["camera_zoom"] = camera_zoom;
  return j.dump(2) + "\n";
}

Result<Settings> Settings::parse(const std::string& json_text, const std::string& name) {
  json j = json::parse(json_text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return Error{name + ": not valid JSON"};
  if (!j.is_object()) return Error{name + ": expected a JSON object"};
  Settings s;
  Status status;
  if (!(status = read_key(j, "reference_folder", s.reference_folder, name)))
    return Error{status.error()};
  if (!(status = read_key(j, "recent_files", s.recent_files, name))) return Error{status.error()};
  if (!(status = read_key(j, "browser_folder", s.browser_folder, name)))
    return Error{status.error()};
  if (!(status = read_key(j, "model_path", s.model_path, name))) return Error{status.error()};
  if (!(status = read_key(j, "taught_clips", s.taught_clips, name))) return Error{status.error()};
  if (!(status = read_key(j, "window_width", s.window_width, name))) return Error{status.error()};
  if (!(status = read_key(j, "window_height", s.window_height, name))) return Error{status.error()};
  if (!(status = read_key(j, "side_panel_width", s.side_panel_width, name)))
    return Error{status.error()};
  if (!(status = read_key(j, "timeline_height", s.timeline_height, name)))
    return Error{status.error()};
  if (!(status = read_key(j, "follow_root", s.follow_root, name))) return Error{status.error()};
  if (!(status = read_key(j, "overlay", s.overlay, name))) return Error{status.error()};
  if (!(status = read_key(j, "style_a", s.style_a, name))) return Error{status.error()};
  if (!(status = read_key(j, "style_b", s.style_b, name))) return Error{status.error()};
  if (!(status = read_key(j, "alpha", s.alpha, name))) return Error{status.error()};
  if (!(status = read_key(j, "mix", s.mix, name))) return Error{status.error()};
  if (!(status = read_key(j, "speed", s.speed, name))) return Error{status.error()};
  if (!(status = read_key(j, "body_display", s.body_display, name))) return Error{status.error()};
  if (!(status = read_key(j, "camera_yaw_rad", s.camera_yaw_rad, name)))
    return Error{status.error()};
  if (!(status = read_key(j, "camera_pitch_rad", s.camera_pitch_rad, name)))
    return Error{status.error()};
  if (!(status = read_key(j, "camera_zoom", s.camera_zoom, name))) return Error{status.error()};
  auto finite_in = [](float v, float lo, float hi, float fallback) {
    return std::isfinite(v) ? std::clamp(v, lo, hi) : fallback;
  };
  s.alpha = finite_in(s.alpha, 0.0f, 1.0f, 1.0f);
  s.mix = finite_in(s.mix, 0.0f, 1.0f, 0.5f);
  s.speed = finite_in(s.speed, Playback::kMinSpeed, Playback::kMaxSpeed, 1.0f);
  s.camera_yaw_rad = finite_in(s.camera_yaw_rad, -1000.0f, 1000.0f, 0.6f);
  s.camera_pitch_rad = finite_in(s.camera_pitch_rad, -1.5f, 1.5f, 0.18f);
  s.camera_zoom = finite_in(s.camera_zoom, 0.05f, 20.0f, 1.0f);
  if (s.body_display != "mesh" && s.body_display != "mesh+bones" && s.body_display != "bones")
    s.body_display = "mesh";
  // Keep sizes usable whatever the file says.
  s.window_width = std::clamp(s.window_width, 640, 8192);
  s.window_height = std::clamp(s.window_height, 480, 8192);
  s.side_panel_width = std::clamp(s.side_panel_width, 200.0f, 1000.0f);
  s.timeline_height = std::clamp(s.timeline_height, 100.0f, 600.0f);
  if (s.recent_files.size() > kMaxRecentFiles) s.recent_files.resize(kMaxRecentFiles);
  return s;
}

Result<Settings> Settings::load(const std::string& path) {
  Result<std::string> text = read_file_bytes(path);
  if (!text) return Error{text.error()};
  return parse(*text, path);
}

Status Settings::save(const std::string& path) const {
  std::error_code ec;
  std::filesystem::create_directories(std::filesystem::path(path).parent_path(), ec);
  if (ec) return Error{path + ": cannot create the folder: " + ec.message()};
  return write_file_atomically(path, to_json());
}

std::string config_dir() {
  if (const char* dir = std::getenv("STYLEERD_STUDIO_CONFIG_DIR"); dir && *dir) return dir;
  if (const char* xdg = std::getenv("XDG_CONFIG_HOME"); xdg && *xdg)
    return std::string(xdg) + "/styleerd-studio";
  if (const char* home = std::getenv("HOME"); home && *home)
    return std::string(home) + "/.config/styleerd-studio";
  return "";
}

}  // namespace styleerd::studio
