#include "core/train/trainer.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include "core/io/atomic_file.h"
#include "core/model/model_file.h"
#include "core/model/networks.h"
#include "core/model/torch_util.h"
#include "core/train/content_classifier.h"
#include "core/train/discriminator.h"
#include "core/train/losses.h"
#include "core/train/trainer_parts.h"

namespace styleerd {

namespace {

namespace fs = std::filesystem;
using namespace train_parts;

// Per joint, the `quantile` of the real windows' root-relative joint accelerations (order 2,
// metres per frame^2) or jerks (order 3), over up to 4,000 windows spread evenly over the data
// set (deterministic).
torch::Tensor real_difference_limits(const Tensors& t, int order, double quantile) {
  torch::NoGradGuard no_grad;
  const int64_t windows = t.window_start.size(0);
  if (windows == 0 || t.T <= order) return torch::ones({t.J});
  const int64_t used = std::min<int64_t>(windows, 4000);
  const torch::Tensor pick =
      torch::linspace(0, static_cast<double>(windows - 1), used).round().to(torch::kInt64);
  const torch::Tensor starts = t.window_start.index_select(0, pick);
  const torch::Tensor rows =
      (starts.view({used, 1}) + torch::arange(t.T, torch::kInt64).view({1, t.T})).reshape({-1});
  const torch::Tensor positions =
      positions_part(t, t.raw.index_select(0, rows)).reshape({used, t.T, t.J, 3});
  return difference_limits(positions, order, quantile);
}

struct GeneratorPass {
  GeneratorOutput rec, transfer;
  torch::Tensor target;  // [B] int64
  torch::Tensor target_onehot;
  torch::Tensor rec_positions_norm, transfer_positions_norm;  // [B, T, 3J]
};

// Targets: neutral inputs get a random other style, styled inputs the neutral one.
torch::Tensor transfer_targets(const Tensors& t, const torch::Tensor& style) {
  const torch::Tensor r = torch::randint(0, t.nS - 1, style.sizes(), torch::kInt64);
  const torch::Tensor other = r + (r >= t.neutral).to(torch::kInt64);
  return torch::where(style == t.neutral, other, torch::full_like(style, t.neutral));
}

// For each window a uniformly drawn label in [0, n) other than its own (mismatched pairs).
torch::Tensor other_labels(const torch::Tensor& label, int n) {
  const torch::Tensor r = torch::randint(1, n, label.sizes(), torch::kInt64);
  return (label + r).remainder(n);
}

GeneratorPass run_generator(StyleErd& g, const Tensors& t, const Batch& b, bool routed,
                            bool with_transfer) {
  GeneratorPass pass;
  const int64_t batch = b.style.size(0);
  pass.target = with_transfer ? transfer_targets(t, b.style) : b.style;
  pass.target_onehot = torch::one_hot(pass.target, t.nS).to(torch::kFloat32);
  const torch::Tensor z = g->encoder(b.x_norm, b.style_onehot, b.content_onehot);
  const torch::Tensor r0 = g->neutral_branch(z, g->neutral_branch->initial_state(b.content)).output;
  torch::Tensor z_rec = r0, z_tr = r0;
  const GeneratorShape& shape = g->shape();
  for (int br = 0; br < shape.num_branches(); ++br) {
    const int s = shape.style_of_branch(br);
    RecurrentBranch branch = g->style_branch(br);
    const torch::Tensor uses_rec = b.style == s;
    const torch::Tensor uses_tr = pass.target == s;
    if (!routed) {
      // Baseline: the branch on the whole batch, weighted by the one-hot target weights.
      const torch::Tensor out =
          branch(z, branch->initial_state(torch::zeros({batch}, torch::kInt64))).output;
      z_rec = z_rec + out * uses_rec.to(torch::kFloat32).view({batch, 1, 1});
      if (with_transfer) z_tr = z_tr + out * uses_tr.to(torch::kFloat32).view({batch, 1, 1});
      continue;
    }
    const torch::Tensor members =
        (with_transfer ? (uses_rec | uses_tr) : uses_rec).nonzero().reshape({-1});
    const int64_t count = members.size(0);
    if (count == 0) continue;
    const torch::Tensor out = branch(z.index_select(0, members),
                                     branch->initial_state(torch::zeros({count}, torch::kInt64)))
                                  .output;
    const torch::Tensor rec_w =
        uses_rec.index_select(0, members).to(torch::kFloat32).view({count, 1, 1});
    z_rec = z_rec.index_add(0, members, out * rec_w);
    if (with_transfer) {
      const torch::Tensor tr_w =
          uses_tr.index_select(0, members).to(torch::kFloat32).view({count, 1, 1});
      z_tr = z_tr.index_add(0, members, out * tr_w);
    }
  }
  const int J = t.J;
  pass.rec = g->decode(z_rec, b.style_onehot);
  pass.rec_positions_norm =
      normalize_slice(t, pass.rec.positions_m.reshape({batch, t.T, 3 * J}), 4 * J, 7 * J);
  if (with_transfer) {
    pass.transfer = g->decode(z_tr, pass.target_onehot);
    pass.transfer_positions_norm =
        normalize_slice(t, pass.transfer.positions_m.reshape({batch, t.T, 3 * J}), 4 * J, 7 * J);
  }
  return pass;
}

// Mean L_rec over fixed windows, eval mode.
double evaluate_rec(StyleErd& g, const Tensors& t, const torch::Tensor& windows, int batch_size) {
  torch::NoGradGuard no_grad;
  g->eval();
  double total = 0.0;
  int64_t count = 0;
  for (int64_t i = 0; i < windows.size(0); i += batch_size) {
    const torch::Tensor idx =
        windows.slice(0, i, std::min<int64_t>(i + batch_size, windows.size(0)));
    const Batch b = make_batch(t, idx);
    const GeneratorPass pass = run_generator(g, t, b, true, false);
    total += reconstruction_loss(t, b, pass.rec, pass.rec_positions_norm).total.item<double>() *
             idx.size(0);
    count += idx.size(0);
  }
  g->train();
  return count > 0 ? total / count : 0.0;
}

const char* kCsvHeader =
    "stage,epoch,seconds,windows_per_second,rec,quat,pos,vel,adv,per,cri,gp,score_real,"
    "score_fake,cls_loss,cls_accuracy,score_mismatch,score_mismatch_content,content_ce,"
    "content_acc,content_pose_ce,content_pose_acc,style_ce,style_acc,accel,jerk\n";

std::string csv_row(const EpochLog& e) {
  char buf[512];
  std::snprintf(
      buf, sizeof(buf),
      "%s,%d,%.2f,%.1f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.5f,%.5f,%.6f,%.4f,%.5f,%.5f,%.6f,"
      "%.4f,%.6f,%.4f,%.6f,%.4f,%.6f,%.6f\n",
      e.stage.c_str(), e.epoch, e.seconds, e.windows_per_second, e.rec, e.quat, e.pos, e.vel, e.adv,
      e.per, e.cri, e.gp, e.score_real, e.score_fake, e.cls_loss, e.cls_accuracy, e.score_mismatch,
      e.score_mismatch_content, e.content_ce, e.content_acc, e.content_pose_ce, e.content_pose_acc,
      e.style_ce, e.style_acc, e.accel, e.jerk);
  return buf;
}

// A log written by an older trainer has fewer columns: rewrite it under the current header,
// its rows padded with zeros (the losses it did not have), so old and new rows line up.
Status upgrade_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Error{path + ": cannot read the loss log"};
  std::string header;
  std::getline(in, header);
  const std::string current(kCsvHeader, std::strlen(kCsvHeader) - 1);  // without '\n'
  if (header == current) return Status::Ok();
  if (current.rfind(header, 0) != 0) {
    return Error{path + ": the loss log's columns are not this trainer's (header '" + header +
                 "'); move it away or pick another --out"};
  }
  const auto count = [](const std::string& line) {
    return std::count(line.begin(), line.end(), ',');
  };
  const std::ptrdiff_t missing = count(current) - count(header);
  std::string padding;
  for (std::ptrdiff_t k = 0; k < missing; ++k) padding += ",0";
  std::string text = current + "\n";
  for (std::string line; std::getline(in, line);) {
    if (!line.empty()) text += line + padding + "\n";
  }
  in.close();
  return write_file_atomically(path, text);
}

Status append_csv(const std::string& path, const EpochLog& e) {
  const bool fresh = !fs::exists(path) || fs::file_size(path) == 0;
  std::ofstream out(path, std::ios::app);
  if (!out) return Error{path + ": cannot write the loss log"};
  if (fresh) out << kCsvHeader;
  out << csv_row(e);
  return out ? Status::Ok() : Status(Error{path + ": write failed"});
}

struct CheckpointState {
  int classifier_epochs_done = 0;
  int pose_classifier_epochs_done = 0;   // 0 in checkpoints written before it existed
  int style_classifier_epochs_done = 0;  // 0 in checkpoints written before D_S existed
  int generator_epochs_done = 0;
  // Batches of the next generator epoch already trained (a stop inside an epoch); 0 at an
  // epoch boundary.
  int generator_batches_done = 0;
};

Result<CheckpointState> read_state(const std::string& dir) {
  std::ifstream in(fs::path(dir) / "state.txt");
  if (!in) return Error{dir + ": not a checkpoint (no state.txt)"};
  CheckpointState s;
  std::string key;
  int value = 0;
  while (in >> key >> value) {
    if (key == "classifier_epochs") s.classifier_epochs_done = value;
    if (key == "pose_classifier_epochs") s.pose_classifier_epochs_done = value;
    if (key == "style_classifier_epochs") s.style_classifier_epochs_done = value;
    if (key == "generator_epochs") s.generator_epochs_done = value;
    if (key == "generator_batches") s.generator_batches_done = value;
  }
  if (s.classifier_epochs_done < 0 || s.pose_classifier_epochs_done < 0 ||
      s.style_classifier_epochs_done < 0 || s.generator_epochs_done < 0 ||
      s.generator_batches_done < 0) {
    return Error{dir + "/state.txt: negative epoch or batch counts"};
  }
  return s;
}

ModelFile model_metadata(const Dataset& data, const TrainOptions& options) {
  ModelFile file;
  file.styles = data.styles;
  file.contents = data.contents;
  file.neutral_style = data.neutral_style;
  file.skeleton = data.skeleton;
  file.layout = data.layout;
  file.fps = data.fps;
  file.normalizer = data.normalizer;
  file.network.learned_initial_states = options.learned_initial_states;
  return file;
}

// Seeds for each place in a run, so that where a run stops and resumes does not change what
// it draws. Stage 0 is the generator, 1-3 the classifiers, 9 the fixed evaluation windows;
// batch kPermutationDraw is the epoch's shuffle.
constexpr uint64_t kGeneratorStage = 0, kEvaluationStage = 9;
constexpr uint64_t kPermutationDraw = ~uint64_t{0};

// The checkpoint's own copy of the model file, which carries the normalization the run was
// started with (absent in checkpoints written before it existed).
constexpr const char* kCheckpointModel = "model.styleerd";

bool same_normalizer(const Normalizer& a, const Normalizer& b) {
  return a.mean == b.mean && a.std == b.std;
}

}  // namespace

