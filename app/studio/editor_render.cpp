// The Editor's drawing side: the three viewports, screenshots and frame exports.
#include <algorithm>
#include <chrono>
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

double ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

render::CharacterDraw draw_of(const Character& c, int frame, glm::vec4 color) {
  render::CharacterDraw d;
  d.world_positions = c.positions(frame);
  d.parents = c.parents;
  d.color = color;
  d.bone_radius_m = c.bone_radius_m;
  return d;
}

}  // namespace

void Editor::draw_scene(int x, int y, int width, int height, bool export_mode, int only) {
  const double t = state_.playback.time_seconds();
  const int column = only >= 0 ? std::max(1, width) : std::max(1, (width - 2 * kGapPx) / 3);
  const float base_size = state_.input.empty() ? 1.7f : state_.input.size_m;
  for (int i = 0; i < 3; ++i) {
    if (only >= 0 && i != only) continue;
    render::ViewportDraw v;
    v.x_px = only >= 0 ? x : x + i * (column + kGapPx);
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
    const bool want_mesh = state_.body_display != BodyDisplay::kBones;
    const bool want_bones = state_.body_display != BodyDisplay::kMesh;
    if (c && !c->empty()) {
      render::CharacterDraw d = draw_of(*c, frame, color);
      if (offset != glm::vec3(0.0f)) {
        shifted.assign(d.world_positions.begin(), d.world_positions.end());
        for (glm::vec3& p : shifted) p += offset;
        d.world_positions = shifted;
      }
      // The stylized clip lies on the input's skeleton: it wears the input's mesh.
      std::shared_ptr<const SkinnedMesh> mesh = c->mesh;
      if (!mesh && i == 1) mesh = state_.input.mesh;
      const auto skin_start = std::chrono::steady_clock::now();
      const bool posed = want_mesh && mesh &&
                         pose_character_mesh(*c, *mesh, frame, offset, joint_world_, skinning_);
      if (profiling()) profile_.skinning_ms += ms_since(skin_start);
      if (posed) {
        d.mesh = std::move(mesh);
        d.skinning = skinning_;
        d.draw_bones = want_bones;
      }
      if (state_.follow_root && !d.world_positions.empty()) {
        const glm::vec3 root = d.world_positions[static_cast<size_t>(c->display_root)];
        v.camera.target.x = root.x;
        v.camera.target.z = root.z;
      }
      v.characters.push_back(d);
    }
    if (i == 1 && state_.overlay && !state_.input.empty()) {
      const int ghost_frame = state_.input.frame_at(t, false);
      render::CharacterDraw d = draw_of(state_.input, ghost_frame, kGhostColor);
      const auto skin_start = std::chrono::steady_clock::now();
      const bool posed = want_mesh && state_.input.mesh &&
                         pose_character_mesh(state_.input, *state_.input.mesh, ghost_frame,
                                             glm::vec3(0.0f), joint_world_, ghost_skinning_);
      if (profiling()) profile_.skinning_ms += ms_since(skin_start);
      if (posed) {
        d.mesh = state_.input.mesh;
        d.skinning = ghost_skinning_;
        d.draw_bones = want_bones;
      }
      v.characters.push_back(d);
    }
    // Each viewport frames its own character: the shared camera is set for the input, and a
    // character of another size is seen from proportionally further, over a grid of its scale.
    const float size = c && !c->empty() ? c->size_m : base_size;
    const float k = size / base_size;
    v.camera.distance_m *= k;
    v.camera.target.y *= k;
    v.ground_half_size_m = render::ground_half_size_for(size);
    v.grid_spacing_m = render::grid_spacing_for(size);
    v.ground_centre = v.camera.target;
    renderer_.draw(v);
    // What a frame export needs to turn this viewport's depth into metres.
    const glm::mat4 projection =
        v.camera.projection(static_cast<float>(column) / static_cast<float>(std::max(height, 1)));
    drawn_viewports_[static_cast<size_t>(i)] = {v.x_px - x, column, projection[2][2],
                                                projection[3][2], true};
  }
}

