#include "core/train/dataset.h"

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <map>
#include <thread>

#include "core/io/atomic_file.h"
#include "core/io/motion_file.h"
#include "core/motion/mirror.h"
#include "core/motion/resample.h"
#include "core/train/labels.h"

namespace styleerd {

namespace {

namespace fs = std::filesystem;

struct LoadedFile {
  std::string error;
  Clip clip;  // on the model skeleton, resampled later if needed
  ClipLabels labels;
};

// The labels of one file, from labels.csv when given, else from its name; the error names it.
Result<ClipLabels> labels_of(const std::string& path,
                             const std::map<std::string, ClipLabels>* csv) {
  const std::string file_name = fs::path(path).filename().string();
  if (csv != nullptr) {
    const auto it = csv->find(file_name);
    if (it == csv->end()) return Error{path + ": not listed in labels.csv"};
    return it->second;
  }
  if (std::optional<ClipLabels> labels = labels_from_file_name(path)) return *labels;
  return Error{path +
               ": no labels (name is neither dataset-2_{content}_{style}_{id} nor "
               "{style}_{code}_{take}, and the folder has no labels.csv)"};
}

// Read and put on the model skeleton; features come after the frame rate is known.
LoadedFile load_one(const std::string& path, const ClipLabels& labels) {
  LoadedFile out;
  out.labels = labels;
  Result<Clip> clip = read_motion(path);
  if (!clip) {
    out.error = clip.error();
    return out;
  }
  Result<Clip> model_clip = to_model_skeleton(*clip);
  if (!model_clip) {
    out.error = model_clip.error();
    return out;
  }
  out.clip = std::move(model_clip).value();
  return out;
}

bool same_skeleton(const Skeleton& a, const Skeleton& b) {
  if (a.names != b.names || a.parents != b.parents) return false;
  for (int j = 1; j < a.num_joints(); ++j) {  // the root's offset is replaced by translations
    if (glm::length(a.rest_offsets[j] - b.rest_offsets[j]) > 1e-4f) return false;
  }
  return true;
}

}  // namespace

Result<Dataset> load_dataset(const std::string& folder, const DatasetOptions& options) {
  if (options.window_frames < 2 || options.stride_frames < 1) {
    return Error{folder + ": window must be at least 2 frames and stride at least 1"};
  }
  for (const double k : options.speeds) {
    if (!(k >= 0.5 && k <= 2.0) || k == 1.0) {
      return Error{folder + ": a speed copy's speed must be in [0.5, 2] and not 1 (was " +
                   std::to_string(k) + ")"};
    }
  }
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) return Error{folder + ": not a folder"};

  std::vector<std::string> paths;
  for (const fs::directory_entry& entry : fs::directory_iterator(folder, ec)) {
    if (!entry.is_regular_file()) continue;
    const std::string name = entry.path().filename().string();
    if (file_extension(entry.path().string()) != ".bvh") continue;
    if (!options.name_filters.empty() &&
        std::none_of(options.name_filters.begin(), options.name_filters.end(),
                     [&](const std::string& f) { return name.find(f) != std::string::npos; })) {
      continue;
    }
    paths.push_back(entry.path().string());
  }
  if (ec) return Error{folder + ": cannot list the folder: " + ec.message()};
  std::sort(paths.begin(), paths.end());
  if (options.max_files > 0 && static_cast<int>(paths.size()) > options.max_files) {
    paths.resize(options.max_files);
  }
  if (paths.empty()) return Error{folder + ": no .bvh files"};

  std::optional<std::map<std::string, ClipLabels>> csv;
  const fs::path csv_path = fs::path(folder) / "labels.csv";
  if (fs::is_regular_file(csv_path)) {
    Result<std::string> text = read_file_bytes(csv_path.string());
    if (!text) return Error{text.error()};
    auto parsed = parse_labels_csv(*text, csv_path.string());
    if (!parsed) return Error{parsed.error()};
    csv = std::move(parsed).value();
  }

