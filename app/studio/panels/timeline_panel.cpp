// Transport, scrub bar and the alpha curve, below the viewports.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <imgui.h>

#include "app/studio/alpha_curve.h"
#include "app/studio/panels/panels.h"

namespace styleerd::studio {

namespace {

// The alpha curve as a strip: x is time over the clip, y is alpha (1 at the top). Double
// click adds a key, dragging moves it, right click deletes it.
void draw_curve_editor(EditorState& state, float height) {
  StyleSettings& s = state.style;
  Playback& p = state.playback;
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const float width = ImGui::GetContentRegionAvail().x;
  const ImVec2 size(std::max(width, 50.0f), height);
  ImGui::InvisibleButton("alpha_curve", size,
                         ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight);
  const bool hovered = ImGui::IsItemHovered();
  ImDrawList* draw = ImGui::GetWindowDrawList();
  const ImVec2 end(origin.x + size.x, origin.y + size.y);
  draw->AddRectFilled(origin, end, IM_COL32(28, 30, 34, 255), 3.0f);
  draw->AddRect(origin, end, IM_COL32(70, 74, 80, 255), 3.0f);

  const double duration = std::max(p.duration_seconds(), 1e-3);
  auto to_screen = [&](double t, float a) {
    return ImVec2(origin.x + static_cast<float>(t / duration) * size.x,
                  origin.y + (1.0f - a) * size.y);
  };
  auto to_time = [&](float x) {
    return std::clamp(static_cast<double>((x - origin.x) / size.x) * duration, 0.0, duration);
  };
  auto to_alpha = [&](float y) { return std::clamp(1.0f - (y - origin.y) / size.y, 0.0f, 1.0f); };

  // The curve (or the constant alpha when the curve is off).
  const ImU32 line = s.use_curve ? IM_COL32(250, 150, 60, 255) : IM_COL32(250, 150, 60, 90);
  ImVec2 previous = to_screen(0.0, evaluate_keys(s.curve_keys, 0.0, s.alpha));
  const int steps = std::max(2, static_cast<int>(size.x / 4));
  for (int i = 1; i <= steps; ++i) {
    const double t = duration * i / steps;
    const float a = s.use_curve ? evaluate_keys(s.curve_keys, t, s.alpha) : s.alpha;
    const ImVec2 q = to_screen(t, a);
    draw->AddLine(previous, q, line, 2.0f);
    previous = q;
  }
  static int dragging = -1;
  const ImVec2 mouse = ImGui::GetIO().MousePos;
  int hovered_key = -1;
  for (size_t i = 0; i < s.curve_keys.size(); ++i) {
    const ImVec2 k = to_screen(s.curve_keys[i].time_seconds, s.curve_keys[i].alpha);
    const bool near = std::abs(mouse.x - k.x) < 6 && std::abs(mouse.y - k.y) < 6;
    if (near) hovered_key = static_cast<int>(i);
    draw->AddCircleFilled(k, near || dragging == static_cast<int>(i) ? 6.0f : 4.5f,
                          IM_COL32(255, 220, 120, 255));
  }
  // Playhead.
  const float x = to_screen(p.time_seconds(), 0).x;
  draw->AddLine(ImVec2(x, origin.y), ImVec2(x, end.y), IM_COL32(230, 230, 230, 200), 1.0f);
  draw->AddText(ImVec2(origin.x + 4, origin.y + 2), IM_COL32(160, 160, 160, 255), "alpha 1");
  draw->AddText(ImVec2(origin.x + 4, end.y - ImGui::GetTextLineHeight() - 2),
                IM_COL32(160, 160, 160, 255), "0");

  if (hovered && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) dragging = hovered_key;
  if (hovered && ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left) && hovered_key < 0) {
    dragging = add_key(s.curve_keys, to_time(mouse.x), to_alpha(mouse.y));
    s.use_curve = true;
    state.requests.restylize = true;
  }
  if (dragging >= 0 && ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
    if (ImGui::GetIO().MouseDelta.x != 0 || ImGui::GetIO().MouseDelta.y != 0) {
      dragging = move_key(s.curve_keys, dragging, to_time(mouse.x), to_alpha(mouse.y));
      state.requests.restylize = true;
    }
  } else {
    dragging = -1;
  }
  if (hovered && hovered_key >= 0 && ImGui::IsMouseClicked(ImGuiMouseButton_Right)) {
    remove_key(s.curve_keys, hovered_key);
    state.requests.restylize = true;
  }
  if (hovered) {
    ImGui::SetTooltip(
        "Alpha curve: double click adds a key, drag moves it, right click deletes it");
  }
}

}  // namespace

