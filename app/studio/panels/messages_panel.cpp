// The log of messages, and the popup for the latest error (load failures and the like).
#include <algorithm>

#include <imgui.h>

#include "app/studio/panels/panels.h"

namespace styleerd::studio {

void draw_messages_panel(EditorState& state) {
  if (state.show_log) {
    const ImVec2 display = ImGui::GetIO().DisplaySize;
    ImGui::SetNextWindowSize(ImVec2(560, 260), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowPos(
        ImVec2(10.0f, std::max(state.layout.menu_height + 340.0f,
                               display.y - state.settings.timeline_height - 270.0f)),
        ImGuiCond_FirstUseEver);
    if (ImGui::Begin("Log", &state.show_log)) {
      keep_inside_display();
      for (const Message& m : state.messages) {
        if (m.level == Message::Level::kError) {
          ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "%s", m.text.c_str());
        } else if (m.level == Message::Level::kWarning) {
          ImGui::TextColored(ImVec4(1.0f, 0.8f, 0.35f, 1.0f), "%s", m.text.c_str());
        } else {
          ImGui::TextUnformatted(m.text.c_str());
        }
      }
      if (ImGui::GetScrollY() >= ImGui::GetScrollMaxY()) ImGui::SetScrollHereY(1.0f);
    }
    ImGui::End();
  }
  if (!state.popup_error.empty()) {
    ImGui::OpenPopup("Error");
    ImGui::SetNextWindowSize(ImVec2(520, 0));
    if (ImGui::BeginPopupModal("Error", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
      ImGui::PushTextWrapPos(500);
      ImGui::TextUnformatted(state.popup_error.c_str());
      ImGui::PopTextWrapPos();
      if (ImGui::Button("OK", ImVec2(120, 0))) {
        state.popup_error.clear();
        ImGui::CloseCurrentPopup();
      }
      ImGui::EndPopup();
    }
  }
}

}  // namespace styleerd::studio