  std::vector<ClipLabels> labels;
  {
    std::vector<std::string> kept;
    for (const std::string& path : paths) {
      Result<ClipLabels> l = labels_of(path, csv ? &*csv : nullptr);
      if (!l) return Error{l.error()};
      if (!options.only_style.empty() && l->style != options.only_style) continue;
      kept.push_back(path);
      labels.push_back(*l);
    }
    if (kept.empty()) {
      return Error{folder + ": no .bvh files labelled '" + options.only_style + "'"};
    }
    if (options.spread_files > 0 && static_cast<int>(kept.size()) > options.spread_files) {
      std::vector<std::string> spread_paths;
      std::vector<ClipLabels> spread_labels;
      for (int k = 0; k < options.spread_files; ++k) {
        const size_t i = static_cast<size_t>(k) * kept.size() / options.spread_files;
        spread_paths.push_back(kept[i]);
        spread_labels.push_back(labels[i]);
      }
      kept = std::move(spread_paths);
      labels = std::move(spread_labels);
    }
    paths = std::move(kept);
  }

  // Read in parallel: BVH parsing dominates loading.
  std::vector<LoadedFile> loaded(paths.size());
  std::atomic<size_t> next{0};
  auto worker = [&] {
    for (size_t i = next++; i < paths.size(); i = next++) loaded[i] = load_one(paths[i], labels[i]);
  };
  const int num_threads = std::max(1, std::min<int>(options.num_threads, paths.size()));
  std::vector<std::thread> threads;
  for (int t = 1; t < num_threads; ++t) threads.emplace_back(worker);
  worker();
  for (std::thread& t : threads) t.join();
  for (const LoadedFile& f : loaded) {
    if (!f.error.empty()) return Error{f.error};
  }

  Dataset data;
  data.neutral_style = options.neutral_style;
  data.window_frames = options.window_frames;
  data.skeleton = loaded[0].clip.skeleton;
  data.fps = loaded[0].clip.fps;
  data.layout.num_joints = data.skeleton.num_joints();
  std::vector<std::string> styles, contents;
  for (const LoadedFile& f : loaded) {
    styles.push_back(f.labels.style);
    contents.push_back(f.labels.content);
  }
  data.styles = vocabulary(styles);
  data.contents = vocabulary(contents);
  const auto neutral = std::find(data.styles.begin(), data.styles.end(), options.neutral_style);
  if (neutral == data.styles.end()) {
    return Error{folder + ": the neutral style '" + options.neutral_style +
                 "' does not occur in the data"};
  }
  if (data.styles.size() < 2 && options.only_style.empty()) {
    return Error{folder + ": the data has only one style"};
  }
  data.neutral_index = static_cast<int>(neutral - data.styles.begin());

