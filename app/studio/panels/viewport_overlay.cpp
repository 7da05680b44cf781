// Labels over the three viewports and the camera's mouse controls.
#include <algorithm>
#include <filesystem>
#include <string>

#include <imgui.h>

#include "app/studio/panels/panels.h"

namespace styleerd::studio {

namespace {

std::string style_name(const StyleSettings& s, int index) {
  return index >= 0 && index < static_cast<int>(s.styles.size()) ? s.styles[index] : "?";
}

}  // namespace

void draw_viewport_overlay(EditorState& state) {
  const ViewportLayout& l = state.layout;
  if (l.width < 16 || l.height < 16) return;
  ImDrawList* draw = ImGui::GetBackgroundDrawList();
  const float gap = 2.0f;
  const float column = std::max(1.0f, (l.width - 2 * gap) / 3.0f);
  const StyleSettings& s = state.style;

  std::string labels[3];
  labels[0] = "Input  " + (state.input_name.empty() ? std::string("(no clip)") : state.input_name);
  if (s.style_b >= 0) {
    char buf[160];
    std::snprintf(buf, sizeof(buf), "Stylized  %s %.0f%% + %s %.0f%%, alpha %.2f",
                  style_name(s, s.style_a).c_str(), 100.0f * (1.0f - s.mix),
                  style_name(s, s.style_b).c_str(), 100.0f * s.mix, s.alpha);
    labels[1] = buf;
  } else {
    char buf[160];
    if (s.use_curve) {
      std::snprintf(buf, sizeof(buf), "Stylized  %s, alpha curve",
                    style_name(s, s.style_a).c_str());
    } else {
      std::snprintf(buf, sizeof(buf), "Stylized  %s, alpha %.2f", style_name(s, s.style_a).c_str(),
                    s.alpha);
    }
    labels[1] = buf;
  }
  if (s.online) labels[1] += ", online";
  labels[2] = "Reference  " + (state.reference.empty()
                                   ? std::string("(none)")
                                   : std::filesystem::path(state.reference.path).stem().string());
  const ImU32 colors[3] = {IM_COL32(130, 170, 240, 255), IM_COL32(250, 150, 60, 255),
                           IM_COL32(110, 215, 130, 255)};
  for (int i = 0; i < 3; ++i) {
    // Wrapped inside its own viewport, so a long label (a mix of two styles) is never cut.
    const ImVec2 origin(l.x + i * (column + gap) + 8.0f, l.y + 6.0f);
    const float wrap = std::max(column - 16.0f, 20.0f);
    const ImVec2 size = ImGui::CalcTextSize(labels[i].c_str(), nullptr, false, wrap);
    check_fit(state, "viewport label " + std::to_string(i), size.x, wrap);
    draw->AddRectFilled(ImVec2(origin.x - 4, origin.y - 2),
                        ImVec2(origin.x + size.x + 4, origin.y + size.y + 2),
                        IM_COL32(0, 0, 0, 140), 3.0f);
    draw->AddText(nullptr, 0.0f, origin, colors[i], labels[i].c_str(), nullptr, wrap);
  }
  // Say plainly why a viewport is empty.
  auto centre_text = [&](int i, const std::string& text) {
    const ImVec2 size = ImGui::CalcTextSize(text.c_str(), nullptr, false, column - 20);
    check_fit(state, "viewport message " + std::to_string(i), size.x, column - 20);
    const ImVec2 at(l.x + i * (column + gap) + 0.5f * (column - size.x),
                    l.y + std::max(40.0f, 0.45f * l.height - 0.5f * size.y));
    draw->AddText(nullptr, 0.0f, at, IM_COL32(235, 235, 235, 230), text.c_str(), nullptr,
                  column - 20);
  };
  if (!state.model.loaded) {
    centre_text(1, state.model.message.empty() ? "No model loaded" : state.model.message);
  } else if (state.model.preparing) {
    centre_text(1, "Preparing the clip...");
  } else if (!state.model.error.empty() && state.stylized.empty()) {
    centre_text(1, "Stylization failed: " + state.model.error);
  }
  if (state.reference.empty()) {
    centre_text(2, state.reference_folder.empty()
                       ? "No reference library: choose a folder in the Reference panel"
                       : "No clip of this style in the reference library");
  }
  if (state.loading) centre_text(0, "Loading...");

  // Camera: left drag orbits, right or middle drag (or shift + left) pans, wheel zooms,
  // double click frames the character.
  ImGuiIO& io = ImGui::GetIO();
  const ImVec2 m = io.MousePos;
  const bool inside = m.x >= l.x && m.x < l.x + l.width && m.y >= l.y && m.y < l.y + l.height;
  if (io.WantCaptureMouse || !inside) return;
  if (ImGui::IsMouseDragging(ImGuiMouseButton_Left) && !io.KeyShift) {
    state.camera.orbit(io.MouseDelta.x, io.MouseDelta.y);
  } else if (ImGui::IsMouseDragging(ImGuiMouseButton_Right) ||
             ImGui::IsMouseDragging(ImGuiMouseButton_Middle) ||
             (ImGui::IsMouseDragging(ImGuiMouseButton_Left) && io.KeyShift)) {
    state.camera.pan(io.MouseDelta.x, io.MouseDelta.y, l.height);
    state.follow_root = false;  // panning away from the root means the user wants it still
  }
  if (io.MouseWheel != 0.0f) state.camera.zoom(io.MouseWheel);
  if (ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) state.requests.frame_camera = true;
}

}  // namespace styleerd::studio
