#include "core/train/judges.h"

#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <sstream>

#include "core/io/atomic_file.h"
#include "core/model/torch_util.h"
#include "core/train/discriminator.h"
#include "core/train/labels.h"
#include "core/train/losses.h"

namespace styleerd {
namespace {

constexpr char kFormat[] = "styleerd-judges 1";
constexpr double kRotationStdFloor = 0.05;  // quaternion components (about 6 degrees)
constexpr double kPositionStdFloor = 0.02;  // metres
constexpr double kDaeNoise = 0.03;          // supplementary A: N(0, 0.03) on rotations
constexpr double kCropShare = 0.3;          // batches cut to 10-23 frames
const std::vector<int64_t> kClassifierChannels = {64, 64, 64};
const std::vector<int64_t> kEncoderChannels = {64, 32};

// Temporal convolutions, mean over time, one linear layer.
class WindowClassifierImpl : public torch::nn::Module {
 public:
  WindowClassifierImpl(int input_dim, int num_classes, bool instance_norm) {
    convs_ = register_module(
        "convs", TemporalConvStack(input_dim, kClassifierChannels, instance_norm, true));
    head_ = register_module("head", torch::nn::Linear(kClassifierChannels.back(), num_classes));
  }
  torch::Tensor forward(const torch::Tensor& x) {  // [B, T, F] -> [B, classes]
    return head_->forward(convs_->forward(x.transpose(1, 2)).back().mean(2));
  }

 private:
  TemporalConvStack convs_{nullptr};
  torch::nn::Linear head_{nullptr};
};
TORCH_MODULE(WindowClassifier);

// Convolutional encoder (the FMD features), nearest upsampling and two convolutions back to
// unit quaternions.
class DenoisingAutoencoderImpl : public torch::nn::Module {
 public:
  explicit DenoisingAutoencoderImpl(int num_joints) : num_joints_(num_joints) {
    encoder_ = register_module("encoder",
                               TemporalConvStack(4 * num_joints, kEncoderChannels, false, true));
    decode0_ = register_module(
        "decode0", torch::nn::Conv1d(torch::nn::Conv1dOptions(kEncoderChannels.back(),
                                                              kEncoderChannels.front(), 5)
                                         .padding(2)));
    decode1_ = register_module(
        "decode1",
        torch::nn::Conv1d(
            torch::nn::Conv1dOptions(kEncoderChannels.front(), 4 * num_joints, 5).padding(2)));
  }
  torch::Tensor encode(const torch::Tensor& x) {  // [B, T, 4J] -> [B, C, T']
    return encoder_->forward(x.transpose(1, 2)).back();
  }
  torch::Tensor forward(const torch::Tensor& x) {  // [B, T, 4J] -> [B, T, J, 4], unit
    auto h = torch::nn::functional::interpolate(encode(x),
                                                torch::nn::functional::InterpolateFuncOptions()
                                                    .size(std::vector<int64_t>{x.size(1)})
                                                    .mode(torch::kNearest));
    h = decode1_->forward(torch::leaky_relu(decode0_->forward(h), 0.2));
    auto q = h.transpose(1, 2).reshape({x.size(0), x.size(1), num_joints_, 4});
    return q / q.norm(2, -1, true).clamp_min(1e-6);
  }

 private:
  int num_joints_;
  TemporalConvStack encoder_{nullptr};
  torch::nn::Conv1d decode0_{nullptr}, decode1_{nullptr};
};
TORCH_MODULE(DenoisingAutoencoder);

std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (size_t i = 0; i < v.size(); ++i) out += (i ? "\n" : "") + v[i];
  return out;
}

std::vector<std::string> split_lines(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

int index_of(const std::vector<std::string>& v, const std::string& name) {
  auto it = std::find(v.begin(), v.end(), name);
  return it == v.end() ? -1 : static_cast<int>(it - v.begin());
}

}  // namespace

std::vector<int> window_starts(int num_frames, int length, int stride) {
  std::vector<int> starts;
  if (num_frames < Judges::kMinWindowFrames || length <= 0 || stride <= 0) return starts;
  if (num_frames <= length) return {0};
  for (int s = 0; s + length <= num_frames; s += stride) starts.push_back(s);
  return starts;
}

struct Judges::Impl {
  std::vector<std::string> styles, contents;
  int num_joints = 21;
  int window_frames = 24;
  torch::Tensor mean, std;  // [7 J]
  WindowClassifier style{nullptr}, content{nullptr};
  DenoisingAutoencoder dae{nullptr};
  std::string summary;

