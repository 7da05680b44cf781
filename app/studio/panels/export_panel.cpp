// Export: the stylized clip as BVH / glTF / GLB on its source skeleton, and rendered frames
// of the viewports as PNG or OpenEXR (half RGBA + depth).
#include <cstring>
#include <filesystem>
#include <string>

#include <imgui.h>

#include "app/studio/panels/panels.h"

namespace styleerd::studio {

void draw_export_panel(EditorState& state) {
  ImGui::SetNextWindowSize(ImVec2(380, 230), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowPos(ImVec2(420, 200), ImGuiCond_FirstUseEver);
  if (!ImGui::Begin("Export", &state.show_export)) {
    ImGui::End();
    return;
  }
  static int motion_format = 0;  // 0 BVH, 1 glTF, 2 GLB
  static int frame_format = 0;   // 0 PNG, 1 EXR
  ImGui::TextUnformatted("Stylized motion (source skeleton)");
  ImGui::RadioButton("BVH", &motion_format, 0);
  ImGui::SameLine();
  ImGui::RadioButton("glTF", &motion_format, 1);
  ImGui::SameLine();
  ImGui::RadioButton("GLB", &motion_format, 2);
  ImGui::BeginDisabled(state.stylized.empty() || state.progress.active);
  if (ImGui::Button("Export motion...")) {
    const char* ext[] = {".bvh", ".gltf", ".glb"};
    const std::string name = state.input_name + "_stylized" + ext[motion_format];
    std::snprintf(state.browser.file_name, sizeof(state.browser.file_name), "%s", name.c_str());
    open_file_browser(state, FileBrowser::Purpose::kExportMotion);
  }
  ImGui::EndDisabled();
  if (state.stylized.empty()) ImGui::TextDisabled("(no stylized clip yet)");
  ImGui::Separator();
  ImGui::TextUnformatted("Rendered frames (all three viewports)");
  ImGui::RadioButton("PNG", &frame_format, 0);
  ImGui::SameLine();
  ImGui::RadioButton("OpenEXR (half RGBA + Z)", &frame_format, 1);
  ImGui::BeginDisabled(state.input.empty() || state.progress.active);
  if (ImGui::Button("Export frames...")) {
    state.browser.frames_format = frame_format == 0 ? "png" : "exr";
    open_file_browser(state, FileBrowser::Purpose::kExportFrames);
  }
  ImGui::EndDisabled();
  if (state.progress.active) {
    ImGui::ProgressBar(state.progress.fraction, ImVec2(-1, 0));
    ImGui::TextUnformatted(state.progress.label.c_str());
  }
  ImGui::End();
}

}  // namespace styleerd::studio