void draw_timeline_panel(EditorState& state) {
  const ImVec2 display = ImGui::GetIO().DisplaySize;
  ImGui::SetNextWindowPos(ImVec2(0, display.y - state.settings.timeline_height));
  ImGui::SetNextWindowSize(
      ImVec2(display.x - state.settings.side_panel_width, state.settings.timeline_height));
  const ImGuiWindowFlags flags = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize |
                                 ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoTitleBar;
  if (!ImGui::Begin("Timeline", nullptr, flags)) {
    ImGui::End();
    return;
  }
  Playback& p = state.playback;
  if (ImGui::Button("|<")) p.seek_frame(0);
  tooltip("First frame (Home)");
  ImGui::SameLine();
  if (ImGui::Button("<")) p.step(-1);
  tooltip("One frame back (Left arrow; Shift: 10 frames)");
  ImGui::SameLine();
  const float play_width = ImGui::CalcTextSize("Pause").x + 2 * ImGui::GetStyle().FramePadding.x;
  if (ImGui::Button(p.playing() ? "Pause" : "Play", ImVec2(play_width, 0))) p.toggle();
  tooltip("Play or pause (Space)");
  ImGui::SameLine();
  if (ImGui::Button(">")) p.step(1);
  tooltip("One frame on (Right arrow; Shift: 10 frames)");
  ImGui::SameLine();
  if (ImGui::Button(">|")) p.seek_frame(p.num_frames() - 1);
  tooltip("Last frame (End)");
  ImGui::SameLine();
  bool loop = p.loop();
  if (ImGui::Checkbox("Loop", &loop)) p.set_loop(loop);
  tooltip("Start again at the end of the clip");
  ImGui::SameLine();
  float speed = p.speed();
  ImGui::SetNextItemWidth(130);
  if (ImGui::SliderFloat("Speed", &speed, Playback::kMinSpeed, Playback::kMaxSpeed, "%.2fx",
                         ImGuiSliderFlags_Logarithmic)) {
    p.set_speed(speed);
  }
  tooltip("Playback speed (Ctrl+click to type a value)");
  char where[120];
  std::snprintf(where, sizeof where, "Frame %d / %d   %.2f s / %.2f s   %.0f fps clip",
                p.frame_index(), std::max(0, p.num_frames() - 1), p.time_seconds(),
                p.duration_seconds(), p.fps());
  // Beside the transport when it fits, else on a line of its own.
  const float text = ImGui::CalcTextSize(where).x;
  ImGui::SameLine();
  if (text > ImGui::GetContentRegionAvail().x) ImGui::NewLine();
  check_fit(state, "timeline frame counter", text, ImGui::GetContentRegionAvail().x);
  ImGui::TextUnformatted(where);

  int frame = p.frame_index();
  ImGui::SetNextItemWidth(-1);
  if (ImGui::SliderInt("##scrub", &frame, 0, std::max(0, p.num_frames() - 1), "frame %d")) {
    p.pause();
    p.seek_frame(frame);
  }
  tooltip("Scrub: drag to any frame (pauses playback)");
  if (ImGui::Checkbox("Alpha curve", &state.style.use_curve)) state.requests.restylize = true;
  tooltip("Let alpha follow the keys on the strip below instead of the Alpha slider");
  ImGui::SameLine();
  if (ImGui::SmallButton("Clear keys")) {
    state.style.curve_keys.clear();
    state.requests.restylize = true;
  }
  tooltip("Delete every alpha key (Ctrl+Z brings them back)");
  const float status_height = ImGui::GetFrameHeightWithSpacing();
  draw_curve_editor(state, std::max(30.0f, ImGui::GetContentRegionAvail().y - status_height));

  // Status line: export progress or the latest message.
  // One line: a message longer than the panel is shortened with "..." and shown whole in its
  // tooltip and in the Log (View > Log).
  auto one_line = [](const std::string& text, float width) {
    if (ImGui::CalcTextSize(text.c_str()).x <= width) return text;
    std::string cut = text;
    while (!cut.empty() && ImGui::CalcTextSize((cut + "...").c_str()).x > width) cut.pop_back();
    return cut + "...";
  };
  if (state.progress.active) {
    ImGui::ProgressBar(state.progress.fraction, ImVec2(200, 0));
    ImGui::SameLine();
    if (ImGui::SmallButton("Cancel")) state.requests.cancel_export = true;
    tooltip("Stop the export after the frames already rendered (Esc)");
    ImGui::SameLine();
    const std::string label = one_line(state.progress.label, ImGui::GetContentRegionAvail().x);
    ImGui::TextUnformatted(label.c_str());
    tooltip(state.progress.label.c_str());
  } else if (!state.messages.empty()) {
    const Message& m = state.messages.back();
    const std::string text = one_line(m.text, ImGui::GetContentRegionAvail().x);
    if (m.level == Message::Level::kError) {
      ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "%s", text.c_str());
    } else if (m.level == Message::Level::kWarning) {
      ImGui::TextColored(ImVec4(1.0f, 0.8f, 0.35f, 1.0f), "%s", text.c_str());
    } else {
      ImGui::TextDisabled("%s", text.c_str());
    }
    tooltip(m.text.c_str());
  }
  ImGui::End();
}

}  // namespace styleerd::studio
