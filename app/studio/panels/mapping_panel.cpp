// Mapping: how the current take's skeleton drives the model's joints. One row per model
// joint with the source joint chosen and how (name, structure, map, synthesized), a list of
// the source joints to reassign it (and "synthesize" where the model joint may be made from
// the rig's geometry), map files, and the map remembered for the rig.
#include <algorithm>
#include <cstdio>
#include <string>

#include <imgui.h>

#include "app/studio/joint_mapping.h"
#include "app/studio/panels/panels.h"

namespace styleerd::studio {

namespace {

const ImVec4 kRed(1.0f, 0.45f, 0.4f, 1.0f);
const ImVec4 kAmber(1.0f, 0.78f, 0.35f, 1.0f);

// What the row's combo shows: the source joint, or what a joint without one is.
std::string row_preview(const JointMatch& row) {
  if (row.method == MatchMethod::kSynthesized) return "(synthesized)";
  if (row.method == MatchMethod::kUndriven) return "(none)";
  return row.source_joint;
}

// The How column: "map" for a joint the take's map gives (reassigned here or loaded from a
// file), else the matcher's word.
const char* how_text(const JointMatch& row) {
  return row.method == MatchMethod::kGiven ? "map" : match_method_name(row.method);
}

const char* method_help(MatchMethod method) {
  switch (method) {
    case MatchMethod::kName:
      return "Chosen by its name (LeftHand, thigh_l, ...)";
    case MatchMethod::kStructure:
      return "Chosen by the hierarchy and the rest pose";
    case MatchMethod::kGiven:
      return "Given by the map (reassigned here or loaded from a file)";
    case MatchMethod::kSynthesized:
      return "The rig has no joint for it: made from the rig's geometry, never written back";
    case MatchMethod::kUndriven:
      return "No source joint drives it";
  }
  return "";
}

}  // namespace

void draw_mapping_panel(EditorState& state) {
  const ImVec2 display = ImGui::GetIO().DisplaySize;
  ImGui::SetNextWindowSize(ImVec2(440, std::min(620.0f, display.y - 60.0f)),
                           ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowPos(ImVec2(12.0f, state.layout.menu_height + 12.0f), ImGuiCond_FirstUseEver);
  if (!ImGui::Begin("Mapping", &state.mapping.show)) {
    ImGui::End();
    return;
  }
  keep_inside_display();
  MappingView& v = state.mapping;
  ImGui::PushTextWrapPos(0.0f);
  char header[256];
  std::snprintf(header, sizeof header, "%s: %d joints onto the model's %d",
                state.input_name.c_str(), v.source_joint_count, v.model_joint_count);
  ImGui::TextUnformatted(header);
  const bool custom = !state.style.joint_map.model_to_source.empty();
  ImGui::TextDisabled("%s", custom ? "This take has its own joint map"
                                   : "Automatic mapping (names, hierarchy and rest pose)");
  if (v.remembered) {
    if (v.remembered_problem.empty())
      ImGui::TextUnformatted("Map remembered for this rig");
    else
      ImGui::TextColored(kAmber, "A map stored for this rig is not used: %s",
                         v.remembered_problem.c_str());
    same_line_if_fits(ImGui::CalcTextSize("Forget").x + 2 * ImGui::GetStyle().FramePadding.x);
    if (ImGui::SmallButton("Forget")) state.requests.forget_rig_map = true;
    tooltip(
        "Stop mapping new clips of this rig with this map (the take keeps its own; the file "
        "in the settings folder is removed)");
  }
  if (!v.refused.empty()) ImGui::TextColored(kRed, "%s", v.refused.c_str());
  if (!v.error.empty()) ImGui::TextColored(kRed, "%s", v.error.c_str());
  for (const std::string& warning : v.warnings) {
    ImGui::TextColored(kAmber, "Check: %s", warning.c_str());
    tooltip(
        "The take is stylized with this mapping, but no body is built so: choose another "
        "source joint in the row (Ctrl+Z takes a reassignment back)");
  }
  ImGui::PopTextWrapPos();

  // The buttons and the path field at the bottom, the table above them.
  const float footer = ImGui::GetFrameHeightWithSpacing() * 2.2f;
  // Columns as wide as their longest entry (a rig's joint names can be long: a narrow window
  // scrolls sideways rather than cutting a name off).
  const ImGuiStyle& style = ImGui::GetStyle();
  float model_w = ImGui::CalcTextSize("Model joint").x;
  float how_w = ImGui::CalcTextSize("structure").x;
  float source_w = ImGui::CalcTextSize("(synthesized)").x;
  for (const JointMatch& row : v.rows) {
    model_w = std::max(model_w, ImGui::CalcTextSize(row.model_joint.c_str()).x);
    how_w = std::max(how_w, ImGui::CalcTextSize(how_text(row)).x);
  }
  for (const std::string& name : v.source_joints)
    source_w = std::max(source_w, ImGui::CalcTextSize(name.c_str()).x);
  source_w += ImGui::GetFrameHeight() + 2 * style.FramePadding.x;  // the combo's arrow
  const ImGuiTableFlags flags = ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV |
                                ImGuiTableFlags_ScrollY | ImGuiTableFlags_ScrollX |
                                ImGuiTableFlags_SizingFixedFit;
  if (v.available && ImGui::BeginTable("joints", 3, flags, ImVec2(0, -footer))) {
    ImGui::TableSetupScrollFreeze(1, 1);
    ImGui::TableSetupColumn("Model joint", ImGuiTableColumnFlags_WidthFixed, model_w);
    ImGui::TableSetupColumn("Source joint", ImGuiTableColumnFlags_WidthFixed, source_w);
    ImGui::TableSetupColumn("How", ImGuiTableColumnFlags_WidthFixed, how_w);
    ImGui::TableHeadersRow();
    for (size_t i = 0; i < v.rows.size(); ++i) {
      const JointMatch& row = v.rows[i];
      const bool optional = i < v.optional.size() && v.optional[i];
      ImGui::PushID(static_cast<int>(i));
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      check_fit(state, "mapping model joint " + row.model_joint,
                ImGui::CalcTextSize(row.model_joint.c_str()).x, ImGui::GetContentRegionAvail().x);
      ImGui::TextUnformatted(row.model_joint.c_str());
      ImGui::TableNextColumn();
      ImGui::SetNextItemWidth(-1);
      const std::string preview = row_preview(row);
      check_fit(
          state, "mapping source joint " + preview, ImGui::CalcTextSize(preview.c_str()).x,
          ImGui::GetContentRegionAvail().x - ImGui::GetFrameHeight() - 2 * style.FramePadding.x);
      if (ImGui::BeginCombo("##source", preview.c_str(), ImGuiComboFlags_HeightLarge)) {
        if (optional && ImGui::Selectable("(synthesize)", row.method == MatchMethod::kSynthesized))
          state.requests.assign_joint = std::make_pair(row.model_joint, std::string(kSynthesize));
        for (const std::string& name : v.source_joints) {
          const bool chosen = name == row.source_joint;
          if (ImGui::Selectable(name.c_str(), chosen) && !chosen)
            state.requests.assign_joint = std::make_pair(row.model_joint, name);
          if (chosen) ImGui::SetItemDefaultFocus();
        }
        ImGui::EndCombo();
      }
      const std::string help =
          row.method == MatchMethod::kSynthesized && !row.detail.empty()
              ? "Synthesized " + row.detail + ". Choose a source joint to drive " +
                    row.model_joint + " instead"
              : "The joint of the clip that drives " + row.model_joint +
                    "; choose another to reassign it (the take is stylized again, Ctrl+Z takes "
                    "it back)" +
                    (optional ? "; (synthesize) makes it from the rig's geometry" : "");
      tooltip(help.c_str());
      ImGui::TableNextColumn();
      const char* how = how_text(row);
      check_fit(state, std::string("mapping how ") + how, ImGui::CalcTextSize(how).x,
                ImGui::GetContentRegionAvail().x);
      ImGui::TextUnformatted(how);
      tooltip(method_help(row.method));
      ImGui::PopID();
    }
    ImGui::EndTable();
  } else if (!v.available) {
    ImGui::Dummy(ImVec2(0, std::max(0.0f, ImGui::GetContentRegionAvail().y - footer)));
  }

  ImGui::SetNextItemWidth(-1);
  ImGui::InputText("##map_path", v.path, sizeof v.path);
  tooltip("The joint map file that Save map writes and Load map reads (JSON, as styleerd map)");
  ImGui::BeginDisabled(!v.available || v.path[0] == '\0');
  if (ImGui::Button("Save map...")) state.requests.save_joint_map = std::string(v.path);
  ImGui::EndDisabled();
  tooltip(
      "Write this mapping to the file above as a joint map (for styleerd stylize --map and "
      "other takes); the file is replaced whole or not at all");
  same_line_if_fits(ImGui::CalcTextSize("Load map...").x + 2 * ImGui::GetStyle().FramePadding.x);
  ImGui::BeginDisabled(state.input.empty() || v.path[0] == '\0');
  if (ImGui::Button("Load map...")) state.requests.load_joint_map = std::string(v.path);
  ImGui::EndDisabled();
  tooltip(
      "Use the joint map in the file above for this take (and remember it for this rig); a map "
      "that does not fit the clip is refused with the reason");
  const char* reset_label = "Reset to automatic";
  same_line_if_fits(ImGui::CalcTextSize(reset_label).x + 2 * ImGui::GetStyle().FramePadding.x);
  ImGui::BeginDisabled(!custom && !v.remembered);
  if (ImGui::Button(reset_label)) state.requests.reset_joint_map = true;
  ImGui::EndDisabled();
  tooltip("Drop this take's joint map and the rig's remembered one: map by names and structure");
  ImGui::End();
}

}  // namespace styleerd::studio
