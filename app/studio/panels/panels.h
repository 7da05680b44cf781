// The editor's panels, each in its own file, all listed once in panels.cpp. A panel reads and
// writes EditorState (values and requests) and never touches clips' storage or GL objects.
#pragma once

#include "app/studio/editor_state.h"

namespace styleerd::studio {

// Draws every panel for this frame (between ImGui::NewFrame and ImGui::Render) and updates
// state.layout, the area the viewports fill.
void draw_panels(EditorState& state);

void draw_menu_bar(EditorState& state);
void draw_viewport_overlay(EditorState& state);
void draw_timeline_panel(EditorState& state);
void draw_style_panel(EditorState& state);
void draw_reference_panel(EditorState& state);
void draw_file_browser_panel(EditorState& state);
void draw_export_panel(EditorState& state);
void draw_messages_panel(EditorState& state);
void handle_keyboard_shortcuts(EditorState& state);

// Opens the file browser for a purpose (used by several panels).
void open_file_browser(EditorState& state, FileBrowser::Purpose purpose);

}  // namespace styleerd::studio
