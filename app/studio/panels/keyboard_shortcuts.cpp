#include <imgui.h>

#include "app/studio/panels/panels.h"

namespace styleerd::studio {

void handle_keyboard_shortcuts(EditorState& state) {
  ImGuiIO& io = ImGui::GetIO();
  if (io.WantTextInput) return;
  auto pressed = [](ImGuiKey key, bool repeat) {
    return ImGui::IsKeyPressed(ImGui::GetKeyIndex(key), repeat);
  };
  // ImGui 1.86 names only a few letter keys; the GLFW backend indexes keys by GLFW code,
  // which is the upper-case ASCII letter.
  auto letter = [](char c) { return ImGui::IsKeyPressed(static_cast<int>(c), false); };
  if (pressed(ImGuiKey_Space, false)) state.playback.toggle();
  if (pressed(ImGuiKey_RightArrow, true)) state.playback.step(io.KeyShift ? 10 : 1);
  if (pressed(ImGuiKey_LeftArrow, true)) state.playback.step(io.KeyShift ? -10 : -1);
  if (pressed(ImGuiKey_Home, false)) state.playback.seek_frame(0);
  if (pressed(ImGuiKey_Escape, false) && state.progress.active) state.requests.cancel_export = true;
  if (pressed(ImGuiKey_End, false)) state.playback.seek_frame(state.playback.num_frames() - 1);
  if (letter('F')) state.requests.frame_camera = true;
  if (letter('O') && !io.KeyCtrl) state.overlay = !state.overlay;
  if (letter('R')) state.follow_root = !state.follow_root;
  if (letter('B') && !io.KeyCtrl) {
    state.body_display = state.body_display == BodyDisplay::kMesh ? BodyDisplay::kMeshAndBones
                         : state.body_display == BodyDisplay::kMeshAndBones ? BodyDisplay::kBones
                                                                            : BodyDisplay::kMesh;
  }
  if (io.KeyCtrl && letter('O')) open_file_browser(state, FileBrowser::Purpose::kOpenMotion);
  if (io.KeyCtrl && letter('E')) state.show_export = true;
  if (io.KeyCtrl && letter('Q')) state.requests.quit = true;
  if (io.KeyCtrl && letter('Z')) (io.KeyShift ? state.requests.redo : state.requests.undo) = true;
  if (io.KeyCtrl && letter('Y')) state.requests.redo = true;
}

}  // namespace styleerd::studio
