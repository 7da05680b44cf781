// Input labels, target styles, intensity and mix, online mode: the upper part of the inspector.
#include <string>

#include <imgui.h>

#include "app/studio/panels/panels.h"

namespace styleerd::studio {

namespace {

// A combo over names; `none_label` adds a "none" entry (-1) first. True when changed.
bool name_combo(const char* label, int& index, const std::vector<std::string>& names,
                const char* none_label = nullptr) {
  const char* preview = index >= 0 && index < static_cast<int>(names.size())
                            ? names[index].c_str()
                            : (none_label ? none_label : "?");
  bool changed = false;
  if (ImGui::BeginCombo(label, preview)) {
    if (none_label && ImGui::Selectable(none_label, index < 0)) {
      index = -1;
      changed = true;
    }
    for (size_t i = 0; i < names.size(); ++i) {
      if (ImGui::Selectable(names[i].c_str(), index == static_cast<int>(i))) {
        index = static_cast<int>(i);
        changed = true;
      }
    }
    ImGui::EndCombo();
  }
  return changed;
}

}  // namespace

void draw_style_panel(EditorState& state) {
  const ImVec2 display = ImGui::GetIO().DisplaySize;
  const float top = state.layout.menu_height;
  const float height = (display.y - top) * 0.58f;
  ImGui::SetNextWindowPos(ImVec2(display.x - state.settings.side_panel_width, top));
  ImGui::SetNextWindowSize(ImVec2(state.settings.side_panel_width, height));
  const ImGuiWindowFlags flags =
      ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse;
  if (!ImGui::Begin("Style", nullptr, flags)) {
    ImGui::End();
    return;
  }
  StyleSettings& s = state.style;
  ModelStatus& m = state.model;
  if (!m.loaded) {
    ImGui::PushTextWrapPos();
    ImGui::TextColored(ImVec4(1.0f, 0.55f, 0.35f, 1.0f), "%s", m.message.c_str());
    ImGui::TextDisabled("The Stylized viewport stays empty until a model is loaded.");
    ImGui::PopTextWrapPos();
  } else {
    ImGui::TextDisabled("%s", m.message.c_str());
  }
  ImGui::Separator();
  ImGui::PushItemWidth(-110);
  ImGui::TextUnformatted("Input");
  if (name_combo("Input style", s.input_style, s.styles)) state.requests.reprepare = true;
  if (name_combo("Content", s.content, s.contents)) {
    state.requests.reprepare = true;
    state.requests.rescan_references = true;
  }
  ImGui::TextDisabled(s.labels_from_file_name ? "(read from the file name)"
                                              : "(not in the file name: detected or guessed)");
  if (!s.detected_style.empty()) {
    ImGui::TextDisabled("Detector: %s %.0f%%, %s %.0f%%", s.detected_style.c_str(),
                        100.0 * s.detected_style_share, s.detected_content.c_str(),
                        100.0 * s.detected_content_share);
    const bool differs =
        (s.input_style >= 0 && s.styles[static_cast<size_t>(s.input_style)] != s.detected_style) ||
        (s.content >= 0 && s.contents[static_cast<size_t>(s.content)] != s.detected_content);
    if (differs) {
      ImGui::SameLine();
      if (ImGui::SmallButton("Use")) state.requests.use_detected_labels = true;
    }
  }
  ImGui::Separator();
  ImGui::TextUnformatted("Target");
  if (name_combo("Style A", s.style_a, s.styles)) {
    state.requests.restylize = true;
    state.requests.rescan_references = true;
  }
  ImGui::BeginDisabled(s.use_curve);
  if (ImGui::SliderFloat("Alpha", &s.alpha, 0.0f, 1.0f, "%.2f")) state.requests.restylize = true;
  ImGui::EndDisabled();
  if (s.use_curve) ImGui::TextDisabled("alpha follows the curve on the timeline");
  if (name_combo("Style B", s.style_b, s.styles, "none")) state.requests.restylize = true;
  ImGui::BeginDisabled(s.style_b < 0);
  if (ImGui::SliderFloat("Mix A-B", &s.mix, 0.0f, 1.0f, "%.2f")) state.requests.restylize = true;
  ImGui::EndDisabled();
  if (ImGui::Checkbox("Foot lock", &s.foot_lock)) state.requests.reprepare = true;
  ImGui::PopItemWidth();

  ImGui::Separator();
  ImGui::BeginDisabled(!m.loaded || !m.prepared);
  if (ImGui::Checkbox("Online (frame by frame while playing)", &s.online))
    state.requests.online_changed = true;
  ImGui::EndDisabled();
  if (s.online) {
    ImGui::Text("Inference %.3f ms/frame (mean %.3f over %lld)", m.online_step_ms, m.online_mean_ms,
                m.online_steps);
  }
  if (m.loaded) {
    if (m.preparing) {
      ImGui::TextDisabled("Preparing the clip (encoder and branches)...");
    } else if (m.prepared) {
      ImGui::TextDisabled("Prepare %.1f ms, decoder pass %.1f ms%s", m.last_prepare_ms,
                          m.last_stylize_ms, m.stylizing ? " (updating)" : "");
    }
  }
  if (!m.error.empty()) {
    ImGui::PushTextWrapPos();
    ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "%s", m.error.c_str());
    ImGui::PopTextWrapPos();
  }
  ImGui::Separator();
  ImGui::Checkbox("Overlay on ghosted input", &state.overlay);
  ImGui::SameLine();
  ImGui::Checkbox("Follow root", &state.follow_root);
  if (ImGui::Button("Frame character (F)")) state.requests.frame_camera = true;
  ImGui::End();
}

}  // namespace styleerd::studio