  const int dim = data.layout.frame_dim();
  auto index_of = [](const std::vector<std::string>& vocabulary, const std::string& label) {
    return static_cast<int>(std::find(vocabulary.begin(), vocabulary.end(), label) -
                            vocabulary.begin());
  };
  // Appends a clip's features and windows.
  auto add_clip = [&](const Clip& motion, const std::string& path, int style, int content,
                      bool mirrored, double speed = 1.0) -> std::optional<Error> {
    Result<ClipFeatures> features = extract_features(motion);
    if (!features) return Error{features.error()};
    DatasetClip clip;
    clip.path = path;
    clip.style = style;
    clip.content = content;
    clip.mirrored = mirrored;
    clip.speed = speed;
    clip.first_frame = data.num_frames();
    clip.num_frames = features->num_frames;
    data.frames.insert(data.frames.end(), features->frames.begin(), features->frames.end());
    const int clip_index = static_cast<int>(data.clips.size());
    const int last_start = clip.num_frames - options.window_frames;
    int start = 0;
    for (; start <= last_start; start += options.stride_frames) {
      data.windows.push_back({clip_index, clip.first_frame + start});
    }
    if (start - options.stride_frames < last_start) {
      data.windows.push_back({clip_index, clip.first_frame + last_start});
    }
    data.clips.push_back(clip);
    return std::nullopt;
  };
  std::vector<size_t> kept_files;  // of `loaded`, per clip, while copies of it follow
  for (size_t i = 0; i < loaded.size(); ++i) {
    LoadedFile& f = loaded[i];
    if (!same_skeleton(f.clip.skeleton, data.skeleton)) {
      return Error{paths[i] + ": its skeleton differs from " + paths[0] + "'s"};
    }
    if (std::abs(f.clip.fps - data.fps) > 1e-6) f.clip = resample(f.clip, data.fps);
    if (f.clip.num_frames() < options.window_frames) {
      ++data.skipped;
      continue;
    }
    if (std::optional<Error> error =
            add_clip(f.clip, paths[i], index_of(data.styles, f.labels.style),
                     index_of(data.contents, f.labels.content), false)) {
      return *error;
    }
    if (options.mirror || !options.speeds.empty()) {
      kept_files.push_back(i);
    } else {
      f.clip = Clip{};  // free the motion as we go
    }
  }
  const size_t originals = data.clips.size();
  for (const double k : options.speeds) {
    for (size_t c = 0; c < originals; ++c) {
      Clip faster = loaded[kept_files[c]].clip;
      faster.fps = data.fps * k;  // the same frames, k times as quick
      faster = resample(faster, data.fps);
      if (faster.num_frames() < options.window_frames) {
        ++data.skipped;
        continue;
      }
      if (std::optional<Error> error = add_clip(faster, data.clips[c].path, data.clips[c].style,
                                                data.clips[c].content, false, k)) {
        return Error{data.clips[c].path + " (at " + std::to_string(k) + "x): " + error->message};
      }
    }
  }
  if (!options.mirror) {
    for (const size_t i : kept_files) loaded[i].clip = Clip{};
  }
  if (data.clips.empty()) {
    return Error{folder + ": every clip is shorter than a window of " +
                 std::to_string(options.window_frames) + " frames"};
  }
  if (options.mirror) {
    // The reference pose: the data's mean pose, as the model file's canonical_pose.
    const int rotation_dims = 4 * data.layout.num_joints;
    std::vector<double> sum(static_cast<size_t>(rotation_dims), 0.0);
    for (int k = 0; k < data.num_frames(); ++k) {
      const float* row = data.frames.data() + static_cast<size_t>(k) * dim;
      for (int d = 0; d < rotation_dims; ++d) sum[d] += row[d];
    }
    std::vector<float> mean(static_cast<size_t>(rotation_dims));
    for (int d = 0; d < rotation_dims; ++d) {
      mean[d] = static_cast<float>(sum[d] / data.num_frames());
    }
    Result<MirrorMap> map = mirror_map(data.skeleton, canonical_pose(mean, data.layout.num_joints));
    if (!map) return Error{folder + ": --mirror: " + map.error()};
    for (size_t c = 0; c < originals; ++c) {
      LoadedFile& f = loaded[kept_files[c]];
      const int content = index_of(data.contents, mirrored_label(f.labels.content));
      if (content == static_cast<int>(data.contents.size())) {
        ++data.unmirrored;  // its mirror's content is not among the data's labels
      } else if (std::optional<Error> error =
                     add_clip(mirror_clip(f.clip, *map), data.clips[c].path, data.clips[c].style,
                              content, true)) {
        return Error{data.clips[c].path + " (mirrored): " + error->message};
      }
      f.clip = Clip{};
    }
  }
  data.normalizer =
      options.fixed_normalizer ? *options.fixed_normalizer : Normalizer::fit(data.frames, dim);
  if (data.normalizer.dim() != dim) {
    return Error{folder + ": the given normalization statistics have " +
                 std::to_string(data.normalizer.dim()) + " values, the features " +
                 std::to_string(dim)};
  }
  return data;
}

}  // namespace styleerd
