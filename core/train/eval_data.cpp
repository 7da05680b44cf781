#include "core/train/eval_data.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include "core/io/motion_file.h"
#include "core/train/labels.h"

namespace styleerd {

Result<std::vector<LabeledClip>> load_labeled_clips(const std::string& folder,
                                                    const LoadOptions& options) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) return Error{folder + ": not a folder"};

  std::map<std::string, ClipLabels> csv_labels;
  const fs::path csv_path = fs::path(folder) / "labels.csv";
  if (fs::exists(csv_path, ec)) {
    std::ifstream in(csv_path, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    auto parsed = parse_labels_csv(text.str(), csv_path.string());
    if (!parsed) return Error{parsed.error()};
    csv_labels = std::move(*parsed);
  }

  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    const std::string ext = file_extension(entry.path().string());
    if (entry.is_regular_file() && (ext == ".bvh" || ext == ".gltf" || ext == ".glb")) {
      files.push_back(entry.path());
    }
  }
  if (ec) return Error{folder + ": cannot list: " + ec.message()};
  std::sort(files.begin(), files.end());

  std::vector<LabeledClip> clips;
  std::map<std::pair<std::string, std::string>, int> per_group;
  for (const fs::path& file : files) {
    const std::string path = file.string();
    std::optional<ClipLabels> labels;
    if (auto it = csv_labels.find(file.filename().string()); it != csv_labels.end()) {
      labels = it->second;
    } else {
      labels = labels_from_file_name(path);
    }
    if (!labels) {
      return Error{path + ": no style and content labels (neither in labels.csv nor in the name)"};
    }
    int& count = per_group[{labels->style, labels->content}];
    if (options.max_per_group > 0 && count >= options.max_per_group) continue;

    Result<Clip> clip = read_motion(path);
    if (!clip) return Error{clip.error()};
    Result<Clip> model_clip = to_model_skeleton(*clip);
    if (!model_clip) return Error{model_clip.error()};
    if (model_clip->num_frames() < options.min_frames) continue;
    Result<ClipFeatures> features = extract_features(*model_clip);
    if (!features) return Error{path + ": " + features.error()};
    ++count;
    clips.push_back(
        {path, labels->style, labels->content, std::move(*model_clip), std::move(*features)});
  }
  if (clips.empty()) return Error{folder + ": no motion clips (.bvh, .gltf, .glb) found"};
  return clips;
}

}  // namespace styleerd