  void build() {
    style = WindowClassifier(7 * num_joints, static_cast<int>(styles.size()), false);
    // No InstanceNorm in the content judge: with mean pooling after it, a normalized last
    // layer keeps too little (it stalled near chance on bandai2 in a first run).
    content = WindowClassifier(7 * num_joints, static_cast<int>(contents.size()), false);
    dae = DenoisingAutoencoder(num_joints);
  }
  void eval() {
    style->eval();
    content->eval();
    dae->eval();
  }

  // [frames, frame_dim] view of a clip's features (no copy).
  static torch::Tensor frames_tensor(const ClipFeatures& f) {
    return torch::from_blob(const_cast<float*>(f.frames.data()),
                            {f.num_frames, f.layout.frame_dim()}, torch::kFloat);
  }
  torch::Tensor classifier_frames(const ClipFeatures& f) const {
    return (frames_tensor(f).narrow(1, 0, 7 * num_joints) - mean) / std;
  }
  torch::Tensor rotation_frames(const ClipFeatures& f) const {
    return frames_tensor(f).narrow(1, 0, 4 * num_joints);
  }
  static torch::Tensor windows(const torch::Tensor& frames, const std::vector<int>& starts,
                               int length) {
    std::vector<torch::Tensor> parts;
    parts.reserve(starts.size());
    for (int s : starts) parts.push_back(frames.narrow(0, s, length));
    return torch::stack(parts);
  }
  Status check(const ClipFeatures& f, const std::vector<int>& starts, int length) const {
    const std::string where = "judges";
    if (f.layout.num_joints != num_joints) {
      return Error{where + ": clip has " + std::to_string(f.layout.num_joints) +
                   " joints, the judges " + std::to_string(num_joints)};
    }
    if (length < kMinWindowFrames) {
      return Error{where + ": windows need at least " + std::to_string(kMinWindowFrames) +
                   " frames, got " + std::to_string(length)};
    }
    if (starts.empty()) return Error{where + ": no windows"};
    for (int s : starts) {
      if (s < 0 || s + length > f.num_frames) {
        return Error{where + ": window [" + std::to_string(s) + ", " + std::to_string(s + length) +
                     ") is outside the clip's " + std::to_string(f.num_frames) + " frames"};
      }
    }
    return Status::Ok();
  }
};

Judges::Judges(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Judges::~Judges() = default;

const std::vector<std::string>& Judges::styles() const { return impl_->styles; }
const std::vector<std::string>& Judges::contents() const { return impl_->contents; }
int Judges::find_style(const std::string& name) const { return index_of(impl_->styles, name); }
int Judges::find_content(const std::string& name) const { return index_of(impl_->contents, name); }
int Judges::window_frames() const { return impl_->window_frames; }
int Judges::num_joints() const { return impl_->num_joints; }
const std::string& Judges::training_summary() const { return impl_->summary; }

Result<std::unique_ptr<Judges>> Judges::train(const std::vector<LabeledClip>& clips,
                                              const JudgeOptions& options,
                                              const std::function<void(const std::string&)>& log) {
  if (clips.empty()) return Error{"judges: no training clips"};
  if (options.window_frames < kMinWindowFrames || options.stride_frames <= 0 ||
      options.batch_size <= 0 || options.epochs <= 0) {
    return Error{"judges: bad options (window >= 10 frames, positive stride, batch, epochs)"};
  }
  auto impl = std::make_unique<Impl>();
  impl->num_joints = clips.front().features.layout.num_joints;
  impl->window_frames = options.window_frames;
  std::vector<std::string> style_names, content_names;
  for (const LabeledClip& c : clips) {
    if (c.features.layout.num_joints != impl->num_joints) {
      return Error{c.path + ": " + std::to_string(c.features.layout.num_joints) +
                   " joints, other clips " + std::to_string(impl->num_joints)};
    }
    style_names.push_back(c.style);
    content_names.push_back(c.content);
  }
  impl->styles = vocabulary(style_names);
  impl->contents = vocabulary(content_names);
  if (impl->styles.size() < 2 || impl->contents.size() < 2) {
    return Error{"judges: need at least 2 styles and 2 contents in the training clips"};
  }

  const auto started = std::chrono::steady_clock::now();
  auto seconds = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  };
  int epochs_done = 0;
  int64_t num_windows = 0;
  double last_losses[3] = {0, 0, 0};
  double last_accuracy[2] = {0, 0};
  Status status = guard_torch("judges training", [&] {
    torch::manual_seed(options.seed);
    std::mt19937 rng(options.seed);
    const int joints = impl->num_joints;
    const int length = options.window_frames;

    // Normalization statistics of the clean training frames, standard deviations floored.
    std::vector<torch::Tensor> all_frames;
    for (const LabeledClip& c : clips) {
      all_frames.push_back(Impl::frames_tensor(c.features).narrow(1, 0, 7 * joints));
    }
    auto stacked = torch::cat(all_frames);
    impl->mean = stacked.mean(0);
    auto floor = torch::full({7 * joints}, kPositionStdFloor);
    floor.narrow(0, 0, 4 * joints).fill_(kRotationStdFloor);
    impl->std = torch::max(stacked.std(0), floor);
    impl->build();

    std::vector<std::vector<int>> starts;
    std::vector<int64_t> style_labels, content_labels;
    std::vector<torch::Tensor> rotation_windows;
    for (const LabeledClip& c : clips) {
      starts.push_back(window_starts(c.features.num_frames, length, options.stride_frames));
      if (c.features.num_frames < length) starts.back().clear();  // full windows only
      for (size_t w = 0; w < starts.back().size(); ++w) {
        style_labels.push_back(index_of(impl->styles, c.style));
        content_labels.push_back(index_of(impl->contents, c.content));
      }
      if (!starts.back().empty()) {
        rotation_windows.push_back(
            Impl::windows(impl->rotation_frames(c.features), starts.back(), length));
      }
    }
    TORCH_CHECK(!rotation_windows.empty(), "no clip is ", length, " frames long");
    auto rotations = torch::cat(rotation_windows);  // [N, T, 4J]
    auto y_style = torch::tensor(style_labels, torch::kLong);
    auto y_content = torch::tensor(content_labels, torch::kLong);
    num_windows = rotations.size(0);

    torch::optim::Adam style_opt(impl->style->parameters(),
                                 torch::optim::AdamOptions(options.learning_rate));
    torch::optim::Adam content_opt(impl->content->parameters(),
                                   torch::optim::AdamOptions(options.learning_rate));
    torch::optim::Adam dae_opt(impl->dae->parameters(),
                               torch::optim::AdamOptions(options.learning_rate));
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);

    for (int epoch = 0; epoch < options.epochs; ++epoch) {
      // Fresh augmentation each epoch: a quarter of the clips clean, the rest with 0.5-2.5
      // degrees of rotation noise, a 3- or 5-frame blur, or both.
      std::vector<torch::Tensor> parts;
      for (size_t i = 0; i < clips.size(); ++i) {
        if (starts[i].empty()) continue;
        const int mode = static_cast<int>(rng() % 4);
        if (mode == 0) {
          parts.push_back(
              Impl::windows(impl->classifier_frames(clips[i].features), starts[i], length));
          continue;
        }
        Clip clip = clips[i].model_clip;
        if (mode & 1) clip = add_rotation_noise(clip, 0.5f + 2.0f * unit(rng), rng());
        if (mode & 2) clip = blur_clip(clip, rng() % 2 ? 5 : 3);
        Result<ClipFeatures> f = extract_features(clip);
        TORCH_CHECK(f.ok(), f.error());
        parts.push_back(Impl::windows(impl->classifier_frames(*f), starts[i], length).clone());
      }
      auto x_all = torch::cat(parts);  // [N, T, 7J]
      impl->style->train();
      impl->content->train();
      impl->dae->train();
      auto order = torch::randperm(num_windows, torch::kLong);
      double sums[3] = {0, 0, 0};
      int64_t correct[2] = {0, 0};
      int batches = 0;
      for (int64_t b = 0; b < num_windows; b += options.batch_size) {
        auto idx = order.narrow(0, b, std::min<int64_t>(options.batch_size, num_windows - b));
        auto x = x_all.index_select(0, idx);
        if (unit(rng) < kCropShare) {
          const int crop = kMinWindowFrames + static_cast<int>(rng() % (length - kMinWindowFrames));
          x = x.narrow(1, static_cast<int64_t>(rng() % (length - crop + 1)), crop);
        }
        auto ys = y_style.index_select(0, idx);
        auto yc = y_content.index_select(0, idx);

        style_opt.zero_grad();
        auto style_logits = impl->style->forward(x);
        auto style_loss = torch::nn::functional::cross_entropy(style_logits, ys);
        style_loss.backward();
        style_opt.step();

        content_opt.zero_grad();
        auto content_logits = impl->content->forward(x);
        auto content_loss = torch::nn::functional::cross_entropy(content_logits, yc);
        content_loss.backward();
        content_opt.step();

        dae_opt.zero_grad();
        auto clean = rotations.index_select(0, idx);
        auto denoised = impl->dae->forward(clean + kDaeNoise * torch::randn_like(clean));
        auto dae_loss = quat_angle_loss(denoised, clean.view(denoised.sizes()));
        dae_loss.backward();
        dae_opt.step();

        sums[0] += style_loss.item<double>();
        sums[1] += content_loss.item<double>();
        sums[2] += dae_loss.item<double>();
        correct[0] += style_logits.argmax(1).eq(ys).sum().item<int64_t>();
        correct[1] += content_logits.argmax(1).eq(yc).sum().item<int64_t>();
        ++batches;
      }
      ++epochs_done;
      for (int k = 0; k < 3; ++k) last_losses[k] = sums[k] / batches;
      for (int k = 0; k < 2; ++k) last_accuracy[k] = double(correct[k]) / num_windows;
      if (log) {
        char line[256];
        std::snprintf(line, sizeof line,
                      "judges epoch %d/%d: style CE %.4f (train acc %.3f), content CE %.4f "
                      "(train acc %.3f), DAE quat loss %.5f, %.0f s",
                      epoch + 1, options.epochs, last_losses[0], last_accuracy[0], last_losses[1],
                      last_accuracy[1], last_losses[2], seconds());
        log(line);
      }
      if (options.max_train_seconds > 0 && seconds() > options.max_train_seconds) break;
    }
    impl->eval();
  });
  if (!status) return Error{status.error()};
  char summary[512];
  std::snprintf(summary, sizeof summary,
                "trained on %zu clips (%lld windows of %d frames, stride %d), %d epochs in %.0f "
                "s; last epoch: style CE %.4f (augmented train acc %.3f), content CE %.4f (%.3f), "
                "DAE quat loss %.5f",
                clips.size(), static_cast<long long>(num_windows), options.window_frames,
                options.stride_frames, epochs_done, seconds(), last_losses[0], last_accuracy[0],
                last_losses[1], last_accuracy[1], last_losses[2]);
  impl->summary = summary;
  return std::unique_ptr<Judges>(new Judges(std::move(impl)));
}

