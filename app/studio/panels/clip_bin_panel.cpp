// The clip bin: the open takes between the Style and Reference panels. Click a take to make it
// the current clip (each keeps its own labels and settings), remove one, add more, or write
// every take with its own settings into a folder (Export all, in the background).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>

#include <imgui.h>

#include "app/studio/panels/panels.h"

namespace styleerd::studio {

void draw_clip_bin_panel(EditorState& state) {
  const ImVec2 display = ImGui::GetIO().DisplaySize;
  const float body = display.y - state.layout.menu_height;
  const float top = state.layout.menu_height + body * kStylePanelShare;
  ImGui::SetNextWindowPos(ImVec2(display.x - state.settings.side_panel_width, top));
  ImGui::SetNextWindowSize(ImVec2(state.settings.side_panel_width, body * kClipBinPanelShare));
  const ImGuiWindowFlags flags =
      ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse;
  const ClipBin& bin = state.bin;
  char title[64];
  std::snprintf(title, sizeof title, "Takes (%zu)###Takes", bin.size());
  if (!ImGui::Begin(title, nullptr, flags)) {
    ImGui::End();
    return;
  }
  if (ImGui::Button("Add...")) open_file_browser(state, FileBrowser::Purpose::kOpenMotion);
  tooltip(
      "Open more clips into the bin (Ctrl+click several files, or open a whole folder; "
      "dropping files or folders on the window adds them too)");
  const int current = bin.current();
  const char* remove_label = "Remove";
  same_line_if_fits(ImGui::CalcTextSize(remove_label).x + 2 * ImGui::GetStyle().FramePadding.x);
  ImGui::BeginDisabled(current < 0);
  if (ImGui::Button(remove_label)) state.requests.remove_take = current;
  ImGui::EndDisabled();
  tooltip("Take the current clip out of the bin (its file is untouched; Ctrl+Z reopens it)");
  const char* mapping_label = "Mapping...";
  same_line_if_fits(ImGui::CalcTextSize(mapping_label).x + 2 * ImGui::GetStyle().FramePadding.x);
  ImGui::BeginDisabled(current < 0);
  if (ImGui::Button(mapping_label)) state.mapping.show = true;
  ImGui::EndDisabled();
  tooltip(
      "How the current clip's joints drive the model's, and how each was chosen; reassign a "
      "joint there (View > Mapping)");
  const char* export_label = "Export all...";
  same_line_if_fits(ImGui::CalcTextSize(export_label).x + 2 * ImGui::GetStyle().FramePadding.x);
  ImGui::BeginDisabled(bin.empty() || !state.model.loaded || state.progress.active);
  if (ImGui::Button(export_label)) open_file_browser(state, FileBrowser::Purpose::kExportAll);
  ImGui::EndDisabled();
  tooltip(
      "Stylize every take with its own settings and write each into a folder (choose it next), "
      "in the background; Cancel (or Esc) stops before the next take");
  if (state.progress.active && state.progress.label.starts_with("Export all")) {
    ImGui::ProgressBar(state.progress.fraction, ImVec2(-1, 0));
    if (ImGui::Button("Cancel")) state.requests.cancel_export = true;
    tooltip("Stop before the next take (Esc); the takes written so far stay");
  }
  if (ImGui::BeginListBox("##takes", ImVec2(-1, -1))) {
    const StyleSettings& live = state.style;
    auto style_name = [&](int i) {
      return i >= 0 && i < static_cast<int>(live.styles.size()) ? live.styles[i] : std::string("?");
    };
    for (size_t i = 0; i < bin.size(); ++i) {
      const Take& t = bin.take(i);
      const bool is_current = static_cast<int>(i) == current;
      const int frames = is_current ? state.input.num_frames() : t.num_frames;
      const double fps = is_current ? state.input.clip.fps : t.fps;
      // Second line, dimmed: the clip and the take's own target, so takes compare at a glance.
      const int style_a = is_current ? live.style_a : t.settings.style_a;
      const float alpha = is_current ? live.alpha : t.settings.alpha;
      const bool curve = is_current ? live.use_curve : t.settings.use_curve;
      const int style_b = is_current ? live.style_b : t.settings.style_b;
      char numbers[64];
      std::snprintf(numbers, sizeof numbers, "%d frames, %.0f fps; ", frames, fps);
      char alpha_text[16];
      std::snprintf(alpha_text, sizeof alpha_text, " %.2f", alpha);
      const std::string second = numbers + style_name(style_a) +
                                 (curve ? std::string(" (curve)") : std::string(alpha_text)) +
                                 (style_b >= 0 ? " + " + style_name(style_b) : std::string());
      ImGui::PushID(static_cast<int>(i));
      const float width = std::max(ImGui::GetContentRegionAvail().x, 20.0f);
      const ImVec2 name_size = ImGui::CalcTextSize(t.name.c_str(), nullptr, false, width);
      const ImVec2 detail_size = ImGui::CalcTextSize(second.c_str(), nullptr, false, width);
      const ImVec2 at = ImGui::GetCursorScreenPos();
      if (ImGui::Selectable("##take", is_current, 0, ImVec2(0, name_size.y + detail_size.y)) &&
          !is_current)
        state.requests.select_take = static_cast<int>(i);
      ImDrawList* draw = ImGui::GetWindowDrawList();
      draw->AddText(nullptr, 0.0f, at, ImGui::GetColorU32(ImGuiCol_Text), t.name.c_str(), nullptr,
                    width);
      draw->AddText(nullptr, 0.0f, ImVec2(at.x, at.y + name_size.y),
                    ImGui::GetColorU32(ImGuiCol_TextDisabled), second.c_str(), nullptr, width);
      tooltip((t.path.empty() ? std::string("The built-in demo walk") : t.path).c_str());
      ImGui::PopID();
    }
    ImGui::EndListBox();
  }
  ImGui::End();
}

}  // namespace styleerd::studio
