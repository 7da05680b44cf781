// Style > Teach new style: the clips (the clip bin's takes from files), the new style's name
// (checked as it is typed), where the taught model goes, the run's length, and while it runs a
// progress bar with Stop (keep the best so far) and Cancel (keep nothing).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>

#include <imgui.h>

#include "app/studio/panels/panels.h"
#include "app/studio/teach_job.h"

namespace styleerd::studio {

namespace {

const ImVec4 kRed(1.0f, 0.45f, 0.4f, 1.0f);
const ImVec4 kGreen(0.5f, 0.9f, 0.5f, 1.0f);

std::string minutes_seconds(double seconds) {
  const int s = std::max(0, static_cast<int>(seconds + 0.5));
  char text[32];
  std::snprintf(text, sizeof text, "%d:%02d", s / 60, s % 60);
  return text;
}

}  // namespace

void draw_teach_panel(EditorState& state) {
  TeachDialog& t = state.teach;
  const ImVec2 display = ImGui::GetIO().DisplaySize;
  // A fixed width, the height of what it shows (the progress and the result come and go).
  const float width = std::min(520.0f, display.x - 40.0f);
  ImGui::SetNextWindowSizeConstraints(ImVec2(width, 0.0f), ImVec2(width, display.y - 40.0f));
  ImGui::SetNextWindowPos(ImVec2(state.layout.width * 0.5f, state.layout.menu_height + 40.0f),
                          ImGuiCond_FirstUseEver, ImVec2(0.5f, 0.0f));
  if (!ImGui::Begin("Teach new style", &t.show,
                    ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::End();
    return;
  }
  keep_inside_display();
  ImGui::PushTextWrapPos();
  ImGui::TextDisabled(
      "Adds a style to a copy of the model, taught from 1 to 20 clips of it; every style the "
      "model knows stays as it is.");

  ImGui::BeginDisabled(t.running);
  const int ticked = static_cast<int>(std::count(t.use.begin(), t.use.end(), 1));
  ImGui::Text("Clips of the new style: %d of %zu ticked", ticked, t.clips.size());
  if (t.clips.empty()) {
    ImGui::TextColored(kRed, "%s",
                       "The clip bin holds no clip from a file: open the clips with File > Open "
                       "(or Add... in Takes), then open this again.");
  } else {
    const float rows = static_cast<float>(std::min<size_t>(t.clips.size(), 6));
    if (ImGui::BeginChild("##teach_clips",
                          ImVec2(-1, rows * ImGui::GetFrameHeightWithSpacing() +
                                         ImGui::GetStyle().WindowPadding.y * 2),
                          true)) {
      for (size_t i = 0; i < t.clips.size(); ++i) {
        ImGui::PushID(static_cast<int>(i));
        bool use = t.use[i] != 0;
        const std::string name = std::filesystem::path(t.clips[i]).filename().string();
        if (ImGui::Checkbox(name.c_str(), &use)) t.use[i] = use ? 1 : 0;
        tooltip(t.clips[i].c_str());
        ImGui::PopID();
      }
    }
    ImGui::EndChild();
  }
  if (ImGui::Button("Refresh from the bin")) state.requests.open_teach = true;
  tooltip("List the clip bin's takes again (after opening more clips)");

  ImGui::SetNextItemWidth(-90.0f);
  ImGui::InputTextWithHint("Name", "sneaky", t.name, sizeof t.name);
  tooltip(
      "The new style's name: letters, digits, '-' and '_', not a style the model has; it "
      "appears in every style list");
  const std::string name_problem = style_name_problem(t.name, state.style.styles);
  if (t.name[0] != '\0' && !name_problem.empty())
    ImGui::TextColored(kRed, "%s", name_problem.c_str());

  const std::string default_out =
      state.model.path.empty()
          ? std::string("(no model loaded)")
          : taught_model_path(state.model.path, t.name[0] != '\0' ? t.name : "NAME");
  ImGui::SetNextItemWidth(-90.0f);
  ImGui::InputTextWithHint("Save as", default_out.c_str(), t.out_path, sizeof t.out_path);
  tooltip(
      "The taught model's file (empty: beside the model, as the grey text shows). An existing "
      "file is never replaced. It becomes the editor's model, also at the next start");

  if (ImGui::TreeNode("Options")) {
    ImGui::SetNextItemWidth(120.0f);
    if (ImGui::InputInt("Training steps", &t.steps, 50, 100))
      t.steps = std::clamp(t.steps, 1, 100000);
    tooltip(
        "More steps learn the style better and take longer (400, the default, about 1 to 4 "
        "minutes for 3 clips on 2 cores)");
    ImGui::SetNextItemWidth(120.0f);
    if (ImGui::InputInt("Neutral takes", &t.neutral_takes, 10, 50))
      t.neutral_takes = std::clamp(t.neutral_takes, 0, 10000);
    tooltip("Neutral takes read for the transfers it trains on (0: the command's default, 120)");
    ImGui::SetNextItemWidth(-120.0f);
    ImGui::InputTextWithHint("Neutral folder", "shared bandai2/train", t.neutral_dir,
                             sizeof t.neutral_dir);
    tooltip(
        "A folder of neutral takes on the model's skeleton (empty: the shared data's "
        "bandai2/train)");
    ImGui::TreePop();
  }
  ImGui::EndDisabled();

  ImGui::Separator();
  if (!t.running) {
    ImGui::BeginDisabled(!state.model.loaded || ticked == 0 || !name_problem.empty());
    if (ImGui::Button("Teach")) state.requests.start_teach = true;
    ImGui::EndDisabled();
    tooltip(
        "Teach the style in the background (the editor stays usable); when it is done the "
        "taught model is loaded and the new style is style A");
    ImGui::SameLine();
    if (ImGui::Button("Close")) t.show = false;
  } else {
    const float fraction =
        t.steps_total > 0 ? static_cast<float>(t.step) / static_cast<float>(t.steps_total) : 0.0f;
    char label[96];
    if (t.step == 0) {
      std::snprintf(label, sizeof label, "reading the clips and neutral takes (%s)",
                    minutes_seconds(t.seconds).c_str());
    } else if (t.seconds_left < 0) {
      std::snprintf(label, sizeof label, "step %d of %d, %s", t.step, t.steps_total,
                    minutes_seconds(t.seconds).c_str());
    } else {
      std::snprintf(label, sizeof label, "step %d of %d, %s, about %s left", t.step, t.steps_total,
                    minutes_seconds(t.seconds).c_str(), minutes_seconds(t.seconds_left).c_str());
    }
    ImGui::ProgressBar(fraction, ImVec2(-1, 0), label);
    ImGui::TextDisabled("%s", t.status.c_str());
    ImGui::BeginDisabled(t.stopping);
    if (ImGui::Button("Stop and keep")) state.requests.stop_teach = true;
    tooltip("End now and keep the best state so far as the taught model");
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) state.requests.cancel_teach = true;
    tooltip("End now and keep nothing: no file is written, the model stays as it is");
    ImGui::EndDisabled();
    ImGui::SameLine();
    if (ImGui::Button("Hide")) t.show = false;
    tooltip("Close this window; teaching goes on (Style > Teach new style shows it again)");
  }
  if (!t.problem.empty()) ImGui::TextColored(kRed, "%s", t.problem.c_str());
  if (!t.result.empty() && !t.running) {
    if (t.result_ok || t.result_error) {
      ImGui::TextColored(t.result_ok ? kGreen : kRed, "%s", t.result.c_str());
    } else {
      ImGui::TextUnformatted(t.result.c_str());
    }
  }
  ImGui::PopTextWrapPos();
  ImGui::End();
}

}  // namespace styleerd::studio
