// A file browser inside the editor (no native dialog library): open a motion file, choose
// the reference folder, or pick where an export goes.
#include <algorithm>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <imgui.h>

#include "app/studio/panels/panels.h"
#include "core/io/motion_file.h"

namespace styleerd::studio {

namespace fs = std::filesystem;

namespace {

const char* title(FileBrowser::Purpose purpose) {
  switch (purpose) {
    case FileBrowser::Purpose::kOpenMotion:
      return "Open motion file###browser";
    case FileBrowser::Purpose::kChooseReferenceFolder:
      return "Choose reference folder###browser";
    case FileBrowser::Purpose::kExportMotion:
      return "Export stylized motion###browser";
    case FileBrowser::Purpose::kExportFrames:
      return "Export frames to folder###browser";
    case FileBrowser::Purpose::kExportAll:
      return "Export all takes to folder###browser";
  }
  return "Files###browser";
}

}  // namespace

void open_file_browser(EditorState& state, FileBrowser::Purpose purpose) {
  FileBrowser& b = state.browser;
  b.open = true;
  b.purpose = purpose;
  b.error.clear();
  b.selected.clear();
  if (purpose == FileBrowser::Purpose::kChooseReferenceFolder && !state.reference_folder.empty())
    b.folder = state.reference_folder;
  // Opening and exporting start beside the open file, where its takes usually are.
  std::error_code ec;
  const fs::path current = fs::path(state.input.path).parent_path();
  if ((purpose == FileBrowser::Purpose::kOpenMotion ||
       purpose == FileBrowser::Purpose::kExportMotion ||
       purpose == FileBrowser::Purpose::kExportAll) &&
      !state.input.path.empty() && fs::is_directory(current, ec))
    b.folder = current.string();
  if (purpose == FileBrowser::Purpose::kExportMotion && b.file_name[0] == '\0') {
    const std::string name = state.input_name + "_stylized.bvh";
    std::snprintf(b.file_name, sizeof(b.file_name), "%s", name.c_str());
  }
}

void draw_file_browser_panel(EditorState& state) {
  FileBrowser& b = state.browser;
  ImGui::SetNextWindowSize(ImVec2(560, 440), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowPos(ImVec2(200, 120), ImGuiCond_FirstUseEver);
  if (!ImGui::Begin(title(b.purpose), &b.open)) {
    ImGui::End();
    return;
  }
  keep_inside_display();
  std::error_code ec;
  if (!fs::is_directory(b.folder, ec)) b.folder = fs::current_path(ec).string();
  if (ImGui::Button("Up")) b.folder = fs::path(b.folder).parent_path().string();
  tooltip("The folder above this one");
  ImGui::SameLine();
  ImGui::PushTextWrapPos();
  ImGui::TextUnformatted(b.folder.c_str());
  ImGui::PopTextWrapPos();

  std::vector<fs::directory_entry> folders, files;
  for (const fs::directory_entry& e : fs::directory_iterator(b.folder, ec)) {
    std::error_code e2;
    if (e.path().filename().string().starts_with(".")) continue;
    if (e.is_directory(e2)) {
      folders.push_back(e);
    } else if (e.is_regular_file(e2) && is_motion_file(e.path().string())) {
      files.push_back(e);
    }
  }
  if (ec) b.error = b.folder + ": " + ec.message();
  auto by_name = [](const fs::directory_entry& a, const fs::directory_entry& c) {
    return a.path().filename() < c.path().filename();
  };
  std::sort(folders.begin(), folders.end(), by_name);
  std::sort(files.begin(), files.end(), by_name);

  const float footer = ImGui::GetFrameHeightWithSpacing() *
                       (b.purpose == FileBrowser::Purpose::kOpenMotion ? 3.5f : 2.5f);
  ImGui::BeginChild("entries", ImVec2(0, -footer), true);
  std::string enter;
  for (const fs::directory_entry& e : folders) {
    std::string label(1, '[');
    label += e.path().filename().string();
    label += ']';
    if (ImGui::Selectable(label.c_str(), false, ImGuiSelectableFlags_AllowDoubleClick) &&
        ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) {
      enter = e.path().string();
    }
  }
  const bool opening = b.purpose == FileBrowser::Purpose::kOpenMotion;
  for (const fs::directory_entry& e : files) {
    const std::string name = e.path().filename().string();
    auto ticked = std::find(b.selected.begin(), b.selected.end(), name);
    const bool selected = name == b.file_name || ticked != b.selected.end();
    if (ImGui::Selectable(name.c_str(), selected, ImGuiSelectableFlags_AllowDoubleClick)) {
      if (opening && ImGui::GetIO().KeyCtrl) {
        // Ctrl+click ticks several files to open into the bin at once.
        if (b.selected.empty() && b.file_name[0] != '\0' && name != b.file_name)
          b.selected.push_back(b.file_name);
        if (ticked != b.selected.end()) {
          b.selected.erase(ticked);
        } else {
          b.selected.push_back(name);
        }
      } else {
        b.selected.clear();
      }
      std::snprintf(b.file_name, sizeof(b.file_name), "%s", name.c_str());
      if (ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left) && opening) {
        state.requests.open_files.push_back(e.path().string());
        b.open = false;
      }
    }
  }
  ImGui::EndChild();
  if (!enter.empty()) b.folder = enter;

  const fs::path chosen = fs::path(b.folder) / b.file_name;
  switch (b.purpose) {
    case FileBrowser::Purpose::kOpenMotion:
    case FileBrowser::Purpose::kExportMotion: {
      const bool open = b.purpose == FileBrowser::Purpose::kOpenMotion;
      if (open && b.selected.size() > 1) {
        const std::string names = std::to_string(b.selected.size()) + " files ticked";
        ImGui::TextDisabled("%s", names.c_str());
        tooltip("Ctrl+click a file to tick or untick it; Open adds them all to the bin");
      } else {
        ImGui::SetNextItemWidth(-120);
        ImGui::InputText("##name", b.file_name, sizeof(b.file_name));
        tooltip(
            "The file's name in this folder (double click a file to open it, Ctrl+click "
            "several to open them together)");
      }
      ImGui::SameLine();
      if (ImGui::Button(open ? "Open" : "Export", ImVec2(-1, 0)) &&
          (b.file_name[0] != '\0' || !b.selected.empty())) {
        if (open && b.selected.size() > 1) {
          for (const std::string& name : b.selected)
            state.requests.open_files.push_back((fs::path(b.folder) / name).string());
        } else if (open) {
          state.requests.open_files.push_back(chosen.string());
        } else {
          state.requests.export_motion = chosen.string();
        }
        b.open = false;
      }
      tooltip(open ? "Open the chosen files into the clip bin; the last becomes the input"
                   : "Write the stylized clip to this file");
      if (!open) ImGui::TextDisabled("The extension picks the format: .bvh, .gltf or .glb");
      if (open) {
        const std::string all = "Open all " + std::to_string(files.size()) + " in this folder";
        ImGui::BeginDisabled(files.empty());
        if (ImGui::Button(all.c_str(), ImVec2(-1, 0))) {
          state.requests.open_files.push_back(b.folder);
          b.open = false;
        }
        ImGui::EndDisabled();
        tooltip("Every .bvh, .gltf and .glb file here into the clip bin, by name");
      }
      break;
    }
    case FileBrowser::Purpose::kExportAll: {
      ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x * 0.5f);
      ImGui::Combo("Format", &b.export_all_format, "Each take's own\0BVH\0glTF\0GLB\0");
      tooltip(
          "The format of every file written; each take's own keeps its input's (the demo: BVH)");
      const std::string label =
          "Export all " + std::to_string(state.bin.size()) + " takes into this folder";
      if (ImGui::Button(label.c_str(), ImVec2(-1, 0))) {
        const char* ext[] = {"", ".bvh", ".gltf", ".glb"};
        state.requests.export_all_dir = b.folder;
        state.requests.export_all_extension = ext[std::clamp(b.export_all_format, 0, 3)];
        b.open = false;
      }
      tooltip(
          "Each take stylized with its own labels and settings, written as <take name>.<ext> in "
          "this folder, in the background (a take with the same name as another, or that would "
          "overwrite its own input, is refused before anything is written)");
      break;
    }
    case FileBrowser::Purpose::kChooseReferenceFolder:
      if (ImGui::Button("Use this folder", ImVec2(-1, 0))) {
        state.reference_folder = b.folder;
        state.requests.rescan_references = true;
        b.open = false;
      }
      tooltip("Take the clips in this folder as the reference library");
      break;
    case FileBrowser::Purpose::kExportFrames:
      if (ImGui::Button("Export the frames here", ImVec2(-1, 0))) {
        state.requests.export_frames_dir = b.folder;
        state.requests.export_frames_format = b.frames_format;
        b.open = false;
      }
      tooltip("Render the export range into this folder, one image per frame");
      break;
  }
  if (!b.error.empty()) ImGui::TextColored(ImVec4(1, 0.45f, 0.4f, 1), "%s", b.error.c_str());
  ImGui::End();
}

}  // namespace styleerd::studio
