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

Clip add_rotation_noise(const Clip& clip, float sigma_degrees, uint32_t seed) {
  Clip out = clip;
  std::mt19937 rng(seed);
  std::normal_distribution<float> normal(0.0f, 1.0f);
  const float sigma_rad = glm::radians(sigma_degrees);
  for (glm::quat& q : out.local_rotations) {
    glm::vec3 axis(normal(rng), normal(rng), normal(rng));
    const float length = glm::length(axis);
    if (length < 1e-6f) continue;
    q = glm::normalize(glm::angleAxis(sigma_rad * normal(rng), axis / length) * q);
  }
  return out;
}

Clip blur_clip(const Clip& clip, int frames) {
  Clip out = clip;
  const int half = std::max(0, frames / 2);
  const int n = clip.num_frames();
  const int joints = clip.num_joints();
  for (int f = 0; f < n; ++f) {
    const int a = std::max(0, f - half);
    const int b = std::min(n - 1, f + half);
    glm::vec3 root(0);
    for (int k = a; k <= b; ++k) root += clip.root_translations[k];
    out.root_translations[f] = root / static_cast<float>(b - a + 1);
    for (int j = 0; j < joints; ++j) {
      const glm::quat centre = clip.rotations(f)[j];
      glm::vec4 sum(0);
      for (int k = a; k <= b; ++k) {
        const glm::quat q = clip.rotations(k)[j];
        // q and -q are the same rotation; average on the centre frame's hemisphere.
        const float sign = glm::dot(q, centre) < 0.0f ? -1.0f : 1.0f;
        sum += sign * glm::vec4(q.x, q.y, q.z, q.w);
      }
      out.rotations(f)[j] = glm::normalize(glm::quat(sum.w, sum.x, sum.y, sum.z));
    }
  }
  return out;
}

}  // namespace styleerd
