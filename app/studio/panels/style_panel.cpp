// Input labels, target styles, intensity and mix, online mode: the upper part of the inspector.
#include <cstdio>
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
  const float height = (display.y - top) * kStylePanelShare;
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
  // Every line of text in this panel wraps at its edge, so a narrow inspector cuts nothing.
  ImGui::PushTextWrapPos(0.0f);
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
  // The combos' and sliders' labels share the 110 pixels right of them.
  for (const char* label : {"Input style", "Content", "Style A", "Alpha", "Style B", "Mix A-B"}) {
    check_fit(state, std::string("style panel label ") + label, ImGui::CalcTextSize(label).x,
              110.0f - ImGui::GetStyle().ItemInnerSpacing.x);
  }
  ImGui::TextUnformatted("Input");
  if (name_combo("Input style", s.input_style, s.styles)) state.requests.reprepare = true;
  tooltip(
      "The style the input clip is in (the model's encoder is told it). Read from the file "
      "name when it says, else from the label detector.");
  if (name_combo("Content", s.content, s.contents)) {
    state.requests.reprepare = true;
    state.requests.rescan_references = true;
  }
  tooltip(
      "What the input clip does (walk, run, ...): conditions the model and picks the "
      "reference clips.");
  ImGui::TextDisabled(s.labels_from_file_name ? "(read from the file name)"
                                              : "(not in the file name: detected or guessed)");
  if (!s.farthest_joint.empty()) {
    const bool far = s.on_model.rotations > kFarFromTrainingData;
    char line[200];
    std::snprintf(line, sizeof line, "On the model: %.1f SD from the training data%s (%s %.1f)",
                  s.on_model.rotations, far ? ": check the mapping" : "", s.farthest_joint.c_str(),
                  s.on_model.worst_joint_rotation);
    ImGui::PushTextWrapPos();
    if (far) {
      ImGui::TextColored(ImVec4(1.0f, 0.6f, 0.2f, 1.0f), "%s", line);
    } else {
      ImGui::TextDisabled("%s", line);
    }
    ImGui::PopTextWrapPos();
    tooltip(
        "How far the input is from the model's training data as the model sees it: the mean "
        "number of standard deviations of its joint rotations (a take of the training data: "
        "about 0.6; other tools' walks: 1 to 2), and the farthest joint. Above 3, a joint is "
        "likely mapped to the wrong bone (Mapping...) or the rig's rest pose is not standing.");
  }
  if (!s.detected.style.empty()) {
    const bool guess = s.detected.style_uncertain || s.detected.content_uncertain;
    char line[200];
    std::snprintf(line, sizeof line, "Detector%s: %s %.0f%%%s, %s %.0f%%%s",
                  guess ? " (uncertain)" : "", s.detected.style.c_str(),
                  100.0 * s.detected.style_share, s.detected.style_uncertain ? " (guess)" : "",
                  s.detected.content.c_str(), 100.0 * s.detected.content_share,
                  s.detected.content_uncertain ? " (guess)" : "");
    ImGui::PushTextWrapPos();
    ImGui::TextDisabled("%s", line);
    ImGui::PopTextWrapPos();
    tooltip(guess ? ("The label detector's reading of the input, with its calibrated confidence. "
                     "A guess is not applied (the input stays a neutral walk unless you choose): " +
                     (s.detected.uncertain_reason.empty() ? std::string("its confidence is low")
                                                          : s.detected.uncertain_reason) +
                     ".")
                        .c_str()
                  : "The label detector's reading of the input's style and content, with its "
                    "calibrated confidence.");
    const bool differs =
        (s.input_style >= 0 && s.styles[static_cast<size_t>(s.input_style)] != s.detected.style) ||
        (s.content >= 0 && s.contents[static_cast<size_t>(s.content)] != s.detected.content);
    if (differs) {
      // On the line's end when it fits there, else below it: never cut off.
      const float button = ImGui::CalcTextSize("Use").x + 2 * ImGui::GetStyle().FramePadding.x;
      const float line_width = ImGui::GetItemRectSize().x;
      if (line_width + ImGui::GetStyle().ItemSpacing.x + button <= ImGui::GetContentRegionAvail().x)
        ImGui::SameLine();
      if (ImGui::SmallButton("Use")) state.requests.use_detected_labels = true;
      tooltip("Take the detector's labels as the input's (undo with Ctrl+Z).");
    }
  }
  ImGui::Separator();
  ImGui::TextUnformatted("Target");
  if (name_combo("Style A", s.style_a, s.styles)) {
    state.requests.restylize = true;
    state.requests.rescan_references = true;
  }
  tooltip(
      "The target style: the Stylized viewport shows the input in it, the Reference "
      "viewport a real clip of it.");
  ImGui::BeginDisabled(s.use_curve);
  if (ImGui::SliderFloat("Alpha", &s.alpha, 0.0f, 1.0f, "%.2f")) state.requests.restylize = true;
  ImGui::EndDisabled();
  tooltip(
      "Intensity of the target style: 0 keeps the input, 1 is the full style. Ctrl+click "
      "to type a value; one drag is one undo step.");
  if (s.use_curve) ImGui::TextDisabled("alpha follows the curve on the timeline");
  if (name_combo("Style B", s.style_b, s.styles, "none")) state.requests.restylize = true;
  tooltip("A second target style to mix with style A ('none': style A alone).");
  ImGui::BeginDisabled(s.style_b < 0);
  if (ImGui::SliderFloat("Mix A-B", &s.mix, 0.0f, 1.0f, "%.2f")) state.requests.restylize = true;
  ImGui::EndDisabled();
  tooltip(
      "Share of style B in the mix: 0 is all A, 1 all B. Each style stays at full strength\n"
      "until the other passes one half, so 0.5 is both styles whole.");
  if (ImGui::Checkbox("Foot lock", &s.foot_lock)) state.requests.reprepare = true;
  tooltip("Pin feet that touch the floor so they do not slide.");
  ImGui::BeginDisabled(!s.foot_lock);
  if (ImGui::Checkbox("Lock to the stylized stance", &s.lock_own_stance))
    state.requests.restylize = true;
  ImGui::EndDisabled();
  tooltip(
      "Hold a planted foot only while the stylized foot is down too: a slower or\n"
      "shorter-stepping style keeps more of its gait, and the steps keep less of the\n"
      "input's timing. A walking step the stylized foot never stops in is held where\n"
      "that foot is lowest. Off: held for the input's whole contact.");
  ImGui::BeginDisabled(!s.foot_lock);
  if (ImGui::Checkbox("Feet follow the input's", &s.feet_follow_input))
    state.requests.restylize = true;
  ImGui::EndDisabled();
  tooltip(
      "Planted feet follow the input's feet through each contact: the legs step exactly as\n"
      "the input's (its contacts and foot heights) and lose most of the style's gait. Off: a\n"
      "planted foot is held where the stylized foot lands.");
  if (s.foot_lock && s.feet_held_frames >= 0) {
    if (s.feet_held_frames == 0 && s.lock_own_stance && !s.feet_follow_input) {
      ImGui::PushTextWrapPos();
      ImGui::TextColored(ImVec4(1.0f, 0.6f, 0.2f, 1.0f),
                         "No foot held: the stylized feet are never down with the input's");
      ImGui::PopTextWrapPos();
      tooltip("Turn off 'Lock to the stylized stance' to hold them through the input's contacts.");
    } else {
      ImGui::TextDisabled("A foot held in %d of %d frames", s.feet_held_frames, s.feet_frames);
    }
  }
  if (ImGui::Checkbox("Pace from the stride", &s.follow_stride)) state.requests.reprepare = true;
  tooltip(
      "Move the character at the pace its stylized legs step at (an elderly walk is slower). "
      "Off: the input's root path and speed exactly.");
  if (ImGui::Checkbox("Style to style through neutral", &s.via_neutral))
    state.requests.restylize = true;
  tooltip(
      "A styled input (its style is not the neutral one) to another style: first to neutral,\n"
      "then from neutral to the target, two passes of the model that keep more of the\n"
      "input's content. Off: one pass.");
  if (ImGui::Checkbox("Smooth", &s.smooth_output)) state.requests.reprepare = true;
  tooltip(
      "Filter the stylized rotations (1-euro filter, no look-ahead): less jitter and fewer "
      "one-frame spikes, slightly softer fast motion.");
  static const char* const kDetail[] = {"full", "fade", "off"};
  static const InputResidual kDetailValue[] = {InputResidual::kFull, InputResidual::kFade,
                                               InputResidual::kOff};
  int detail = 0;
  for (int i = 0; i < 3; ++i)
    if (kDetailValue[i] == s.input_residual) detail = i;
  if (ImGui::Combo("Input detail", &detail, kDetail, 3)) {
    s.input_residual = kDetailValue[detail];
    state.requests.restylize = true;
  }
  tooltip(
      "What the result keeps of the input itself. full: the style's change applied to the "
      "input, so its steps and the details the model does not reproduce stay (alpha 0 is the "
      "input). fade: alpha 0 is the input, alpha 1 the network's own output. off: the "
      "network's output at every alpha.");
  ImGui::PopItemWidth();

  ImGui::Separator();
  ImGui::BeginDisabled(!m.loaded || !m.prepared);
  if (ImGui::Checkbox("Online (frame by frame)", &s.online)) state.requests.online_changed = true;
  ImGui::EndDisabled();
  tooltip(
      "Stylize one frame at a time while playing, as a live stream would (the stylized "
      "character is then drawn as bones on the model's skeleton).");
  if (s.online) {
    ImGui::Text("Inference %.3f ms/frame (mean %.3f over %lld)", m.online_step_ms, m.online_mean_ms,
                m.online_steps);
  }
  if (m.loaded) {
    if (m.preparing) {
      ImGui::TextDisabled("Preparing the clip (encoder and branches)...");
      ImGui::ProgressBar(m.fraction, ImVec2(-1, 0));
      tooltip("Retargeting, the encoder and every style branch over the clip, then the decoder");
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
  ImGui::Checkbox("Overlay input", &state.overlay);
  tooltip("Draw the input as a ghost over the stylized character (O).");
  same_line_if_fits(ImGui::GetFrameHeight() + ImGui::GetStyle().ItemInnerSpacing.x +
                    ImGui::CalcTextSize("Follow root").x);
  ImGui::Checkbox("Follow root", &state.follow_root);
  tooltip("The cameras follow each character's hips across the floor (R).");
  int body = static_cast<int>(state.body_display);
  ImGui::SetNextItemWidth(-1);
  if (ImGui::Combo("##display", &body, "Mesh\0Mesh and bones\0Bones only\0"))
    state.body_display = static_cast<BodyDisplay>(body);
  tooltip(
      "How characters are drawn: their own skinned mesh (glTF files that have one), the "
      "mesh with the bones showing through, or bones only (B cycles).");
  if (ImGui::Button("Frame character")) state.requests.frame_camera = true;
  tooltip("Fit the camera to the character (F, or double click a viewport).");
  ImGui::PopTextWrapPos();
  ImGui::End();
}

}  // namespace styleerd::studio