Status Judges::save(const std::string& path) const {
  std::string bytes;
  Status status = guard_torch(path, [&] {
    torch::serialize::OutputArchive root;
    root.write("format", c10::IValue(std::string(kFormat)));
    root.write("styles", c10::IValue(join(impl_->styles)));
    root.write("contents", c10::IValue(join(impl_->contents)));
    root.write("num_joints", c10::IValue(static_cast<int64_t>(impl_->num_joints)));
    root.write("window_frames", c10::IValue(static_cast<int64_t>(impl_->window_frames)));
    root.write("summary", c10::IValue(impl_->summary));
    root.write("mean", impl_->mean);
    root.write("std", impl_->std);
    torch::serialize::OutputArchive style, content, dae;
    impl_->style->save(style);
    impl_->content->save(content);
    impl_->dae->save(dae);
    root.write("style", style);
    root.write("content", content);
    root.write("dae", dae);
    std::ostringstream out;
    root.save_to(out);
    bytes = out.str();
  });
  if (!status) return status;
  return write_file_atomically(path, bytes);
}

Result<std::unique_ptr<Judges>> Judges::load(const std::string& path) {
  auto impl = std::make_unique<Impl>();
  std::string problem;
  Status status = guard_torch(path, [&] {
    torch::serialize::InputArchive root;
    root.load_from(path);
    c10::IValue value;
    if (!root.try_read("format", value) || !value.isString() || value.toStringRef() != kFormat) {
      problem = path + ": not a judges file (expected format '" + kFormat + "')";
      return;
    }
    root.read("styles", value);
    impl->styles = split_lines(value.toStringRef());
    root.read("contents", value);
    impl->contents = split_lines(value.toStringRef());
    root.read("num_joints", value);
    impl->num_joints = static_cast<int>(value.toInt());
    root.read("window_frames", value);
    impl->window_frames = static_cast<int>(value.toInt());
    root.read("summary", value);
    impl->summary = value.toStringRef();
    TORCH_CHECK(impl->styles.size() >= 2 && impl->contents.size() >= 2 && impl->num_joints > 0 &&
                    impl->window_frames >= kMinWindowFrames,
                "inconsistent header");
    root.read("mean", impl->mean);
    root.read("std", impl->std);
    TORCH_CHECK(
        impl->mean.numel() == 7 * impl->num_joints && impl->std.numel() == 7 * impl->num_joints,
        "normalization statistics do not match ", impl->num_joints, " joints");
    impl->build();
    torch::serialize::InputArchive style, content, dae;
    root.read("style", style);
    root.read("content", content);
    root.read("dae", dae);
    impl->style->load(style);
    impl->content->load(content);
    impl->dae->load(dae);
    impl->eval();
  });
  if (!problem.empty()) return Error{problem};
  if (!status) return Error{status.error()};
  return std::unique_ptr<Judges>(new Judges(std::move(impl)));
}