void Editor::render_viewports(int framebuffer_width, int framebuffer_height, float scale) {
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glViewport(0, 0, framebuffer_width, framebuffer_height);
  glClearColor(0.09f, 0.09f, 0.10f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  renderer_.collect_meshes();
  renderer_.reset_stats();
  const ViewportLayout& l = state_.layout;
  const int x = static_cast<int>(std::lround(l.x * scale));
  const int w = static_cast<int>(std::lround(l.width * scale));
  const int h = static_cast<int>(std::lround(l.height * scale));
  const int y = framebuffer_height - static_cast<int>(std::lround((l.y + l.height) * scale));
  if (w > 16 && h > 16) draw_scene(x, y, w, h, false);
  last_mesh_triangles_ = renderer_.mesh_triangles_drawn();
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
  const int frame = c.frame_at(state_.playback.time_seconds(), false);
  c.frame_bounds(frame, lo, hi);
  // The mesh reaches past the joints (the top of the head, the hands): frame its vertices.
  if (c.mesh && pose_character_mesh(c, *c.mesh, frame, glm::vec3(0.0f), joint_world_, skinning_)) {
    for (const MeshPrimitive& p : c.mesh->primitives) {
      for (size_t v = 0; v < p.num_vertices(); ++v) {
        const glm::vec3 q = skin_position(p, v, skinning_);
        lo = glm::min(lo, q);
        hi = glm::max(hi, q);
      }
    }
  }
  lo.y = std::min(lo.y, 0.0f);
  state_.camera.frame(lo, hi);
  // Three tall viewports side by side: leave some room around the character.
  state_.camera.distance_m *= 1.15f;
  framed_distance_m_ = state_.camera.distance_m;
  // The last session's zoom, once (framing again means the user wants the fit).
  state_.camera.distance_m =
      std::clamp(framed_distance_m_ * session_zoom_, render::OrbitCamera::kMinDistance,
                 render::OrbitCamera::kMaxDistance);
  session_zoom_ = 1.0f;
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
  // The chosen range (Export panel, `export-range`), or the first `count` frames of it.
  const int n = state_.playback.num_frames();
  const ExportSettings& settings = state_.export_settings;
  const int first = std::clamp(settings.first_frame, 0, std::max(0, n - 1));
  const int last = settings.last_frame < 0 ? n - 1 : std::clamp(settings.last_frame, first, n - 1);
  frame_export_.first = frame_export_.next = first;
  frame_export_.end = count > 0 ? std::min(first + count, last + 1) : last + 1;
  frame_export_.total = frame_export_.end - first;
  frame_export_.planned_end = frame_export_.end;
  frame_export_.viewport = settings.viewport;
  const float width_px = state_.layout.width * scale;
  frame_export_.width = std::max(
      64, static_cast<int>(settings.viewport >= 0 ? (width_px - 2 * kGapPx) / 3 : width_px));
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
  if (fe.next >= fe.end) {
    // Wait for the writes still queued on the worker.
    if (fe.written + (fe.error.empty() ? 0 : 1) >= fe.total || !fe.error.empty()) {
      fe.active = false;
      state_.progress = {};
      if (fe.error.empty() && fe.cancelled) {
        // Each frame's file is written whole (atomically) or not at all.
        char line[160];
        std::snprintf(line, sizeof line, "Frame export cancelled: %d of %d frames written",
                      fe.total, fe.planned_end - fe.first);
        std::string text = line;
        if (fe.total > 0) {
          std::snprintf(line, sizeof line, " (frames %d-%d, frame_%05d.%s to frame_%05d.%s)",
                        fe.first, fe.end - 1, fe.first, fe.format.c_str(), fe.end - 1,
                        fe.format.c_str());
          text += line;
        }
        std::snprintf(line, sizeof line, "; frames %d-%d not written", fe.end, fe.planned_end - 1);
        state_.warn(text + " to " + fe.folder + line);
      } else if (fe.error.empty()) {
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
  // The whole target first: the separators between viewports are transparent and infinitely
  // far, like everywhere else nothing is drawn.
  glDisable(GL_SCISSOR_TEST);
  glViewport(0, 0, fe.width, fe.height);
  glClearColor(0.0f, 0.0f, 0.0f, 0.0f);
  glClearDepth(1.0);
  glDepthMask(GL_TRUE);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  for (DrawnViewport& d : drawn_viewports_) d.drawn = false;
  draw_scene(0, 0, fe.width, fe.height, true, fe.viewport);
  offscreen_.read(export_rgba_, export_depth_);
  render::OffscreenTarget::unbind();

  // Depth to metres along each viewport's view axis (OpenGL perspective, window depth in
  // [0, 1]; every viewport has its own camera distance, so its own near and far planes).
  std::vector<float> depth_m(export_depth_.size(), std::numeric_limits<float>::infinity());
  const size_t row = static_cast<size_t>(fe.width);
  for (const DrawnViewport& v : drawn_viewports_) {
    if (!v.drawn) continue;
    for (size_t y = 0; y < static_cast<size_t>(fe.height); ++y) {
      for (int x = std::max(0, v.x_px); x < std::min(fe.width, v.x_px + v.width_px); ++x) {
        const size_t i = y * row + static_cast<size_t>(x);
        const float d = export_depth_[i];
        if (d < 1.0f) depth_m[i] = v.depth_b / ((2.0f * d - 1.0f) + v.depth_a);
      }
    }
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
