#include <algorithm>
#include <filesystem>

#include <imgui.h>

#include "app/studio/panels/panels.h"

namespace styleerd::studio {

void draw_menu_bar(EditorState& state) {
  if (!ImGui::BeginMainMenuBar()) return;
  if (ImGui::BeginMenu("File")) {
    if (ImGui::MenuItem("Open...", "Ctrl+O"))
      open_file_browser(state, FileBrowser::Purpose::kOpenMotion);
    tooltip("Open a BVH, glTF or GLB clip as the input (or drop files on the window)");
    if (ImGui::MenuItem("Open demo walk")) state.requests.open_demo = true;
    tooltip("The built-in procedural neutral walk");
    if (ImGui::BeginMenu("Recent files", !state.settings.recent_files.empty())) {
      for (const std::string& path : state.settings.recent_files) {
        if (ImGui::MenuItem(path.c_str())) state.requests.open_files.push_back(path);
      }
      ImGui::EndMenu();
    }
    ImGui::Separator();
    if (ImGui::MenuItem("Export...", "Ctrl+E")) state.show_export = true;
    tooltip("The stylized motion as BVH / glTF / GLB, or rendered frames as PNG / EXR");
    if (ImGui::MenuItem("Save screenshot")) {
      state.requests.screenshot =
          (std::filesystem::path(state.browser.folder) / "styleerd_studio_screenshot.png").string();
    }
    tooltip("A PNG of the whole window in the file browser's folder");
    ImGui::Separator();
    if (ImGui::MenuItem("Quit", "Ctrl+Q")) state.requests.quit = true;
    tooltip("Close the editor (settings and this session's look are kept)");
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Edit")) {
    const std::string undo = state.undo_label.empty() ? "Undo" : "Undo " + state.undo_label;
    const std::string redo = state.redo_label.empty() ? "Redo" : "Redo " + state.redo_label;
    if (ImGui::MenuItem(undo.c_str(), "Ctrl+Z", false, !state.undo_label.empty()))
      state.requests.undo = true;
    tooltip(
        "Take back the last edit: labels, styles, alpha, mix, alpha keys, foot lock, the joint "
        "map or the opened clip");
    if (ImGui::MenuItem(redo.c_str(), "Ctrl+Shift+Z", false, !state.redo_label.empty()))
      state.requests.redo = true;
    tooltip("Do the undone edit again (also Ctrl+Y)");
    ImGui::Separator();
    if (ImGui::MenuItem("Mirror take", nullptr, false, !state.input.empty() && !state.loading))
      state.requests.mirror_take = true;
    tooltip(
        "A new take: the current one mirrored left for right (a raised left hand becomes a "
        "raised right hand; joints paired by name, else by where they hang), saved in the "
        "editor's folder");
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Style")) {
    if (ImGui::MenuItem(state.teach.running ? "Teach new style (running)..." : "Teach new style...",
                        nullptr, false, state.model.loaded || state.teach.running))
      state.requests.open_teach = true;
    tooltip(
        "Add a style to a copy of the model, taught from a few clips of it (the clip bin's "
        "takes), in the background");
    const bool is_default = state.model.path == state.default_model_path;
    if (ImGui::MenuItem("Use the default model", nullptr, false,
                        !state.default_model_path.empty() && !is_default && !state.teach.running))
      state.requests.load_model = state.default_model_path;
    tooltip("Go back to the shipped model (a taught model stays in its file)");
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("View")) {
    if (ImGui::BeginMenu("Characters")) {
      const BodyDisplay modes[] = {BodyDisplay::kMesh, BodyDisplay::kMeshAndBones,
                                   BodyDisplay::kBones};
      const char* labels[] = {"Mesh", "Mesh and bones", "Bones only"};
      for (int i = 0; i < 3; ++i) {
        if (ImGui::MenuItem(labels[i], i == 0 ? "B cycles" : nullptr,
                            state.body_display == modes[i]))
          state.body_display = modes[i];
        tooltip("How characters are drawn; a BVH character has bones only");
      }
      ImGui::EndMenu();
    }
    ImGui::MenuItem("Overlay stylized on input", "O", &state.overlay);
    tooltip("Draw the input as a ghost in the Stylized viewport");
    ImGui::MenuItem("Follow root", "R", &state.follow_root);
    tooltip("The cameras follow each character's hips across the floor");
    if (ImGui::MenuItem("Frame character", "F")) state.requests.frame_camera = true;
    tooltip("Fit the camera to the character (or double click a viewport)");
    ImGui::Separator();
    ImGui::SetNextItemWidth(140);
    ImGui::SliderFloat("Inspector width", &state.settings.side_panel_width, 220.0f, 640.0f,
                       "%.0f px");
    tooltip("Width of the Style and Reference panels on the right");
    ImGui::SetNextItemWidth(140);
    ImGui::SliderFloat("Timeline height", &state.settings.timeline_height, 120.0f, 400.0f,
                       "%.0f px");
    tooltip("Height of the timeline and alpha curve below the viewports");
    ImGui::Separator();
    ImGui::MenuItem("Export window", "Ctrl+E", &state.show_export);
    tooltip("Show the export options");
    ImGui::MenuItem("Mapping", nullptr, &state.mapping.show);
    tooltip(
        "Which joint of the clip drives each model joint, and how it was chosen; reassign "
        "joints, save or load a joint map");
    ImGui::MenuItem("Log", nullptr, &state.show_log);
    tooltip("Every message of this session, errors in red");
    ImGui::EndMenu();
  }
  // Right side: the model and the render rate at a glance; only the rate when the window is
  // too narrow for both (the model's name is in the Style panel too).
  const std::string fps = std::to_string(static_cast<int>(state.render_fps + 0.5)) + " fps";
  std::string right =
      (state.model.loaded ? state.model.message : std::string("No model loaded")) + "   " + fps;
  const float start = ImGui::GetCursorPosX() + 16.0f;
  if (ImGui::GetWindowWidth() - ImGui::CalcTextSize(right.c_str()).x - 16.0f < start) right = fps;
  const float x = ImGui::GetWindowWidth() - ImGui::CalcTextSize(right.c_str()).x - 16.0f;
  check_fit(state, "menu bar status", ImGui::CalcTextSize(right.c_str()).x,
            ImGui::GetWindowWidth() - start - 16.0f);
  ImGui::SameLine(std::max(x, start));
  ImGui::TextDisabled("%s", right.c_str());
  ImGui::EndMainMenuBar();
}

}  // namespace styleerd::studio