Result<std::vector<int>> Judges::classify(JudgeKind kind, const ClipFeatures& features,
                                          const std::vector<int>& starts, int length) const {
  if (Status ok = impl_->check(features, starts, length); !ok) return Error{ok.error()};
  std::vector<int> out;
  Status status = guard_torch("judges", [&] {
    torch::NoGradGuard no_grad;
    auto x = Impl::windows(impl_->classifier_frames(features), starts, length);
    auto logits = kind == JudgeKind::kStyle ? impl_->style->forward(x) : impl_->content->forward(x);
    auto predicted = logits.argmax(1).to(torch::kInt).contiguous();
    out.assign(predicted.data_ptr<int>(), predicted.data_ptr<int>() + predicted.numel());
  });
  if (!status) return Error{status.error()};
  return out;
}

Result<FeatureRows> Judges::fmd_features(const ClipFeatures& features,
                                         const std::vector<int>& starts, int length) const {
  if (Status ok = impl_->check(features, starts, length); !ok) return Error{ok.error()};
  FeatureRows out;
  Status status = guard_torch("judges", [&] {
    torch::NoGradGuard no_grad;
    auto x = Impl::windows(impl_->rotation_frames(features), starts, length);
    auto f = impl_->dae->encode(x).mean(2).contiguous();  // [N, C]
    out.dim = static_cast<int>(f.size(1));
    out.rows.assign(f.data_ptr<float>(), f.data_ptr<float>() + f.numel());
  });
  if (!status) return Error{status.error()};
  return out;
}

}  // namespace styleerd
