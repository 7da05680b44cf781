// Export: the stylized clip as BVH / glTF / GLB on its source skeleton, and rendered frames
// of the viewports as PNG or OpenEXR (half RGBA + depth).
#include <algorithm>
#include <cstring>
#include <filesystem>
#include <string>

#include <imgui.h>

#include "app/studio/panels/panels.h"

namespace styleerd::studio {

void draw_export_panel(EditorState& state) {
  // Top right of the viewports; the Log opens bottom left, so the two never overlap.
  const ImVec2 display = ImGui::GetIO().DisplaySize;
  ImGui::SetNextWindowSize(ImVec2(400, 300), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowPos(
      ImVec2(std::max(10.0f, display.x - state.settings.side_panel_width - 410.0f),
             state.layout.menu_height + 30.0f),
      ImGuiCond_FirstUseEver);
  if (!ImGui::Begin("Export", &state.show_export)) {
    ImGui::End();
    return;
  }
  keep_inside_display();
  static int motion_format = 0;  // 0 BVH, 1 glTF, 2 GLB
  static int frame_format = 0;   // 0 PNG, 1 EXR
  ImGui::TextUnformatted("Stylized motion (source skeleton)");
  ImGui::RadioButton("BVH", &motion_format, 0);
  tooltip("Biovision hierarchy: the skeleton and its motion as text");
  ImGui::SameLine();
  ImGui::RadioButton("glTF", &motion_format, 1);
  tooltip("glTF 2.0 as JSON with the buffer inside; a glTF input keeps its mesh and skin");
  ImGui::SameLine();
  ImGui::RadioButton("GLB", &motion_format, 2);
  tooltip("glTF 2.0 in one binary file; a glTF input keeps its mesh and skin");
  ImGui::BeginDisabled(state.stylized.empty() || state.progress.active);
  if (ImGui::Button("Export motion...")) {
    const char* ext[] = {".bvh", ".gltf", ".glb"};
    const std::string name = state.input_name + "_stylized" + ext[motion_format];
    std::snprintf(state.browser.file_name, sizeof(state.browser.file_name), "%s", name.c_str());
    open_file_browser(state, FileBrowser::Purpose::kExportMotion);
  }
  ImGui::EndDisabled();
  tooltip("Write the stylized clip on the input's own skeleton (choose the file next)");
  if (state.stylized.empty()) ImGui::TextDisabled("(no stylized clip yet)");
  ImGui::Separator();
  ImGui::TextUnformatted("Rendered frames");
  ImGui::RadioButton("PNG", &frame_format, 0);
  tooltip("8-bit RGBA images, transparent where nothing is drawn");
  ImGui::SameLine();
  ImGui::RadioButton("OpenEXR (half RGBA + Z)", &frame_format, 1);
  tooltip("Half-float RGBA and a Z channel in metres (+infinity where nothing is drawn)");
  ExportSettings& e = state.export_settings;
  ImGui::PushItemWidth(ImGui::GetContentRegionAvail().x * 0.5f);
  int view = e.viewport + 1;
  ImGui::Combo("Viewports", &view, "All three side by side\0Input\0Stylized\0Reference\0");
  e.viewport = view - 1;
  tooltip("Which viewport the frames show, or all three side by side");
  const int last_frame = std::max(0, state.playback.num_frames() - 1);
  int range[2] = {e.first_frame, e.last_frame < 0 ? last_frame : e.last_frame};
  if (ImGui::InputInt2("Frames", range)) {
    e.first_frame = std::clamp(range[0], 0, last_frame);
    e.last_frame = std::clamp(range[1], e.first_frame, last_frame);
  }
  tooltip("First and last frame to write (inclusive)");
  ImGui::PopItemWidth();
  ImGui::BeginDisabled(state.input.empty() || state.progress.active);
  if (ImGui::Button("Export frames...")) {
    state.browser.frames_format = frame_format == 0 ? "png" : "exr";
    open_file_browser(state, FileBrowser::Purpose::kExportFrames);
  }
  ImGui::EndDisabled();
  tooltip("Render the chosen frames into a folder (choose it next), one file per frame");
  if (state.progress.active) {
    ImGui::ProgressBar(state.progress.fraction, ImVec2(-1, 0));
    ImGui::PushTextWrapPos();
    ImGui::TextUnformatted(state.progress.label.c_str());
    ImGui::PopTextWrapPos();
    if (ImGui::Button("Cancel")) state.requests.cancel_export = true;
    tooltip("Stop after the frames already rendered (Esc); they stay in the folder");
  }
  ImGui::End();
}

}  // namespace styleerd::studio
