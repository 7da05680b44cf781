#include "app/studio/panels/panels.h"

#include <algorithm>

#include <imgui.h>

namespace styleerd::studio {

void tooltip(const char* text) {
  if (!ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled)) return;
  ImGui::BeginTooltip();
  ImGui::PushTextWrapPos(ImGui::GetFontSize() * 28.0f);
  ImGui::TextUnformatted(text);
  ImGui::PopTextWrapPos();
  ImGui::EndTooltip();
}

void check_fit(EditorState& state, const std::string& what, float text_width,
               float available_width) {
  if (text_width <= available_width + 0.5f) return;
  if (std::find(state.clipped_labels.begin(), state.clipped_labels.end(), what) ==
      state.clipped_labels.end())
    state.clipped_labels.push_back(what);
}

void keep_inside_display() {
  const ImVec2 display = ImGui::GetIO().DisplaySize;
  ImVec2 size = ImGui::GetWindowSize();
  ImVec2 pos = ImGui::GetWindowPos();
  const ImVec2 fitted(std::min(size.x, display.x), std::min(size.y, display.y));
  if (fitted.x != size.x || fitted.y != size.y) ImGui::SetWindowSize(fitted);
  const ImVec2 moved(std::clamp(pos.x, 0.0f, std::max(0.0f, display.x - fitted.x)),
                     std::clamp(pos.y, 0.0f, std::max(0.0f, display.y - fitted.y)));
  if (moved.x != pos.x || moved.y != pos.y) ImGui::SetWindowPos(moved);
}

void same_line_if_fits(float next_width) {
  const float right = ImGui::GetItemRectMax().x + ImGui::GetStyle().ItemSpacing.x + next_width;
  if (right <= ImGui::GetWindowPos().x + ImGui::GetWindowContentRegionMax().x) ImGui::SameLine();
}

bool wrapped_selectable(const char* id, const std::string& text, bool selected) {
  const float width = std::max(ImGui::GetContentRegionAvail().x, 20.0f);
  const ImVec2 size = ImGui::CalcTextSize(text.c_str(), nullptr, false, width);
  const ImVec2 at = ImGui::GetCursorScreenPos();
  const bool clicked = ImGui::Selectable(id, selected, 0, ImVec2(0, size.y));
  ImGui::GetWindowDrawList()->AddText(nullptr, 0.0f, at, ImGui::GetColorU32(ImGuiCol_Text),
                                      text.c_str(), nullptr, width);
  return clicked;
}

void draw_panels(EditorState& state) {
  state.clipped_labels.clear();
  // Fixed frame around the viewports: menu bar on top, timeline below, inspector on the right.
  const ImVec2 display = ImGui::GetIO().DisplaySize;
  state.layout.menu_height = ImGui::GetFrameHeight();
  state.layout.x = 0.0f;
  state.layout.y = state.layout.menu_height;
  state.layout.width = display.x - state.settings.side_panel_width;
  state.layout.height = display.y - state.layout.menu_height - state.settings.timeline_height;

  handle_keyboard_shortcuts(state);
  draw_menu_bar(state);
  draw_viewport_overlay(state);
  draw_timeline_panel(state);
  draw_style_panel(state);
  draw_clip_bin_panel(state);
  draw_reference_panel(state);
  if (state.show_export) draw_export_panel(state);
  if (state.mapping.show) draw_mapping_panel(state);
  if (state.teach.show) draw_teach_panel(state);
  if (state.browser.open) draw_file_browser_panel(state);
  draw_messages_panel(state);
  state.ui_active = ImGui::IsAnyItemActive();
}

}  // namespace styleerd::studio
