#include <filesystem>

#include <imgui.h>

#include "app/studio/panels/panels.h"

namespace styleerd::studio {

void draw_menu_bar(EditorState& state) {
  if (!ImGui::BeginMainMenuBar()) return;
  if (ImGui::BeginMenu("File")) {
    if (ImGui::MenuItem("Open...", "Ctrl+O"))
      open_file_browser(state, FileBrowser::Purpose::kOpenMotion);
    if (ImGui::MenuItem("Open demo walk")) state.requests.open_demo = true;
    if (ImGui::BeginMenu("Recent files", !state.settings.recent_files.empty())) {
      for (const std::string& path : state.settings.recent_files) {
        if (ImGui::MenuItem(path.c_str())) state.requests.open_files.push_back(path);
      }
      ImGui::EndMenu();
    }
    ImGui::Separator();
    if (ImGui::MenuItem("Export...", "Ctrl+E")) state.show_export = true;
    if (ImGui::MenuItem("Save screenshot")) {
      state.requests.screenshot =
          (std::filesystem::path(state.browser.folder) / "styleerd_studio_screenshot.png").string();
    }
    ImGui::Separator();
    if (ImGui::MenuItem("Quit", "Ctrl+Q")) state.requests.quit = true;
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("View")) {
    ImGui::MenuItem("Overlay stylized on input", "O", &state.overlay);
    ImGui::MenuItem("Follow root", "R", &state.follow_root);
    if (ImGui::MenuItem("Frame character", "F")) state.requests.frame_camera = true;
    ImGui::Separator();
    ImGui::SetNextItemWidth(140);
    ImGui::SliderFloat("Inspector width", &state.settings.side_panel_width, 220.0f, 640.0f,
                       "%.0f px");
    ImGui::SetNextItemWidth(140);
    ImGui::SliderFloat("Timeline height", &state.settings.timeline_height, 120.0f, 400.0f,
                       "%.0f px");
    ImGui::Separator();
    ImGui::MenuItem("Export window", nullptr, &state.show_export);
    ImGui::MenuItem("Log", nullptr, &state.show_log);
    ImGui::EndMenu();
  }
  // Right side: the model and the render rate at a glance.
  const std::string right =
      (state.model.loaded ? state.model.message : std::string("No model loaded")) + "   " +
      std::to_string(static_cast<int>(state.render_fps + 0.5)) + " fps";
  ImGui::SameLine(ImGui::GetWindowWidth() - ImGui::CalcTextSize(right.c_str()).x - 16.0f);
  ImGui::TextDisabled("%s", right.c_str());
  ImGui::EndMainMenuBar();
}

}  // namespace styleerd::studio
