#include "app/studio/panels/panels.h"

#include <imgui.h>

namespace styleerd::studio {

void draw_panels(EditorState& state) {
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
  draw_reference_panel(state);
  if (state.show_export) draw_export_panel(state);
  if (state.browser.open) draw_file_browser_panel(state);
  draw_messages_panel(state);
}

}  // namespace styleerd::studio
