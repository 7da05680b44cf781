#include "core/train/teacher.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>

#include "core/io/motion_file.h"
#include "core/model/features.h"
#include "core/model/model_weights.h"
#include "core/model/networks.h"
#include "core/model/stylizer.h"
#include "core/model/torch_util.h"
#include "core/motion/mirror.h"
#include "core/train/content_classifier.h"
#include "core/train/dataset.h"
#include "core/train/discriminator.h"
#include "core/train/labels.h"
#include "core/train/losses.h"
#include "core/train/trainer_parts.h"

namespace styleerd {

namespace {

namespace fs = std::filesystem;
using namespace train_parts;

constexpr int kMaxClips = 20;
constexpr int kWindowFrames = 24;  // the trainer's and the critic's windows

bool valid_style_name(const std::string& name) {
  if (name.empty() || name.size() > 64) return false;
  return std::all_of(name.begin(), name.end(),
                     [](unsigned char c) { return std::isalnum(c) != 0 || c == '-' || c == '_'; });
}

int branch_of(int style, int neutral) { return style < neutral ? style : style - 1; }
int style_of(int branch, int neutral) { return branch < neutral ? branch : branch + 1; }

// Copies of `t` with its columns (last dimension) taken from `source_column(c)`.
NamedTensor remap_columns(const NamedTensor& t, int64_t new_columns,
                          const std::function<int64_t(int64_t)>& source_column) {
  NamedTensor out;
  out.name = t.name;
  out.sizes = {t.sizes[0], new_columns};
  const int64_t old_columns = t.sizes[1];
  out.values.resize(static_cast<size_t>(t.sizes[0] * new_columns));
  for (int64_t r = 0; r < t.sizes[0]; ++r) {
    for (int64_t c = 0; c < new_columns; ++c) {
      out.values[r * new_columns + c] = t.values[r * old_columns + source_column(c)];
    }
  }
  return out;
}

// The folder beside the model that its training checkpoint would be: MODEL.ckpt, else MODEL
// with its extension replaced by .ckpt (the committed default model's).
std::string checkpoint_beside(const std::string& model_path) {
  for (const std::string& candidate :
       {model_path + ".ckpt", fs::path(model_path).replace_extension(".ckpt").string()}) {
    std::error_code ec;
    if (fs::is_regular_file(fs::path(candidate) / "discriminator.pt", ec) &&
        fs::is_regular_file(fs::path(candidate) / "classifier.pt", ec)) {
      return candidate;
    }
  }
  return "";
}

// Per-feature statistics (mean, std) over every frame of x [..., 6J] (positions and
// velocities, normalized).
std::pair<torch::Tensor, torch::Tensor> feature_stats(const torch::Tensor& x) {
  const torch::Tensor flat = x.reshape({-1, x.size(-1)});
  const torch::Tensor mean = flat.mean(0);
  return {mean, (flat - mean).pow(2).mean(0).sqrt()};
}

double stats_distance(const std::pair<torch::Tensor, torch::Tensor>& a,
                      const std::pair<torch::Tensor, torch::Tensor>& b) {
  return ((a.first - b.first).pow(2) + (a.second - b.second).pow(2)).mean().item<double>();
}

// The same as a differentiable loss; the standard deviation kept off zero, where its
// gradient is not finite.
torch::Tensor stats_loss(const torch::Tensor& x, const std::pair<torch::Tensor, torch::Tensor>& b) {
  const torch::Tensor flat = x.reshape({-1, x.size(-1)});
  const torch::Tensor mean = flat.mean(0);
  const torch::Tensor std = ((flat - mean).pow(2).mean(0) + 1e-8).sqrt();
  return ((mean - b.first).pow(2) + (std - b.second).pow(2)).mean();
}

// One content of the statistics term: the neutral windows to draw from and the clips'
// statistics to match.
struct StatsGroup {
  torch::Tensor neutral_windows;                   // [n] int64, indices into the neutral set
  std::pair<torch::Tensor, torch::Tensor> target;  // per-feature mean, std of the clips'
};

// Windows of `frames` every `stride` frames plus one ending at the last frame.
void add_windows(Dataset& data, int clip_index, int stride) {
  const DatasetClip& clip = data.clips[clip_index];
  const int last_start = clip.num_frames - data.window_frames;
  int start = 0;
  for (; start <= last_start; start += stride) {
    data.windows.push_back({clip_index, clip.first_frame + start});
  }
  if (start - stride < last_start)
    data.windows.push_back({clip_index, clip.first_frame + last_start});
}

Status check_options(const TeachOptions& o) {
  if (!valid_style_name(o.name)) {
    return Error{"teach: the style name '" + o.name +
                 "' must be 1 to 64 letters, digits, '-' or '_'"};
  }
  if (o.clip_paths.empty()) return Error{"teach: no clips of the new style given"};
  if (static_cast<int>(o.clip_paths.size()) > kMaxClips) {
    return Error{"teach: " + std::to_string(o.clip_paths.size()) + " clips given, at most " +
                 std::to_string(kMaxClips) + " are taught from"};
  }
  if (o.out_path.empty()) return Error{"teach: no output model path"};
  if (o.neutral_dir.empty()) {
    return Error{
        "teach: needs a folder of neutral takes for the transfers it trains on (BVH on the "
        "model's skeleton, labelled by name or labels.csv, such as bandai2's train/)"};
  }
  std::error_code ec;
  if (!fs::is_directory(o.neutral_dir, ec)) {
    return Error{o.neutral_dir + ": not a folder (teach needs a folder of neutral takes)"};
  }
  for (const std::string& clip : o.clip_paths) {
    if (fs::weakly_canonical(clip, ec) == fs::weakly_canonical(o.out_path, ec)) {
      return Error{o.out_path + ": the output would overwrite the clip " + clip};
    }
  }
  if (o.steps < 1) return Error{"teach: steps must be at least 1"};
  if (o.batch_size < kMinTeachBatchSize) {
    return Error{"teach: the batch size must be at least " + std::to_string(kMinTeachBatchSize)};
  }
  if (o.eval_every < 1 || o.eval_windows < 2) {
    return Error{"teach: eval_every must be at least 1 and eval_windows at least 2"};
  }
  if (o.clip_stride_frames < 1) return Error{"teach: the clip stride must be at least 1"};
  if (o.stats_batch < 2) return Error{"teach: the statistics batch must be at least 2"};
  if (o.stats_alphas && !(o.w_stats > 0.0)) {
    return Error{
        "teach: matching the statistics at random intensities needs a statistics "
        "term (w_stats > 0)"};
  }
  for (double w : {o.w_rec, o.w_adv, o.w_per, o.w_content, o.w_gp, o.w_mismatch, o.w_stats}) {
    if (!(w >= 0.0 && w <= kMaxTeachLossWeight)) {
      return Error{"teach: loss weights must be in [0, " +
                   std::to_string(static_cast<int>(kMaxTeachLossWeight)) + "]"};
    }
  }
  if (!(o.lr_generator > 0.0 && o.lr_discriminator > 0.0)) {
    return Error{"teach: learning rates must be positive"};
  }
  return Status::Ok();
}

// The teaching clips on the model skeleton as `styleerd stylize` maps them, as a Dataset in
// the new vocabulary (style `style`, contents chosen later).
Result<Dataset> load_clips(const TeachOptions& o, const ModelFile& old_file,
                           const ModelFile& new_file, int style, std::vector<TeachClip>& info) {
  Result<std::shared_ptr<const StylizerModel>> model =
      StylizerModel::from_file(old_file, o.model_path);
  if (!model) return Error{model.error()};
  Stylizer stylizer(*model);
  StylizeOptions so;
  so.cache_branches = false;
  stylizer.set_options(so);
  Dataset data;
  data.styles = new_file.styles;
  data.contents = new_file.contents;
  data.neutral_style = new_file.neutral_style;
  data.neutral_index = new_file.neutral_index();
  data.skeleton = new_file.skeleton;
  data.layout = new_file.layout;
  data.fps = new_file.fps;
  data.window_frames = kWindowFrames;
  data.normalizer = new_file.normalizer;
  std::optional<MirrorMap> mirror;
  if (o.mirror) {
    Result<MirrorMap> map =
        mirror_map(new_file.skeleton,
                   canonical_pose(new_file.normalizer.mean, new_file.skeleton.num_joints()));
    if (!map) return Error{"teach --mirror: the model's skeleton: " + map.error()};
    mirror = std::move(map).value();
  }
  auto add_clip = [&](const std::string& path, std::span<const float> features, int frames,
                      bool mirrored) {
    DatasetClip c;
    c.path = path;
    c.style = style;
    c.content = 0;
    c.mirrored = mirrored;
    c.first_frame = data.num_frames();
    c.num_frames = frames;
    data.frames.insert(data.frames.end(), features.begin(), features.end());
    data.clips.push_back(c);
    const size_t before = data.windows.size();
    add_windows(data, static_cast<int>(data.clips.size()) - 1, o.clip_stride_frames);
    TeachClip t;
    t.path = mirrored ? path + " (mirrored)" : path;
    t.frames = frames;
    t.windows = static_cast<int>(data.windows.size() - before);
    info.push_back(t);
  };
  for (const std::string& path : o.clip_paths) {
    Result<Clip> clip = read_motion(path);
    if (!clip) return Error{clip.error()};
    if (Status s = stylizer.prepare(*clip, stylizer.neutral_style(), 0); !s) {
      const std::string& e = s.error();
      return Error{e.find(path) != std::string::npos ? e : path + ": " + e};
    }
    const int frames = stylizer.prepared_num_frames();
    if (frames < kWindowFrames) {
      char buf[64];
      std::snprintf(buf, sizeof(buf), "%.0f", new_file.fps);
      return Error{path + ": " + std::to_string(frames) + " frames at the model's " + buf +
                   " fps; a clip to teach from needs at least " + std::to_string(kWindowFrames)};
    }
    add_clip(path, stylizer.prepared_features(), frames, false);
    if (mirror) {
      Result<ClipFeatures> mirrored =
          extract_features(mirror_clip(stylizer.prepared_model_clip(), *mirror));
      if (!mirrored) return Error{path + " (mirrored): " + mirrored.error()};
      add_clip(path, mirrored->frames, mirrored->num_frames, true);
    }
  }
  return data;
}

// The neutral takes of the folder in the new vocabulary; windows of contents the model does
// not know are left out.
Result<Dataset> load_neutral(const TeachOptions& o, const ModelFile& new_file, int* takes) {
  DatasetOptions d;
  d.neutral_style = o.neutral_style;
  d.only_style = o.neutral_style;
  d.spread_files = o.max_neutral_files;
  d.num_threads = std::max(1, o.num_threads);
  d.fixed_normalizer = new_file.normalizer;
  Result<Dataset> loaded = load_dataset(o.neutral_dir, d);
  if (!loaded) {
    return Error{loaded.error() + " (teach needs neutral takes labelled '" + o.neutral_style +
                 "' on the model's skeleton)"};
  }
  Dataset data = std::move(loaded).value();
  if (data.skeleton.names != new_file.skeleton.names ||
      data.layout.frame_dim() != new_file.layout.frame_dim()) {
    return Error{o.neutral_dir + ": its takes are not on the model's skeleton"};
  }
  if (std::abs(data.fps - new_file.fps) > 1e-6) {
    return Error{o.neutral_dir + ": its takes are at " + std::to_string(data.fps) +
                 " fps, the model's rate is " + std::to_string(new_file.fps)};
  }
  std::vector<int> content_of(data.contents.size(), -1);
  for (size_t c = 0; c < data.contents.size(); ++c) {
    content_of[c] = new_file.content_index(data.contents[c]);
  }
  std::vector<DatasetWindow> windows;
  for (const DatasetWindow& w : data.windows) {
    if (content_of[data.clips[w.clip].content] >= 0) windows.push_back(w);
  }
  if (windows.empty()) {
    return Error{o.neutral_dir + ": no neutral take has a content the model knows"};
  }
  for (DatasetClip& c : data.clips) {
    c.style = new_file.neutral_index();
    c.content = std::max(0, content_of[c.content]);
  }
  data.windows = std::move(windows);
  data.styles = new_file.styles;
  data.contents = new_file.contents;
  data.neutral_index = new_file.neutral_index();
  *takes = static_cast<int>(data.clips.size());
  return data;
}

// The named parameter of a module (it must exist).
torch::Tensor parameter(torch::nn::Module& m, const std::string& name) {
  torch::Tensor* p = m.named_parameters(true).find(name);
  TORCH_CHECK(p != nullptr, "no parameter ", name);
  return *p;
}

// Copies the old critic's weights into `to` (one style more): the style columns of the
// conditioning MLP (attention) or the style heads (no attention) move with their styles, the
// new style's are copies of copy_from's.
void expand_critic(FTAttDiscriminator& from, FTAttDiscriminator& to, int inserted, int copy_from) {
  torch::NoGradGuard no_grad;
  const int old_styles = from->options().num_styles;
  auto old_of_new = [&](int64_t s) -> int64_t {
    return s == inserted ? copy_from : s - (s > inserted ? 1 : 0);
  };
  auto old_params = from->named_parameters(true);
  for (auto& item : to->named_parameters(true)) {
    const torch::Tensor& src = old_params[item.key()];
    torch::Tensor dst = item.value();
    if (item.key() == "attention_hidden.weight") {
      for (int64_t c = 0; c < dst.size(1); ++c) {
        const int64_t source = c < old_styles + 1 ? old_of_new(c) : c - 1;
        dst.select(1, c).copy_(src.select(1, source));
      }
    } else if (item.key() == "style_heads.weight" || item.key() == "style_heads.bias") {
      for (int64_t s = 0; s < dst.size(0); ++s)
        dst.select(0, s).copy_(src.select(0, old_of_new(s)));
    } else {
      dst.copy_(src);
    }
  }
}

}  // namespace

Result<ModelFile> add_style(const ModelFile& file, const std::string& name, int copy_from) {
  if (const std::string problem = file.validate(); !problem.empty()) {
    return Error{"the model: " + problem};
  }
  if (!valid_style_name(name)) {
    return Error{"the style name '" + name + "' must be 1 to 64 letters, digits, '-' or '_'"};
  }
  if (file.style_index(name) >= 0) {
    return Error{"the model already has a style '" + name + "'"};
  }
  const int old_styles = static_cast<int>(file.styles.size());
  const int old_neutral = file.neutral_index();
  if (copy_from < 0 || copy_from >= old_styles || copy_from == old_neutral) {
    return Error{
        "the style to start the new one from must be one of the model's non-neutral "
        "styles"};
  }
  ModelFile out = file;
  out.styles.insert(std::lower_bound(out.styles.begin(), out.styles.end(), name), name);
  const int inserted = out.style_index(name);
  const int new_neutral = out.neutral_index();
  auto old_of_new = [&](int64_t s) -> int64_t {
    return s == inserted ? copy_from : s - (s > inserted ? 1 : 0);
  };

  Result<std::vector<NamedTensor>> parsed = parse_weights(file.weights, "the model's weights");
  if (!parsed) return Error{parsed.error()};
  std::map<std::string, const NamedTensor*> by_name;
  for (const NamedTensor& t : *parsed) by_name[t.name] = &t;
  const int64_t F = file.layout.frame_dim();
  const int64_t latent = file.network.latent_dim;
  const std::string branches = "style_branches.";
  std::vector<NamedTensor> weights;
  for (const NamedTensor& expected : generator_parameter_shapes(out)) {
    std::string source = expected.name;
    if (source.rfind(branches, 0) == 0) {
      const size_t dot = source.find('.', branches.size());
      const int new_branch = std::stoi(source.substr(branches.size(), dot - branches.size()));
      const int old_style = static_cast<int>(old_of_new(style_of(new_branch, new_neutral)));
      source = branches + std::to_string(branch_of(old_style, old_neutral)) + source.substr(dot);
    }
    const auto it = by_name.find(source);
    if (it == by_name.end()) return Error{"the model's weights have no '" + source + "'"};
    const NamedTensor& t = *it->second;
    NamedTensor copy;
    if (expected.name == "encoder.fc1.weight" && t.sizes.size() == 2) {
      copy = remap_columns(t, expected.sizes[1], [&](int64_t c) {
        if (c < F) return c;
        if (c < F + old_styles + 1) return F + old_of_new(c - F);
        return c - 1;  // the contents, one place on
      });
    } else if (expected.name == "decoder.fc1.weight" && t.sizes.size() == 2) {
      copy = remap_columns(t, expected.sizes[1], [&](int64_t c) {
        return c < latent ? c : latent + old_of_new(c - latent);
      });
    } else {
      copy = t;
    }
    copy.name = expected.name;
    if (copy.sizes != expected.sizes) {
      return Error{"the model's weight '" + source +
                   "' does not have the shape its metadata gives"};
    }
    weights.push_back(std::move(copy));
  }
  out.weights = serialize_weights(weights);
  return out;
}

Result<TeachSummary> teach_style(const TeachOptions& o) {
  const Clock::time_point run_start = Clock::now();
  if (Status s = check_options(o); !s) return Error{s.error()};
  TeachSummary summary;
  summary.name = o.name;
  set_torch_threads(std::max(1, o.num_threads));
  torch::manual_seed(o.seed);

  Result<LoadedModel> old_model = load_model(o.model_path);
  if (!old_model) return Error{old_model.error()};
  const ModelFile& old_file = old_model->file;
  if (old_file.style_index(o.name) >= 0) {
    return Error{o.model_path + ": the model already has a style '" + o.name + "'"};
  }
  if (old_file.neutral_style != o.neutral_style) {
    return Error{o.model_path + ": the model's neutral style is '" + old_file.neutral_style +
                 "', the neutral takes are labelled '" + o.neutral_style + "'"};
  }
  // The new vocabulary (weights follow once the nearest style is known).
  ModelFile shape_file = old_file;
  shape_file.styles.insert(
      std::lower_bound(shape_file.styles.begin(), shape_file.styles.end(), o.name), o.name);
  const int inserted = shape_file.style_index(o.name);
  const int new_neutral = shape_file.neutral_index();
  summary.style_index = inserted;
  Progress progress(o.progress);
  auto say = [&](const std::string& line) {
    if (o.progress) std::fprintf(stderr, "%s\n", line.c_str());
  };

  Result<Dataset> clips = load_clips(o, old_file, shape_file, inserted, summary.clips);
  if (!clips) return Error{clips.error()};
  int takes = 0;
  Result<Dataset> neutral = load_neutral(o, shape_file, &takes);
  if (!neutral) return Error{neutral.error()};
  summary.neutral_takes = takes;
  summary.neutral_windows = static_cast<int>(neutral->windows.size());
  say("teach: " + std::to_string(clips->clips.size()) + " clips (" +
      std::to_string(clips->windows.size()) + " windows), " + std::to_string(takes) +
      " neutral takes (" + std::to_string(neutral->windows.size()) + " windows) from " +
      o.neutral_dir);

  const std::string ckpt =
      !o.use_checkpoint
          ? ""
          : (!o.checkpoint_dir.empty() ? o.checkpoint_dir : checkpoint_beside(o.model_path));
  if (!ckpt.empty()) {
    const fs::path ckpt_model = fs::path(ckpt) / "model.styleerd";
    if (fs::exists(ckpt_model)) {
      Result<ModelFile> m = read_model_file(ckpt_model.string());
      if (!m) return Error{m.error()};
      if (m->styles != old_file.styles || m->contents != old_file.contents) {
        return Error{ckpt + ": the checkpoint's styles and contents are not the model's"};
      }
    }
  }
  summary.from_checkpoint = !ckpt.empty();

  const int J = old_file.layout.num_joints;
  const int old_styles = static_cast<int>(old_file.styles.size());
  const int num_contents = static_cast<int>(old_file.contents.size());
  StyleErd generator{nullptr};
  FTAttDiscriminator critic{nullptr};
  ContentClassifier classifier{nullptr};
  std::unique_ptr<torch::optim::Adam> opt_g, opt_d;
  ModelFile new_file;
  torch::Tensor enc_w, dec_w, enc_w0, dec_w0, enc_mask, dec_mask;
  std::vector<torch::Tensor> trained;      // the parameters that learn
  std::vector<torch::Tensor> best_values;  // their values at the best measure
  const std::string ckpt_model_path = o.out_path + ".ckpt.model";

  Status ran = guard_torch("teach", [&] {
    const Tensors tn = make_tensors(*neutral);
    // ---- D_C: the checkpoint's, or trained on the neutral windows.
    ContentClassifierOptions c_opts;
    c_opts.input_dim = 10 * J;
    c_opts.num_contents = num_contents;
    classifier = ContentClassifier(c_opts);
    const int64_t num_neutral = tn.window_start.size(0);
    if (!ckpt.empty()) {
      torch::load(classifier, (fs::path(ckpt) / "classifier.pt").string());
    } else {
      torch::optim::Adam opt_c(classifier->parameters(), torch::optim::AdamOptions(1e-3));
      const int64_t batch = std::min<int64_t>(64, num_neutral);
      for (int e = 0; e < o.classifier_epochs; ++e) {
        torch::manual_seed(stream_seed(o.seed, 1, e, 0));
        const torch::Tensor order = torch::randperm(num_neutral, torch::kInt64);
        double correct = 0;
        for (int64_t k = 0; k + batch <= num_neutral; k += batch) {
          const Batch b = make_batch(tn, order.slice(0, k, k + batch));
          const ContentClassifierOutput out = classifier(b.x_norm.slice(-1, 0, 10 * J));
          const torch::Tensor loss = torch::cross_entropy_loss(out.logits, b.content);
          opt_c.zero_grad();
          loss.backward();
          opt_c.step();
          correct += out.logits.argmax(1).eq(b.content).sum().item<double>();
        }
        progress.update("teach: content classifier epoch " + std::to_string(e + 1) + "/" +
                            std::to_string(o.classifier_epochs) + " accuracy " +
                            std::to_string(correct / std::max<int64_t>(1, num_neutral)),
                        true);
      }
    }
    classifier->eval();
    set_requires_grad(*classifier, false);

    // ---- The clips' contents: the file name's when the model knows it, else D_C's reading.
    Dataset& clip_data = *clips;
    for (size_t i = 0; i < clip_data.clips.size(); ++i) {
      DatasetClip& c = clip_data.clips[i];
      TeachClip& t = summary.clips[i];
      const std::optional<ClipLabels> named = labels_from_file_name(c.path);
      const int known = named ? old_file.content_index(c.mirrored ? mirrored_label(named->content)
                                                                  : named->content)
                              : -1;
      if (known >= 0) {
        c.content = known;
        t.content = old_file.contents[known];
        t.content_source = "file name";
        continue;
      }
      torch::NoGradGuard no_grad;
      const Tensors tc0 = make_tensors(clip_data);
      std::vector<int64_t> mine;
      for (size_t w = 0; w < clip_data.windows.size(); ++w) {
        if (clip_data.windows[w].clip == static_cast<int>(i))
          mine.push_back(static_cast<int64_t>(w));
      }
      const Batch b = make_batch(tc0, torch::tensor(mine, torch::kInt64));
      const torch::Tensor logits = classifier(b.x_norm.slice(-1, 0, 10 * J)).logits;
      const int64_t best = torch::softmax(logits, 1).mean(0).argmax().item<int64_t>();
      const double share = logits.argmax(1).eq(best).to(torch::kFloat64).mean().item<double>();
      c.content = static_cast<int>(best);
      t.content = old_file.contents[best];
      char buf[160];
      std::snprintf(buf, sizeof(buf), "nearest known content: D_C reads it in %.0f%% of windows",
                    100.0 * share);
      t.content_source = buf;
    }
    const Tensors tc = make_tensors(clip_data);
    for (const TeachClip& t : summary.clips) {
      say("teach: " + t.path + ": " + std::to_string(t.frames) + " frames, " +
          std::to_string(t.windows) + " windows, content " + t.content + " (" + t.content_source +
          ")");
    }

    // ---- Fixed evaluation windows and the clips' statistics.
    torch::manual_seed(stream_seed(o.seed, 9, 0, 0));
    const torch::Tensor eval_idx = torch::randperm(num_neutral, torch::kInt64)
                                       .slice(0, 0, std::min<int64_t>(o.eval_windows, num_neutral));
    const Batch eval_batch = make_batch(tn, eval_idx);
    const torch::Tensor clip_all =
        torch::cat({positions_part(tc, tc.norm), velocities_part(tc, tc.norm)}, -1);
    const auto clip_stats = feature_stats(clip_all);
    auto transfer_stats = [&](const GeneratorOutput& out) {
      return feature_stats(torch::cat({normalized_positions(tn, out), out.velocities_norm}, -1));
    };
    auto content_accuracy = [&](const torch::Tensor& x10) {
      return classifier(x10)
          .logits.argmax(1)
          .eq(eval_batch.content)
          .to(torch::kFloat64)
          .mean()
          .item<double>();
    };

    // ---- The nearest existing style: its transfers' statistics closest to the clips'.
    int copy_from = -1;
    {
      torch::NoGradGuard no_grad;
      StyleErd& g = old_model->generator;
      const torch::Tensor style_in =
          torch::one_hot(torch::full({eval_idx.size(0)}, old_file.neutral_index(), torch::kInt64),
                         old_styles)
              .to(torch::kFloat32);
      double best = 1e30;
      for (int s = 0; s < old_styles; ++s) {
        if (s == old_file.neutral_index()) continue;
        const torch::Tensor target =
            torch::one_hot(torch::full({eval_idx.size(0)}, s, torch::kInt64), old_styles)
                .to(torch::kFloat32);
        const GeneratorOutput out =
            g->forward(eval_batch.x_norm, style_in, eval_batch.content_onehot, target);
        const double d = stats_distance(transfer_stats(out), clip_stats);
        summary.style_distances.emplace_back(old_file.styles[s], d);
        if (d < best) {
          best = d;
          copy_from = s;
        }
      }
      summary.input_content_accuracy = content_accuracy(eval_batch.x_norm.slice(-1, 0, 10 * J));
    }
    summary.copied_from = old_file.styles[copy_from];
    {
      std::string line = "teach: style distances of the transfers to the clips:";
      for (const auto& [s, d] : summary.style_distances) {
        char buf[64];
        std::snprintf(buf, sizeof(buf), " %s %.4f", s.c_str(), d);
        line += buf;
      }
      say(line + "; the new branch starts from " + summary.copied_from + "'s");
    }
    Result<ModelFile> added = add_style(old_file, o.name, copy_from);
    if (!added) throw std::runtime_error(added.error());
    new_file = std::move(added).value();
    if (!new_file.notes.empty()) new_file.notes += "\n";
    new_file.notes += o.command_line.empty() ? "taught style " + o.name : o.command_line;
    generator = StyleErd(new_file);
    if (Status l = load_generator_weights(generator, new_file.weights, o.out_path); !l) {
      throw std::runtime_error(l.error());
    }
    old_model->generator = nullptr;  // no longer needed

    // ---- The critic, with a new style input.
    DiscriminatorOptions d_opts;
    d_opts.input_dim = 6 * J;
    d_opts.window_frames = kWindowFrames;
    d_opts.num_styles = old_styles + 1;
    d_opts.num_contents = num_contents;
    critic = FTAttDiscriminator(d_opts);
    if (!ckpt.empty()) {
      DiscriminatorOptions old_opts = d_opts;
      old_opts.num_styles = old_styles;
      FTAttDiscriminator old_critic(old_opts);
      const std::string path = (fs::path(ckpt) / "discriminator.pt").string();
      try {
        torch::load(old_critic, path);
      } catch (const c10::Error&) {
        old_opts.attention = false;  // the "no attention" ablation's critic
        d_opts.attention = false;
        old_critic = FTAttDiscriminator(old_opts);
        critic = FTAttDiscriminator(d_opts);
        torch::load(old_critic, path);
      }
      expand_critic(old_critic, critic, inserted, copy_from);
    }

    // ---- Only the new branch, its initial state and the new columns learn.
    set_requires_grad(*generator, false);
    RecurrentBranch branch = generator->style_branch(branch_of(inserted, new_neutral));
    for (torch::Tensor& p : branch->parameters()) {
      p.set_requires_grad(true);
      trained.push_back(p);
    }
    enc_w = parameter(*generator, "encoder.fc1.weight");
    dec_w = parameter(*generator, "decoder.fc1.weight");
    enc_w0 = enc_w.detach().clone();
    dec_w0 = dec_w.detach().clone();
    enc_mask = torch::zeros_like(enc_w);
    enc_mask.select(1, old_file.layout.frame_dim() + inserted).fill_(1.0f);
    dec_mask = torch::zeros_like(dec_w);
    dec_mask.select(1, new_file.network.latent_dim + inserted).fill_(1.0f);
    for (auto [w, mask] : {std::make_pair(enc_w, enc_mask), std::make_pair(dec_w, dec_mask)}) {
      w.set_requires_grad(true);
      w.register_hook([mask](torch::Tensor grad) { return grad * mask; });
      trained.push_back(w);
    }
    opt_g =
        std::make_unique<torch::optim::Adam>(trained, torch::optim::AdamOptions(o.lr_generator));
    opt_d = std::make_unique<torch::optim::Adam>(critic->parameters(),
                                                 torch::optim::AdamOptions(o.lr_discriminator));

    // ---- The frozen part of every neutral window's pass, once: encoder and neutral branch.
    torch::Tensor z_all, r0_all;
    {
      torch::NoGradGuard no_grad;
      std::vector<torch::Tensor> zs, rs;
      for (int64_t i = 0; i < num_neutral; i += 256) {
        const torch::Tensor idx =
            torch::arange(i, std::min<int64_t>(i + 256, num_neutral), torch::kInt64);
        const Batch b = make_batch(tn, idx);
        const torch::Tensor z = generator->encoder(b.x_norm, b.style_onehot, b.content_onehot);
        zs.push_back(z);
        rs.push_back(
            generator->neutral_branch(z, generator->neutral_branch->initial_state(b.content))
                .output);
      }
      z_all = torch::cat(zs, 0);
      r0_all = torch::cat(rs, 0);
    }
    const torch::Tensor eval_z = z_all.index_select(0, eval_idx);
    const torch::Tensor eval_r0 = r0_all.index_select(0, eval_idx);

    // ---- The statistics term's contents: each content of the clips that neutral windows
    // have, then the rest of the clips pooled against every neutral window.
    std::vector<StatsGroup> stats_groups;
    if (o.w_stats > 0) {
      auto clip_stats_of = [&](const torch::Tensor& windows) {
        const Batch b = make_batch(tc, windows);
        return feature_stats(
            torch::cat({positions_part(tc, b.x_norm), velocities_part(tc, b.x_norm)}, -1));
      };
      std::vector<int64_t> pooled;
      const torch::Tensor clip_contents = tc.window_content;
      for (int c = 0; c < num_contents; ++c) {
        const torch::Tensor mine = clip_contents.eq(c).nonzero().flatten();
        if (mine.size(0) == 0) continue;
        const torch::Tensor neutral_c = tn.window_content.eq(c).nonzero().flatten();
        if (neutral_c.size(0) < 2) {
          for (int64_t k = 0; k < mine.size(0); ++k) pooled.push_back(mine[k].item<int64_t>());
          continue;
        }
        stats_groups.push_back({neutral_c, clip_stats_of(mine)});
        summary.stats_contents.push_back(old_file.contents[c]);
      }
      if (!pooled.empty()) {
        stats_groups.push_back({torch::arange(num_neutral, torch::kInt64),
                                clip_stats_of(torch::tensor(pooled, torch::kInt64))});
        summary.stats_contents.push_back("(pooled)");
      }
    }
    auto onehot_new = [&](int64_t n) {
      return torch::one_hot(torch::full({n}, inserted, torch::kInt64), old_styles + 1)
          .to(torch::kFloat32);
    };
    auto transfer = [&](const torch::Tensor& z, const torch::Tensor& r0) {
      const torch::Tensor zeros = torch::zeros({z.size(0)}, torch::kInt64);
      return generator->decode(r0 + branch(z, branch->initial_state(zeros)).output,
                               onehot_new(z.size(0)));
    };
    // At intensity alpha, as the stylizer weighs it: alpha e_new + (1 - alpha) e_neutral.
    auto transfer_at = [&](const torch::Tensor& z, const torch::Tensor& r0, double alpha) {
      const torch::Tensor zeros = torch::zeros({z.size(0)}, torch::kInt64);
      const torch::Tensor neutral_onehot =
          torch::one_hot(torch::full({z.size(0)}, new_neutral, torch::kInt64), old_styles + 1)
              .to(torch::kFloat32);
      return generator->decode(r0 + alpha * branch(z, branch->initial_state(zeros)).output,
                               alpha * onehot_new(z.size(0)) + (1.0 - alpha) * neutral_onehot);
    };

    // ---- The best so far.
    double best_distance = 1e30, best_accuracy = -1.0;
    bool best_admissible = false;
    auto measure = [&](int step) {
      torch::NoGradGuard no_grad;
      const GeneratorOutput out = transfer(eval_z, eval_r0);
      const double d = stats_distance(transfer_stats(out), clip_stats);
      const double acc = content_accuracy(classifier_input(tn, out, normalized_positions(tn, out)));
      const bool admissible = acc >= o.content_keep * summary.input_content_accuracy;
      if (step == 0) summary.initial_distance = d;
      // The latest admissible state (keep_lowest_distance: the admissible one closest to the
      // clips); until one is admissible, the highest accuracy.
      const bool better =
          o.keep_last ||
          (admissible ? (!best_admissible || !o.keep_lowest_distance || d < best_distance)
                      : (!best_admissible && acc > best_accuracy));
      if (better) {
        best_admissible = admissible;
        best_distance = d;
        best_accuracy = acc;
        summary.best_step = step;
        summary.best_distance = d;
        summary.best_content_accuracy = acc;
        best_values.clear();
        for (const torch::Tensor& p : trained) best_values.push_back(p.detach().clone());
      }
      return std::make_pair(d, acc);
    };
    // Writes the generator with the best values (and the frozen entries as they were).
    auto write_best = [&](const std::string& path) -> Status {
      torch::NoGradGuard no_grad;
      std::vector<torch::Tensor> current;
      for (const torch::Tensor& p : trained) current.push_back(p.detach().clone());
      for (size_t i = 0; i < trained.size(); ++i) trained[i].detach().copy_(best_values[i]);
      enc_w.detach().copy_(torch::where(enc_mask > 0, enc_w, enc_w0));
      dec_w.detach().copy_(torch::where(dec_mask > 0, dec_w, dec_w0));
      Status saved = save_model(new_file, generator, path);
      for (size_t i = 0; i < trained.size(); ++i) trained[i].detach().copy_(current[i]);
      return saved;
    };

    const auto [d0, acc0] = measure(0);
    {
      char line[200];
      std::snprintf(line, sizeof(line),
                    "teach: start: style distance %.4f, content kept %.1f%% (inputs %.1f%%)", d0,
                    100 * acc0, 100 * summary.input_content_accuracy);
      say(line);
    }
    const int64_t num_clip_windows = tc.window_start.size(0);
    const int64_t batch = o.batch_size;
    const double limit_s = o.time_limit_minutes > 0 ? o.time_limit_minutes * 60.0 : 1e30;
    Clock::time_point last_checkpoint = Clock::now();
    const Clock::time_point loop_start = Clock::now();  // the ETA leaves the loading out
    double last_d = d0, last_acc = acc0;
    double rec_mean = 0, adv_mean = 0, cri_mean = 0, stats_mean = 0, stats_value = 0;
    int step = 0;
    while (step < o.steps) {
      if (o.cancel != nullptr && o.cancel->load()) {
        summary.cancelled = true;
        break;
      }
      if (seconds_since(run_start) + 5.0 > limit_s) {
        summary.timed_out = true;
        break;
      }
      torch::manual_seed(stream_seed(o.seed, 0, 1, static_cast<uint64_t>(step)));
      const torch::Tensor idx_n = torch::randint(0, num_neutral, {batch}, torch::kInt64);
      const torch::Tensor idx_c = torch::randint(0, num_clip_windows, {batch}, torch::kInt64);
      const Batch bn = make_batch(tn, idx_n);
      const Batch bc = make_batch(tc, idx_c);
      const torch::Tensor target = onehot_new(batch);

      // Generator: neutral windows to the new style, the clips reconstructed as it.
      const GeneratorOutput out =
          transfer(z_all.index_select(0, idx_n), r0_all.index_select(0, idx_n));
      const torch::Tensor out_pos = normalized_positions(tn, out);
      const torch::Tensor fake = torch::cat({out_pos, out.velocities_norm}, -1);
      set_requires_grad(*critic, false);
      const torch::Tensor adv = lsgan_generator_loss(critic(fake, target, bn.content_onehot));
      set_requires_grad(*critic, true);
      const ContentClassifierOutput judged = classifier(classifier_input(tn, out, out_pos));
      std::vector<torch::Tensor> reference;
      {
        torch::NoGradGuard no_grad;
        reference = classifier(bn.x_norm.slice(-1, 0, 10 * J)).features;
      }
      const torch::Tensor per = perceptual_loss(judged.features, reference);
      const torch::Tensor ce = torch::cross_entropy_loss(judged.logits, bn.content);
      const torch::Tensor zc = generator->encoder(bc.x_norm, bc.style_onehot, bc.content_onehot);
      const torch::Tensor r0c =
          generator->neutral_branch(zc, generator->neutral_branch->initial_state(bc.content))
              .output;
      const GeneratorOutput rec_out = generator->decode(
          r0c + branch(zc, branch->initial_state(torch::zeros({batch}, torch::kInt64))).output,
          target);
      const RecLoss rec = reconstruction_loss(tc, bc, rec_out, normalized_positions(tc, rec_out));
      torch::Tensor loss_g = o.w_rec * rec.total + o.w_adv * adv + o.w_per * per + o.w_content * ce;
      if (!stats_groups.empty()) {
        torch::Tensor st = torch::zeros({}, torch::kFloat32);
        std::vector<torch::Tensor> picks;
        for (const StatsGroup& g : stats_groups) {
          picks.push_back(g.neutral_windows.index_select(
              0, torch::randint(0, g.neutral_windows.size(0), {o.stats_batch}, torch::kInt64)));
        }
        const torch::Tensor alphas =
            torch::rand({static_cast<int64_t>(stats_groups.size())}, torch::kFloat64);
        for (size_t k = 0; k < stats_groups.size(); ++k) {
          const StatsGroup& g = stats_groups[k];
          const torch::Tensor z = z_all.index_select(0, picks[k]);
          const torch::Tensor r0 = r0_all.index_select(0, picks[k]);
          const GeneratorOutput so = transfer(z, r0);
          st = st + stats_loss(torch::cat({normalized_positions(tn, so), so.velocities_norm}, -1),
                               g.target);
          if (o.stats_alphas) {
            // At a random intensity the statistics go the same share of the way from the
            // untouched transfer's (alpha 0) to the clips'.
            const double a = alphas[static_cast<int64_t>(k)].item<double>();
            std::pair<torch::Tensor, torch::Tensor> start;
            {
              torch::NoGradGuard no_grad;
              const GeneratorOutput s0 = transfer_at(z, r0, 0.0);
              start =
                  feature_stats(torch::cat({normalized_positions(tn, s0), s0.velocities_norm}, -1));
            }
            const GeneratorOutput sa = transfer_at(z, r0, a);
            st = st + stats_loss(torch::cat({normalized_positions(tn, sa), sa.velocities_norm}, -1),
                                 {start.first + a * (g.target.first - start.first),
                                  start.second + a * (g.target.second - start.second)});
          }
        }
        stats_value = st.item<double>() / static_cast<double>(stats_groups.size());
        if (step == 0) summary.stats_first = stats_value;
        loss_g = loss_g + (o.w_stats / static_cast<double>(stats_groups.size())) * st;
      }
      opt_g->zero_grad();
      loss_g.backward();
      opt_g->step();

      // Critic: the clips under the new style are real; transfers and neutral windows under it
      // are fakes.
      const torch::Tensor real =
          torch::cat({positions_part(tc, bc.x_norm), velocities_part(tc, bc.x_norm)}, -1)
              .detach()
              .requires_grad_(true);
      const torch::Tensor real_scores = critic(real, target, bc.content_onehot);
      const torch::Tensor gp = r1_penalty(real_scores, real);
      const torch::Tensor fake_scores = critic(fake.detach(), target, bn.content_onehot);
      torch::Tensor cri = lsgan_critic_loss(real_scores, fake_scores);
      if (o.w_mismatch > 0) {
        const torch::Tensor neutral_real =
            torch::cat({positions_part(tn, bn.x_norm), velocities_part(tn, bn.x_norm)}, -1);
        cri = cri + o.w_mismatch * lsgan_fake_loss(critic(neutral_real, target, bn.content_onehot));
      }
      const torch::Tensor loss_d = cri + o.w_gp * gp;
      opt_d->zero_grad();
      loss_d.backward();
      opt_d->step();

      ++step;
      summary.steps = step;
      const double n = std::min(step, 20);
      rec_mean += (rec.total.item<double>() - rec_mean) / n;
      adv_mean += (adv.item<double>() - adv_mean) / n;
      cri_mean += (cri.item<double>() - cri_mean) / n;
      stats_mean += (stats_value - stats_mean) / n;
      summary.stats_last = stats_mean;
      if (step % o.eval_every == 0 || step == o.steps) {
        std::tie(last_d, last_acc) = measure(step);
      }
      if (o.on_step) o.on_step(step, o.steps);
      const double elapsed = seconds_since(run_start);
      const double eta =
          std::min(seconds_since(loop_start) / step * (o.steps - step), limit_s - elapsed);
      char line[256];
      std::snprintf(line, sizeof(line),
                    "teach %s: step %d/%d %3d%% ETA %s | rec %.4f adv %.3f cri %.3f stats %.4f | "
                    "distance %.4f content %.1f%% | best at step %d: %.4f",
                    o.name.c_str(), step, o.steps, 100 * step / o.steps,
                    format_duration(eta).c_str(), rec_mean, adv_mean, cri_mean, stats_mean, last_d,
                    100 * last_acc, summary.best_step, summary.best_distance);
      progress.update(line, step == o.steps);
      if (seconds_since(last_checkpoint) > o.checkpoint_minutes * 60.0) {
        if (Status s = write_best(ckpt_model_path); !s) throw std::runtime_error(s.error());
        last_checkpoint = Clock::now();
      }
    }
    if (summary.cancelled || summary.timed_out) {
      std::tie(last_d, last_acc) = measure(step);  // the last steps count too
      progress.update(std::string("teach: ") + (summary.cancelled ? "cancelled" : "time limit") +
                          " at step " + std::to_string(step) + "; keeping the best so far (step " +
                          std::to_string(summary.best_step) + ")",
                      true);
    }
    if (Status s = write_best(o.out_path); !s) throw std::runtime_error(s.error());
  });
  if (!ran) return Error{ran.error()};
  std::error_code ec;
  fs::remove(ckpt_model_path, ec);
  summary.seconds = seconds_since(run_start);
  return summary;
}

}  // namespace styleerd
