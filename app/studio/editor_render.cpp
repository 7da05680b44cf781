// The Editor's drawing side: the three viewports, screenshots and frame exports.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "app/studio/editor.h"
#include "render/gl.h"
#include "render/image_writer.h"

namespace styleerd::studio {

namespace {

const glm::vec4 kInputColor(0.45f, 0.62f, 0.92f, 1.0f);
const glm::vec4 kStylizedColor(0.98f, 0.56f, 0.20f, 1.0f);
const glm::vec4 kReferenceColor(0.40f, 0.82f, 0.48f, 1.0f);
const glm::vec4 kGhostColor(0.55f, 0.68f, 0.95f, 0.30f);
constexpr int kGapPx = 2;

render::CharacterDraw draw_of(const Character& c, int frame, glm::vec4 color) {
  render::CharacterDraw d;
  d.world_positions = c.positions(frame);
  d.parents = c.parents;
  d.color = color;
  d.bone_radius_m = c.bone_radius_m;
  return d;
}

}  // namespace

void Editor::draw_scene(int x, int y, int width, int height, bool export_mode) {
  const double t = state_.playback.time_seconds();
  const int column = std::max(1, (width - 2 * kGapPx) / 3);
  for (int i = 0; i < 3; ++i) {
    render::ViewportDraw v;
    v.x_px = x + i * (column + kGapPx);
    v.y_px = y;
    v.width_px = column;
    v.height_px = height;
    v.camera = state_.camera;
    if (export_mode) v.background.a = 0.0f;

    // The character of this viewport; positions are copied only for the reference, whose
    // path is moved to start where the input starts.
    const Character* c = nullptr;
    int frame = 0;
    glm::vec4 color;
    if (i == 0) {
      c = &state_.input;
      frame = c->frame_at(t, false);
      color = kInputColor;
    } else if (i == 1) {
      if (state_.style.online && !state_.online.empty()) {
        c = &state_.online;
        frame = std::min(c->frame_at(t, false), state_.online_frames_done - 1);
        if (frame < 0) c = nullptr;
      } else {
        c = &state_.stylized;
        frame = c->frame_at(t, false);
      }
      color = kStylizedColor;
    } else {
      c = &state_.reference;
      frame = c->frame_at(t, true);
      color = kReferenceColor;
    }
    glm::vec3 offset(0.0f);
    if (i == 2 && c && !c->empty() && !state_.input.empty()) {
      const glm::vec3 a = state_.input.root_position(0), b = c->root_position(0);
      offset = glm::vec3(a.x - b.x, 0.0f, a.z - b.z);
    }
    std::vector<glm::vec3> shifted;
    if (c && !c->empty()) {
      render::CharacterDraw d = draw_of(*c, frame, color);
      if (offset != glm::vec3(0.0f)) {
        shifted.assign(d.world_positions.begin(), d.world_positions.end());
        for (glm::vec3& p : shifted) p += offset;
        d.world_positions = shifted;
      }
      if (state_.follow_root && !d.world_positions.empty()) {
        const glm::vec3 root = d.world_positions[static_cast<size_t>(c->display_root)];
        v.camera.target.x = root.x;
        v.camera.target.z = root.z;
      }
      v.characters.push_back(d);
    }
    if (i == 1 && state_.overlay && !state_.input.empty()) {
      v.characters.push_back(draw_of(state_.input, state_.input.frame_at(t, false), kGhostColor));
    }
    v.ground_centre = v.camera.target;
    renderer_.draw(v);
  }
}

void Editor::render_viewports(int framebuffer_width, int framebuffer_height, float scale) {
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glViewport(0, 0, framebuffer_width, framebuffer_height);
  glClearColor(0.09f, 0.09f, 0.10f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  const ViewportLayout& l = state_.layout;
  const int x = static_cast<int>(std::lround(l.x * scale));
  const int w = static_cast<int>(std::lround(l.width * scale));
  const int h = static_cast<int>(std::lround(l.height * scale));
  const int y = framebuffer_height - static_cast<int>(std::lround((l.y + l.height) * scale));
  if (w > 16 && h > 16) draw_scene(x, y, w, h, false);
  ++frames_rendered_;
}

void Editor::end_frame(int framebuffer_width, int framebuffer_height, float /*scale*/) {
  if (state_.requests.screenshot) {
    write_screenshot(*state_.requests.screenshot, framebuffer_width, framebuffer_height);
    state_.requests.screenshot.reset();
    screenshot_pending_ = false;
  }
}

void Editor::write_screenshot(const std::string& path, int width, int height) {
  std::vector<unsigned char> rgb;
  render::read_window_rgb(width, height, rgb);
  if (Status s = render::write_png(path, width, height, 3, rgb); !s) {
    state_.error("Screenshot failed: " + s.error());
    ++script_failures_;
  } else {
    state_.info("Saved screenshot " + path);
  }
}

void Editor::frame_camera() {
  const Character& c = state_.input;
  if (c.empty()) return;
  glm::vec3 lo, hi;
  c.frame_bounds(c.frame_at(state_.playback.time_seconds(), false), lo, hi);
  lo.y = std::min(lo.y, 0.0f);
  state_.camera.frame(lo, hi);
  // Three tall viewports side by side: leave some room around the character.
  state_.camera.distance_m *= 1.15f;
}

void Editor::start_frame_export(const std::string& folder, const std::string& format, int count) {
  if (state_.input.empty()) {
    state_.error("Nothing to export: no clip is open");
    ++script_failures_;
    return;
  }
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec || !std::filesystem::is_directory(folder)) {
    state_.error("Cannot export frames: cannot create the folder " + folder);
    ++script_failures_;
    return;
  }
  const float scale = 1.0f;
  frame_export_ = FrameExport{};
  frame_export_.active = true;
  frame_export_.folder = folder;
  frame_export_.format = format;
  frame_export_.total =
      count > 0 ? std::min(count, state_.playback.num_frames()) : state_.playback.num_frames();
  frame_export_.width = std::max(64, static_cast<int>(state_.layout.width * scale));
  frame_export_.height = std::max(64, static_cast<int>(state_.layout.height * scale));
  if (Status s = offscreen_.resize(frame_export_.width, frame_export_.height); !s) {
    state_.error("Cannot export frames: " + s.error());
    frame_export_.active = false;
    ++script_failures_;
    return;
  }
  state_.playback.pause();
  state_.progress = {true, "Exporting frames to " + folder, 0.0f};
}

void Editor::continue_frame_export() {
  FrameExport& fe = frame_export_;
  if (fe.next >= fe.total) {
    // Wait for the writes still queued on the worker.
    if (fe.written + (fe.error.empty() ? 0 : 1) >= fe.total || !fe.error.empty()) {
      fe.active = false;
      state_.progress = {};
      if (fe.error.empty()) {
        state_.info("Exported " + std::to_string(fe.total) + " frames to " + fe.folder);
      } else {
        state_.error("Frame export failed: " + fe.error);
        ++script_failures_;
      }
    }
    return;
  }
  // One frame per UI frame keeps the editor responsive and the progress bar moving.
  const int k = fe.next++;
  state_.playback.seek_frame(k);
  offscreen_.bind();
  draw_scene(0, 0, fe.width, fe.height, true);
  offscreen_.read(export_rgba_, export_depth_);
  render::OffscreenTarget::unbind();

  // Depth to metres along the view axis (OpenGL perspective, window depth in [0, 1]).
  const float aspect =
      static_cast<float>(std::max(1, (fe.width - 2 * kGapPx) / 3)) / static_cast<float>(fe.height);
  const glm::mat4 p = state_.camera.projection(aspect);
  const float a = p[2][2], b = p[3][2];
  std::vector<float> depth_m(export_depth_.size());
  for (size_t i = 0; i < depth_m.size(); ++i) {
    const float d = export_depth_[i];
    depth_m[i] = d >= 1.0f ? std::numeric_limits<float>::infinity() : b / ((2.0f * d - 1.0f) + a);
  }
  char name[64];
  std::snprintf(name, sizeof(name), "frame_%05d.%s", k, fe.format.c_str());
  const std::string path = (std::filesystem::path(fe.folder) / name).string();
  ++pending_jobs_;
  jobs_.submit([this, path, width = fe.width, height = fe.height, format = fe.format,
                rgba = export_rgba_, depth = std::move(depth_m)] {
    Status s;
    if (format == "exr") {
      s = render::write_exr(path, width, height, rgba, depth);
    } else {
      std::vector<unsigned char> bytes(rgba.size());
      render::rgba_float_to_bytes(rgba, bytes);
      s = render::write_png(path, width, height, 4, bytes);
    }
    jobs_.post([this, s] {
      if (!s) frame_export_.error = s.error();
      ++frame_export_.written;
      state_.progress.fraction =
          static_cast<float>(frame_export_.written) / static_cast<float>(frame_export_.total);
    });
  });
}

}  // namespace styleerd::studio