Result<int> checkpoint_generator_epochs(const std::string& checkpoint_dir) {
  Result<CheckpointState> state = read_state(checkpoint_dir);
  if (!state) return Error{state.error()};
  return state->generator_epochs_done;
}

Result<TrainSummary> train_model(const TrainOptions& options, const Dataset* preloaded) {
  const Clock::time_point run_start = Clock::now();
  if (options.out_path.empty()) return Error{"train: no output model path"};
  if (options.batch_size < kMinBatchSize) {
    return Error{"train: the batch size must be at least " + std::to_string(kMinBatchSize)};
  }
  if (!(options.ema_decay >= 0.0 && options.ema_decay < 1.0)) {
    return Error{"train: the EMA decay must be in [0, 1)"};
  }
  auto weight_ok = [](double w) { return w >= 0.0 && w <= kMaxLossWeight; };
  if (!weight_ok(options.w_mismatch) || !weight_ok(options.w_mismatch_content)) {
    return Error{"train: the mismatched-pair weights must be in [0, 100]"};
  }
  if (!weight_ok(options.w_content) || !weight_ok(options.w_content_pose)) {
    return Error{"train: the content-classification weight must be in [0, 100]"};
  }
  if (!weight_ok(options.w_style)) {
    return Error{"train: the style-classification weight must be in [0, 100]"};
  }
  if (!weight_ok(options.w_accel)) {
    return Error{"train: the acceleration weight must be in [0, 100]"};
  }
  if (!(options.accel_quantile > 0.5 && options.accel_quantile <= 1.0)) {
    return Error{"train: the acceleration quantile must be in (0.5, 1]"};
  }
  if (!weight_ok(options.w_jerk)) {
    return Error{"train: the jerk weight must be in [0, 100]"};
  }
  if (!(options.jerk_quantile > 0.5 && options.jerk_quantile <= 1.0)) {
    return Error{"train: the jerk quantile must be in (0.5, 1]"};
  }
  if (options.stop_after_generator_batches < 0) {
    return Error{"train: stop_after_generator_batches must not be negative"};
  }
  if (options.epochs < 0 || options.classifier_epochs < 0) {
    return Error{"train: epochs must not be negative"};
  }
  set_torch_threads(options.num_threads);
  torch::manual_seed(options.seed);

  // A resumed run keeps the normalization it started with, even on other data.
  CheckpointState state;
  std::optional<ModelFile> resumed_model;
  if (!options.resume_dir.empty()) {
    Result<CheckpointState> s = read_state(options.resume_dir);
    if (!s) return Error{s.error()};
    state = *s;
    const fs::path model_path = fs::path(options.resume_dir) / kCheckpointModel;
    if (fs::exists(model_path)) {
      Result<ModelFile> m = read_model_file(model_path.string());
      if (!m) return Error{m.error()};
      resumed_model = std::move(m).value();
    }
  }
  Dataset loaded;
  if (preloaded == nullptr) {
    DatasetOptions dataset_options = options.dataset;
    if (resumed_model) dataset_options.fixed_normalizer = resumed_model->normalizer;
    Result<Dataset> data = load_dataset(options.data_dir, dataset_options);
    if (!data) return Error{data.error()};
    loaded = std::move(data).value();
    preloaded = &loaded;
  }
  const Dataset& data = *preloaded;
  if (resumed_model) {
    const std::string where = (fs::path(options.resume_dir) / kCheckpointModel).string();
    if (resumed_model->styles != data.styles || resumed_model->contents != data.contents) {
      return Error{where + ": the checkpoint's styles and contents are not the data's"};
    }
    if (!same_normalizer(resumed_model->normalizer, data.normalizer)) {
      return Error{where + ": the data was normalized otherwise than the checkpoint's run"};
    }
  }
  if (options.progress) {
    std::fprintf(
        stderr,
        "data: %zu clips, %d frames, %zu windows of %d, %zu styles, %zu contents (%.1f s)\n",
        data.clips.size(), data.num_frames(), data.windows.size(), data.window_frames,
        data.styles.size(), data.contents.size(), seconds_since(run_start));
  }
  const std::string csv_path =
      options.csv_path.empty() ? options.out_path + ".csv" : options.csv_path;
  const std::string ckpt_dir =
      options.checkpoint_dir.empty() ? options.out_path + ".ckpt" : options.checkpoint_dir;
  // An existing log is checked (and brought to the current columns) before any training.
  if (fs::exists(csv_path) && fs::file_size(csv_path) > 0) {
    if (Status upgraded = upgrade_csv(csv_path); !upgraded) return Error{upgraded.error()};
  }
  const bool use_adv = options.adversarial && !options.reconstruction_only;
  const bool use_per = options.perceptual && !options.reconstruction_only;
  const bool use_content = options.w_content > 0.0 && !options.reconstruction_only;
  const bool use_content_pose = options.w_content_pose > 0.0 && !options.reconstruction_only;
  const bool use_style = options.w_style > 0.0 && !options.reconstruction_only;
  const bool use_accel = options.w_accel > 0.0 && !options.reconstruction_only;
  const bool use_jerk = options.w_jerk > 0.0 && !options.reconstruction_only;

  TrainSummary summary;
  ModelFile metadata = model_metadata(data, options);
  metadata.notes = options.command_line;
  const Tensors t = make_tensors(data);
  // Each joint's acceleration and jerk limits for L_accel and L_jerk (logged even when off).
  const torch::Tensor accel_limits = real_difference_limits(t, 2, options.accel_quantile);
  const torch::Tensor jerk_limits = real_difference_limits(t, 3, options.jerk_quantile);

  StyleErd generator{nullptr};
  StyleErd generator_ema{nullptr};  // the weights' moving average, when options.ema_decay > 0
  const bool use_ema = options.ema_decay > 0.0;
  FTAttDiscriminator discriminator{nullptr};
  ContentClassifier classifier{nullptr};
  ContentClassifier pose_classifier{nullptr};   // without InstanceNorm (w_content_pose)
  ContentClassifier style_classifier{nullptr};  // D_S (w_style)
  std::unique_ptr<torch::optim::Adam> opt_g, opt_d, opt_c, opt_p, opt_s;

  Status built = guard_torch("train", [&] {
    generator = StyleErd(metadata);
    DiscriminatorOptions d_opts;
    d_opts.input_dim = 6 * t.J;
    d_opts.window_frames = t.T;
    d_opts.num_styles = t.nS;
    d_opts.num_contents = t.nC;
    d_opts.attention = options.attention;
    discriminator = FTAttDiscriminator(d_opts);
    ContentClassifierOptions c_opts;
    c_opts.input_dim = 10 * t.J;
    c_opts.num_contents = t.nC;
    classifier = ContentClassifier(c_opts);

    opt_g = std::make_unique<torch::optim::Adam>(generator->parameters(),
                                                 torch::optim::AdamOptions(options.lr_generator));
    opt_d = std::make_unique<torch::optim::Adam>(
        discriminator->parameters(), torch::optim::AdamOptions(options.lr_discriminator));
    opt_c = std::make_unique<torch::optim::Adam>(classifier->parameters(),
                                                 torch::optim::AdamOptions(options.lr_classifier));
  });
  if (!built) return Error{built.error()};
  // The pose-aware classifier exists only where it is used or was trained before (so runs
  // without it draw the same random numbers as before it existed).
  auto make_pose_classifier = [&] {
    return guard_torch("train", [&] {
      ContentClassifierOptions p_opts;
      p_opts.input_dim = 10 * t.J;
      p_opts.num_contents = t.nC;
      p_opts.instance_norm = false;
      pose_classifier = ContentClassifier(p_opts);
      opt_p = std::make_unique<torch::optim::Adam>(
          pose_classifier->parameters(), torch::optim::AdamOptions(options.lr_classifier));
    });
  };

  auto make_style_classifier = [&] {
    return guard_torch("train", [&] {
      ContentClassifierOptions s_opts;
      s_opts.input_dim = 10 * t.J;
      s_opts.num_contents = t.nS;  // one output per style
      s_opts.instance_norm = false;
      style_classifier = ContentClassifier(s_opts);
      opt_s = std::make_unique<torch::optim::Adam>(
          style_classifier->parameters(), torch::optim::AdamOptions(options.lr_classifier));
    });
  };

  if (!options.resume_dir.empty()) {
    if (state.pose_classifier_epochs_done > 0) {
      if (Status made = make_pose_classifier(); !made) return Error{made.error()};
    }
    if (state.style_classifier_epochs_done > 0) {
      if (Status made = make_style_classifier(); !made) return Error{made.error()};
    }
    const fs::path dir = options.resume_dir;
    Status resumed = guard_torch(options.resume_dir, [&] {
      torch::load(generator, (dir / "generator.pt").string());
      torch::load(discriminator, (dir / "discriminator.pt").string());
      torch::load(classifier, (dir / "classifier.pt").string());
      torch::load(*opt_g, (dir / "opt_generator.pt").string());
      torch::load(*opt_d, (dir / "opt_discriminator.pt").string());
      torch::load(*opt_c, (dir / "opt_classifier.pt").string());
      if (state.pose_classifier_epochs_done > 0) {
        torch::load(pose_classifier, (dir / "pose_classifier.pt").string());
        torch::load(*opt_p, (dir / "opt_pose_classifier.pt").string());
      }
      if (state.style_classifier_epochs_done > 0) {
        torch::load(style_classifier, (dir / "style_classifier.pt").string());
        torch::load(*opt_s, (dir / "opt_style_classifier.pt").string());
      }
    });
    if (!resumed) return Error{resumed.error()};
    if (use_ema && fs::is_regular_file(dir / "generator_ema.pt")) {
      Status ema_loaded = guard_torch(options.resume_dir, [&] {
        generator_ema = StyleErd(metadata);
        torch::load(generator_ema, (dir / "generator_ema.pt").string());
      });
      if (!ema_loaded) return Error{ema_loaded.error()};
    }
    // The learning rates of this run apply, not those saved with the optimizers.
    auto set_lr = [](torch::optim::Adam& opt, double lr) {
      for (auto& group : opt.param_groups()) {
        static_cast<torch::optim::AdamOptions&>(group.options()).lr(lr);
      }
    };
    set_lr(*opt_g, options.lr_generator);
    set_lr(*opt_d, options.lr_discriminator);
    set_lr(*opt_c, options.lr_classifier);
    if (opt_p) set_lr(*opt_p, options.lr_classifier);
    if (opt_s) set_lr(*opt_s, options.lr_classifier);
    if (options.progress) {
      std::fprintf(stderr, "resumed %s: classifier %d epochs, generator %d epochs and %d batches\n",
                   options.resume_dir.c_str(), state.classifier_epochs_done,
                   state.generator_epochs_done, state.generator_batches_done);
    }
  }

  if (use_content_pose && !pose_classifier) {
    if (Status made = make_pose_classifier(); !made) return Error{made.error()};
  }
  if (use_style && !style_classifier) {
    if (Status made = make_style_classifier(); !made) return Error{made.error()};
  }
  // The average starts from the current weights (a fresh run, or a checkpoint without one).
  if (use_ema && !generator_ema) {
    Status copied = guard_torch("train", [&] {
      generator_ema = StyleErd(metadata);
      torch::NoGradGuard no_grad;
      auto from = generator->parameters();
      auto to = generator_ema->parameters();
      for (size_t i = 0; i < to.size(); ++i) to[i].copy_(from[i]);
      auto from_b = generator->buffers();
      auto to_b = generator_ema->buffers();
      for (size_t i = 0; i < to_b.size(); ++i) to_b[i].copy_(from_b[i]);
    });
    if (!copied) return Error{copied.error()};
  }
  std::vector<torch::Tensor> ema_params, live_params;
  if (use_ema) {
    ema_params = generator_ema->parameters();
    live_params = generator->parameters();
    generator_ema->eval();
  }
  auto update_ema = [&] {
    torch::NoGradGuard no_grad;
    const double d = options.ema_decay;
    for (size_t i = 0; i < ema_params.size(); ++i) {
      ema_params[i].mul_(d).add_(live_params[i], 1.0 - d);
    }
  };

  auto save_all = [&]() -> Status {
    Status saved = save_model(metadata, use_ema ? generator_ema : generator, options.out_path);
    if (!saved) return saved;
    const fs::path tmp = ckpt_dir + ".tmp";
    std::error_code ec;
    fs::remove_all(tmp, ec);
    fs::create_directories(tmp, ec);
    if (ec) return Error{tmp.string() + ": " + ec.message()};
    Status kept = save_model(metadata, use_ema ? generator_ema : generator,
                             (tmp / kCheckpointModel).string());
    if (!kept) return kept;
    Status written = guard_torch(ckpt_dir, [&] {
      torch::save(generator, (tmp / "generator.pt").string());
      if (use_ema) torch::save(generator_ema, (tmp / "generator_ema.pt").string());
      torch::save(discriminator, (tmp / "discriminator.pt").string());
      torch::save(classifier, (tmp / "classifier.pt").string());
      torch::save(*opt_g, (tmp / "opt_generator.pt").string());
      torch::save(*opt_d, (tmp / "opt_discriminator.pt").string());
      torch::save(*opt_c, (tmp / "opt_classifier.pt").string());
      if (state.pose_classifier_epochs_done > 0) {
        torch::save(pose_classifier, (tmp / "pose_classifier.pt").string());
        torch::save(*opt_p, (tmp / "opt_pose_classifier.pt").string());
      }
      if (state.style_classifier_epochs_done > 0) {
        torch::save(style_classifier, (tmp / "style_classifier.pt").string());
        torch::save(*opt_s, (tmp / "opt_style_classifier.pt").string());
      }
      std::ofstream st(tmp / "state.txt");
      st << "classifier_epochs " << state.classifier_epochs_done << "\n"
         << "generator_epochs " << state.generator_epochs_done << "\n"
         << "generator_batches " << state.generator_batches_done << "\n";
      if (state.pose_classifier_epochs_done > 0) {
        st << "pose_classifier_epochs " << state.pose_classifier_epochs_done << "\n";
      }
      if (state.style_classifier_epochs_done > 0) {
        st << "style_classifier_epochs " << state.style_classifier_epochs_done << "\n";
      }
      if (!st) throw std::runtime_error("cannot write state.txt");
    });
    if (!written) return written;
    fs::remove_all(ckpt_dir, ec);
    fs::rename(tmp, ckpt_dir, ec);
    if (ec) return Error{ckpt_dir + ": " + ec.message()};
    return Status::Ok();
  };

  const int64_t num_windows = t.window_start.size(0);
  const int64_t batch_size = std::min<int64_t>(options.batch_size, num_windows);
  int64_t batches_per_epoch = num_windows / batch_size;
  if (options.max_batches_per_epoch > 0) {
    batches_per_epoch = std::min<int64_t>(batches_per_epoch, options.max_batches_per_epoch);
  }
  const double limit_s = options.time_limit_minutes > 0 ? options.time_limit_minutes * 60.0 : 1e30;
  auto out_of_time = [&](double margin_s) { return seconds_since(run_start) + margin_s > limit_s; };

  // Fixed windows for the before/after reconstruction measure.
  torch::manual_seed(stream_seed(options.seed, kEvaluationStage, 0, 0));
  const torch::Tensor eval_windows =
      torch::randperm(num_windows, torch::kInt64).slice(0, 0, std::min<int64_t>(512, num_windows));
  Progress progress(options.progress);

  Status trained = guard_torch("train", [&] {
    summary.initial_rec = evaluate_rec(generator, t, eval_windows, 256);
    // ---- Stage 1: the content classifiers.
    auto train_classifier = [&](ContentClassifier& net, torch::optim::Adam& opt, int& epochs_done,
                                const std::string& stage, uint64_t stage_id, bool by_style,
                                double& accuracy) {
      while (epochs_done < options.classifier_epochs && !out_of_time(0)) {
        const Clock::time_point epoch_start = Clock::now();
        torch::manual_seed(stream_seed(options.seed, stage_id, epochs_done + 1, kPermutationDraw));
        const torch::Tensor order = torch::randperm(num_windows, torch::kInt64);
        EpochLog e;
        e.stage = stage;
        e.epoch = epochs_done + 1;
        int64_t correct = 0, seen = 0;
        for (int64_t k = 0; k < batches_per_epoch; ++k) {
          const Batch b = make_batch(t, order.slice(0, k * batch_size, (k + 1) * batch_size));
          const torch::Tensor x = b.x_norm.slice(-1, 0, 10 * t.J);
          const ContentClassifierOutput out = net(x);
          const torch::Tensor& label = by_style ? b.style : b.content;
          const torch::Tensor loss = torch::cross_entropy_loss(out.logits, label);
          opt.zero_grad();
          loss.backward();
          opt.step();
          e.cls_loss += loss.item<double>() / batches_per_epoch;
          correct += out.logits.argmax(1).eq(label).sum().item<int64_t>();
          seen += label.size(0);
          progress.update(stage + " epoch " + std::to_string(e.epoch) + "/" +
                          std::to_string(options.classifier_epochs) + " batch " +
                          std::to_string(k + 1) + "/" + std::to_string(batches_per_epoch) +
                          " loss " + std::to_string(loss.item<double>()));
        }
        e.cls_accuracy = seen > 0 ? static_cast<double>(correct) / seen : 0.0;
        e.seconds = seconds_since(epoch_start);
        e.windows_per_second = seen / std::max(e.seconds, 1e-9);
        accuracy = e.cls_accuracy;
        ++epochs_done;
        summary.log.push_back(e);
        Status logged = append_csv(csv_path, e);
        if (!logged) throw std::runtime_error(logged.error());
        char line[200];
        std::snprintf(line, sizeof(line), "%s epoch %d: loss %.4f accuracy %.3f (%.0f win/s)",
                      stage.c_str(), e.epoch, e.cls_loss, e.cls_accuracy, e.windows_per_second);
        progress.update(line, true);
      }
    };
    if (use_per || use_content) {
      train_classifier(classifier, *opt_c, state.classifier_epochs_done, "classifier", 1, false,
                       summary.classifier_accuracy);
    }
    if (use_content_pose) {
      train_classifier(pose_classifier, *opt_p, state.pose_classifier_epochs_done,
                       "pose-classifier", 2, false, summary.pose_classifier_accuracy);
    }
    if (use_style) {
      train_classifier(style_classifier, *opt_s, state.style_classifier_epochs_done,
                       "style-classifier", 3, true, summary.style_classifier_accuracy);
    }
    // All are frozen from here on.
    classifier->eval();
    set_requires_grad(*classifier, false);
    for (ContentClassifier* frozen : {&pose_classifier, &style_classifier}) {
      if (*frozen) {
        (*frozen)->eval();
        set_requires_grad(**frozen, false);
      }
    }

    // ---- Stage 2: generator and discriminator.
    Clock::time_point last_checkpoint = Clock::now();
    double generator_seconds = 0.0;
    int64_t generator_windows = 0;
    double last_epoch_s = 0.0;
    int64_t batches_this_run = 0;
    auto stop_by_count = [&] {
      return options.stop_after_generator_batches > 0 &&
             batches_this_run >= options.stop_after_generator_batches;
    };
    while (state.generator_epochs_done < options.epochs && !out_of_time(last_epoch_s + 30.0) &&
           !stop_by_count()) {
      const Clock::time_point epoch_start = Clock::now();
      const uint64_t epoch_id = static_cast<uint64_t>(state.generator_epochs_done) + 1;
      torch::manual_seed(stream_seed(options.seed, kGeneratorStage, epoch_id, kPermutationDraw));
      const torch::Tensor order = torch::randperm(num_windows, torch::kInt64);
      EpochLog e;
      e.stage = "generator";
      e.epoch = state.generator_epochs_done + 1;
      int64_t done = 0;
      const int64_t first_batch =
          std::min<int64_t>(state.generator_batches_done, batches_per_epoch);
      int64_t k = first_batch;
      for (; k < batches_per_epoch; ++k) {
        if (out_of_time(30.0) || stop_by_count()) break;  // leave time to save
        torch::manual_seed(stream_seed(options.seed, kGeneratorStage, epoch_id, k));
        const Batch b = make_batch(t, order.slice(0, k * batch_size, (k + 1) * batch_size));
        const bool transfer = use_adv || use_per || use_content || use_content_pose || use_style ||
                              use_accel || use_jerk;
        const GeneratorPass pass = run_generator(generator, t, b, options.routed, transfer);
        const RecLoss rec = reconstruction_loss(t, b, pass.rec, pass.rec_positions_norm);
        torch::Tensor loss_g = rec.total;
        torch::Tensor fake;
        double adv_value = 0, per_value = 0;
        if (use_adv) {
          fake = torch::cat({pass.transfer_positions_norm, pass.transfer.velocities_norm}, -1);
          set_requires_grad(*discriminator, false);
          const torch::Tensor adv =
              lsgan_generator_loss(discriminator(fake, pass.target_onehot, b.content_onehot));
          set_requires_grad(*discriminator, true);
          loss_g = loss_g + options.w_adv * adv;
          adv_value = adv.item<double>();
        }
        // The transfer as the classifiers see it.
        const torch::Tensor judged_input =
            (use_per || use_content || use_content_pose || use_style)
                ? classifier_input(t, pass.transfer, pass.transfer_positions_norm)
                : torch::Tensor();
        double content_ce_value = 0, content_acc_value = 0;
        if (use_per || use_content) {
          const ContentClassifierOutput judged = classifier(judged_input);
          if (use_per) {
            std::vector<torch::Tensor> reference;
            {
              torch::NoGradGuard no_grad;
              reference = classifier(b.x_norm.slice(-1, 0, 10 * t.J)).features;
            }
            const torch::Tensor per = perceptual_loss(judged.features, reference);
            loss_g = loss_g + options.w_per * per;
            per_value = per.item<double>();
          }
          // Logged whenever D_C runs, so runs with and without the term can be compared.
          const torch::Tensor ce = torch::cross_entropy_loss(judged.logits, b.content);
          content_ce_value = ce.item<double>();
          content_acc_value =
              judged.logits.argmax(1).eq(b.content).to(torch::kFloat64).mean().item<double>();
          if (use_content) loss_g = loss_g + options.w_content * ce;
        }
        // A frozen classifier's cross-entropy of the transfer against `labels`, added with
        // `weight`; its value and the share read right are logged.
        auto classifier_term = [&](ContentClassifier& judge, const torch::Tensor& labels,
                                   double weight, double* ce_value, double* acc_value) {
          const torch::Tensor logits = judge(judged_input).logits;
          const torch::Tensor ce = torch::cross_entropy_loss(logits, labels);
          loss_g = loss_g + weight * ce;
          *ce_value = ce.item<double>();
          *acc_value = logits.argmax(1).eq(labels).to(torch::kFloat64).mean().item<double>();
        };
        double pose_ce_value = 0, pose_acc_value = 0;
        if (use_content_pose) {
          classifier_term(pose_classifier, b.content, options.w_content_pose, &pose_ce_value,
                          &pose_acc_value);
        }
        double style_ce_value = 0, style_acc_value = 0;
        if (use_style) {
          classifier_term(style_classifier, pass.target, options.w_style, &style_ce_value,
                          &style_acc_value);
        }
        double accel_value = 0, jerk_value = 0;
        if (transfer) {
          const torch::Tensor accel =
              difference_excess_loss(pass.transfer.positions_m, accel_limits, 2);
          if (use_accel) loss_g = loss_g + options.w_accel * accel;
          accel_value = accel.item<double>();
          const torch::Tensor jerk =
              difference_excess_loss(pass.transfer.positions_m, jerk_limits, 3);
          if (use_jerk) loss_g = loss_g + options.w_jerk * jerk;
          jerk_value = jerk.item<double>();
        }
        opt_g->zero_grad();
        loss_g.backward();
        opt_g->step();
        if (use_ema) update_ema();

        double cri_value = 0, gp_value = 0, real_value = 0, fake_value = 0, mismatch_value = 0,
               mismatch_content_value = 0;
        if (use_adv) {
          const torch::Tensor real =
              torch::cat({positions_part(t, b.x_norm), velocities_part(t, b.x_norm)}, -1)
                  .detach()
                  .requires_grad_(true);
          const torch::Tensor real_scores = discriminator(real, b.style_onehot, b.content_onehot);
          const torch::Tensor gp = r1_penalty(real_scores, real);
          const torch::Tensor fake_scores =
              discriminator(fake.detach(), pass.target_onehot, b.content_onehot);
          torch::Tensor cri = lsgan_critic_loss(real_scores, fake_scores);
          if (options.w_mismatch > 0) {
            const torch::Tensor wrong = other_labels(b.style, t.nS);
            const torch::Tensor mismatch_scores = discriminator(
                real.detach(), torch::one_hot(wrong, t.nS).to(torch::kFloat32), b.content_onehot);
            cri = cri + options.w_mismatch * lsgan_fake_loss(mismatch_scores);
            mismatch_value = mismatch_scores.mean().item<double>();
          }
          if (options.w_mismatch_content > 0 && t.nC > 1) {
            const torch::Tensor wrong = other_labels(b.content, t.nC);
            const torch::Tensor mismatch_scores = discriminator(
                real.detach(), b.style_onehot, torch::one_hot(wrong, t.nC).to(torch::kFloat32));
            cri = cri + options.w_mismatch_content * lsgan_fake_loss(mismatch_scores);
            mismatch_content_value = mismatch_scores.mean().item<double>();
          }
          const torch::Tensor loss_d = cri + options.w_gp * gp;
          opt_d->zero_grad();
          loss_d.backward();
          opt_d->step();
          cri_value = cri.item<double>();
          gp_value = gp.item<double>();
          real_value = real_scores.mean().item<double>();
          fake_value = fake_scores.mean().item<double>();
        }
        done += b.style.size(0);
        ++batches_this_run;
        const double n = static_cast<double>(k - first_batch + 1);
        auto running = [n](double& mean, double value) { mean += (value - mean) / n; };
        running(e.rec, rec.total.item<double>());
        running(e.quat, rec.quat.item<double>());
        running(e.pos, rec.pos.item<double>());
        running(e.vel, rec.vel.item<double>());
        running(e.adv, adv_value);
        running(e.per, per_value);
        running(e.cri, cri_value);
        running(e.gp, gp_value);
        running(e.score_real, real_value);
        running(e.score_fake, fake_value);
        running(e.score_mismatch, mismatch_value);
        running(e.score_mismatch_content, mismatch_content_value);
        running(e.content_ce, content_ce_value);
        running(e.content_acc, content_acc_value);
        running(e.content_pose_ce, pose_ce_value);
        running(e.content_pose_acc, pose_acc_value);
        running(e.style_ce, style_ce_value);
        running(e.style_acc, style_acc_value);
        running(e.accel, accel_value);
        running(e.jerk, jerk_value);

        const double elapsed = seconds_since(epoch_start);
        const double rate = done / std::max(elapsed, 1e-9);
        const double epoch_eta = (batches_per_epoch - k - 1) * batch_size / std::max(rate, 1e-9);
        const double run_eta = epoch_eta + (options.epochs - e.epoch) * batches_per_epoch *
                                               batch_size / std::max(rate, 1e-9);
        const double eta = std::min(run_eta, limit_s - seconds_since(run_start));
        char line[256];
        std::snprintf(line, sizeof(line),
                      "epoch %d/%d %3d%% %.0f win/s ETA %s | rec %.4f adv %.3f per %.4f cri %.3f "
                      "gp %.4f",
                      e.epoch, options.epochs, static_cast<int>(100 * (k + 1) / batches_per_epoch),
                      rate, format_duration(eta).c_str(), e.rec, e.adv, e.per, e.cri, e.gp);
        progress.update(line);
      }
      e.seconds = seconds_since(epoch_start);
      e.windows_per_second = done / std::max(e.seconds, 1e-9);
      last_epoch_s = e.seconds;
      generator_seconds += e.seconds;
      generator_windows += done;
      if (k < batches_per_epoch) {
        // Stopped inside the epoch: log it; the checkpoint records where, and a resumed run
        // trains the rest of this epoch.
        e.stage = "generator-partial";
        state.generator_batches_done = static_cast<int>(k);
      } else {
        ++state.generator_epochs_done;
        state.generator_batches_done = 0;
      }
      summary.log.push_back(e);
      Status logged = append_csv(csv_path, e);
      if (!logged) throw std::runtime_error(logged.error());
      char line[400];
      int n = std::snprintf(
          line, sizeof(line),
          "epoch %d done in %.1f s (%.0f win/s): rec %.4f (quat %.4f pos %.4f vel %.4f) "
          "adv %.3f per %.4f cri %.3f gp %.4f D(real) %.2f D(fake) %.2f",
          e.epoch, e.seconds, e.windows_per_second, e.rec, e.quat, e.pos, e.vel, e.adv, e.per,
          e.cri, e.gp, e.score_real, e.score_fake);
      if (options.w_mismatch > 0 && n > 0 && n < static_cast<int>(sizeof(line))) {
        n += std::snprintf(line + n, sizeof(line) - n, " D(mismatch) %.2f", e.score_mismatch);
      }
      if (options.w_mismatch_content > 0 && n > 0 && n < static_cast<int>(sizeof(line))) {
        n += std::snprintf(line + n, sizeof(line) - n, " D(mismatch content) %.2f",
                           e.score_mismatch_content);
      }
      if ((use_per || use_content) && n > 0 && n < static_cast<int>(sizeof(line))) {
        n += std::snprintf(line + n, sizeof(line) - n, " content CE %.3f (acc %.3f)", e.content_ce,
                           e.content_acc);
      }
      if (use_content_pose && n > 0 && n < static_cast<int>(sizeof(line))) {
        n += std::snprintf(line + n, sizeof(line) - n, " pose-content CE %.3f (acc %.3f)",
                           e.content_pose_ce, e.content_pose_acc);
      }
      if (use_style && n > 0 && n < static_cast<int>(sizeof(line))) {
        n += std::snprintf(line + n, sizeof(line) - n, " style CE %.3f (acc %.3f)", e.style_ce,
                           e.style_acc);
      }
      if (use_accel && n > 0 && n < static_cast<int>(sizeof(line))) {
        n += std::snprintf(line + n, sizeof(line) - n, " accel %.5f", e.accel);
      }
      if (use_jerk && n > 0 && n < static_cast<int>(sizeof(line))) {
        n += std::snprintf(line + n, sizeof(line) - n, " jerk %.5f", e.jerk);
      }
      progress.update(line, true);
      if (seconds_since(last_checkpoint) > options.checkpoint_minutes * 60.0) {
        Status saved = save_all();
        if (!saved) throw std::runtime_error(saved.error());
        last_checkpoint = Clock::now();
      }
    }
    summary.windows_per_second = generator_windows / std::max(generator_seconds, 1e-9);
    summary.generator_epochs = state.generator_epochs_done;
    summary.generator_batches = batches_this_run;
    summary.final_rec = evaluate_rec(use_ema ? generator_ema : generator, t, eval_windows, 256);
  });
  if (!trained) return Error{trained.error()};
  Status saved = save_all();
  if (!saved) return Error{saved.error()};
  summary.wall_seconds = seconds_since(run_start);
  return summary;
}

}  // namespace styleerd
