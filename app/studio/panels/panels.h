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
void draw_clip_bin_panel(EditorState& state);
void draw_reference_panel(EditorState& state);
void draw_file_browser_panel(EditorState& state);
void draw_export_panel(EditorState& state);
void draw_messages_panel(EditorState& state);
void draw_mapping_panel(EditorState& state);
void draw_teach_panel(EditorState& state);
void handle_keyboard_shortcuts(EditorState& state);

// The inspector on the right, top to bottom: Style, the clip bin (Takes), Reference; shares of
// the height below the menu bar.
inline constexpr float kStylePanelShare = 0.56f;
inline constexpr float kClipBinPanelShare = 0.20f;

// Opens the file browser for a purpose (used by several panels).
void open_file_browser(EditorState& state, FileBrowser::Purpose purpose);

// Hover help for the last item: what it does, and its shortcut when it has one.
void tooltip(const char* text);

// Records `what` as cut off when text_width exceeds available_width (pixels): the status file
// lists these, and the smoke test fails on any (nothing may be clipped at any window size).
void check_fit(EditorState& state, const std::string& what, float text_width,
               float available_width);

// After Begin() of a floating window: moves (and if need be shrinks) it back inside the
// editor's window, so a layout saved at a larger size never leaves it half off screen.
void keep_inside_display();

// SameLine() when an item next_width wide still fits on the line, else a new line.
void same_line_if_fits(float next_width);

// A list entry that wraps instead of being cut off; true when clicked.
bool wrapped_selectable(const char* id, const std::string& text, bool selected);

}  // namespace styleerd::studio
