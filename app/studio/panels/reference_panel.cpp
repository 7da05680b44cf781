// The reference library: a folder of real clips; the Reference viewport shows one with the
// input's content in target style A.
#include <filesystem>

#include <imgui.h>

#include "app/studio/panels/panels.h"

namespace styleerd::studio {

void draw_reference_panel(EditorState& state) {
  const ImVec2 display = ImGui::GetIO().DisplaySize;
  const float top = state.layout.menu_height + (display.y - state.layout.menu_height) *
                                                   (kStylePanelShare + kClipBinPanelShare);
  ImGui::SetNextWindowPos(ImVec2(display.x - state.settings.side_panel_width, top));
  ImGui::SetNextWindowSize(ImVec2(state.settings.side_panel_width, display.y - top));
  const ImGuiWindowFlags flags =
      ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse;
  if (!ImGui::Begin("Reference", nullptr, flags)) {
    ImGui::End();
    return;
  }
  ImGui::PushTextWrapPos();
  ImGui::TextDisabled(
      "%s", state.reference_folder.empty() ? "No folder chosen" : state.reference_folder.c_str());
  ImGui::PopTextWrapPos();
  if (ImGui::Button("Choose folder...")) {
    open_file_browser(state, FileBrowser::Purpose::kChooseReferenceFolder);
  }
  tooltip(
      "Pick the folder of real clips (named like bandai2's) that the Reference viewport "
      "draws from");
  same_line_if_fits(ImGui::CalcTextSize("Rescan").x + 2 * ImGui::GetStyle().FramePadding.x);
  if (ImGui::Button("Rescan")) state.requests.rescan_references = true;
  tooltip("Look through the folder again for clips of style A");
  ImGui::Text("%zu clip(s) in style A", state.reference_files.size());
  if (ImGui::BeginListBox("##references", ImVec2(-1, -1))) {
    for (size_t i = 0; i < state.reference_files.size(); ++i) {
      const std::string name = std::filesystem::path(state.reference_files[i]).filename().string();
      ImGui::PushID(static_cast<int>(i));
      if (wrapped_selectable("##reference", name, state.reference_index == static_cast<int>(i))) {
        state.reference_index = static_cast<int>(i);
        state.requests.load_reference = state.reference_files[i];
      }
      ImGui::PopID();
      tooltip(state.reference_files[i].c_str());
    }
    ImGui::EndListBox();
  }
  ImGui::End();
}

}  // namespace styleerd::studio
