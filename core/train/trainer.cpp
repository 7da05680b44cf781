#include "core/train/trainer.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <vector>

#include "core/model/model_file.h"
#include "core/model/networks.h"
#include "core/model/torch_util.h"
#include "core/train/content_classifier.h"
#include "core/train/discriminator.h"
#include "core/train/losses.h"
#include "core/train/trainer_checkpoint.h"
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

// For each window a uniformly drawn label in [0, n) other than its own (mismatched pairs).
torch::Tensor other_labels(const torch::Tensor& label, int n) {
  const torch::Tensor r = torch::randint(1, n, label.sizes(), torch::kInt64);
  return (label + r).remainder(n);
}

GeneratorPass run_generator(StyleErd& g, const Tensors& t, const Batch& b, bool routed,
                            bool with_transfer, double styled_to_styled = 0.0) {
  GeneratorPass pass;
  const int64_t batch = b.style.size(0);
  pass.target = with_transfer ? transfer_targets(t, b.style, styled_to_styled) : b.style;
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

// " (N of them mirrored, M not; K at other speeds)" when the data holds such copies.
std::string copies_note(const Dataset& data) {
  const auto mirrored = std::count_if(data.clips.begin(), data.clips.end(),
                                      [](const DatasetClip& c) { return c.mirrored; });
  const auto sped = std::count_if(data.clips.begin(), data.clips.end(),
                                  [](const DatasetClip& c) { return c.speed != 1.0; });
  std::string note;
  if (mirrored > 0 || data.unmirrored > 0) {
    note = std::to_string(mirrored) + " of them mirrored, " + std::to_string(data.unmirrored) +
           " not mirrorable by their labels";
  }
  if (sped > 0) note += (note.empty() ? "" : "; ") + std::to_string(sped) + " at other speeds";
  return note.empty() ? note : " (" + note + ")";
}

bool same_normalizer(const Normalizer& a, const Normalizer& b) {
  return a.mean == b.mean && a.std == b.std;
}

// The checks of the options that train_model makes before any work.
Status check_options(const TrainOptions& options) {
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
  if (!(options.styled_to_styled >= 0.0 && options.styled_to_styled <= 1.0)) {
    return Error{"train: the style-to-style share must be in [0, 1]"};
  }
  if (options.stop_after_generator_batches < 0) {
    return Error{"train: stop_after_generator_batches must not be negative"};
  }
  if (options.epochs < 0 || options.classifier_epochs < 0) {
    return Error{"train: epochs must not be negative"};
  }
  return Status::Ok();
}

// The terms of the objective a run computes (the ablations and the optional weights).
struct Terms {
  explicit Terms(const TrainOptions& o)
      : adv(o.adversarial && !o.reconstruction_only),
        per(o.perceptual && !o.reconstruction_only),
        content(o.w_content > 0.0 && !o.reconstruction_only),
        content_pose(o.w_content_pose > 0.0 && !o.reconstruction_only),
        style(o.w_style > 0.0 && !o.reconstruction_only),
        accel(o.w_accel > 0.0 && !o.reconstruction_only),
        jerk(o.w_jerk > 0.0 && !o.reconstruction_only),
        ema(o.ema_decay > 0.0) {}
  bool adv, per, content, content_pose, style, accel, jerk;
  bool ema;  // the model file holds the generator's moving average
  // D_C is trained and run for the perceptual loss or the content term.
  bool content_classifier() const { return per || content; }
  // A classifier judges the transfer.
  bool judged() const { return per || content || content_pose || style; }
  // The transfer is generated for any term on it.
  bool transfer() const { return adv || judged() || accel || jerk; }
};

// What a run starts from: the checkpoint it resumes (its state and its copy of the model
// file), the data (normalized as the checkpoint's run was) and the files it writes.
struct RunStart {
  CheckpointState state;
  std::optional<ModelFile> resumed_model;
  std::optional<Dataset> loaded;   // when train_model was not handed the data
  const Dataset* given = nullptr;  // when it was
  std::string csv_path, ckpt_dir;
  const Dataset& data() const { return loaded ? *loaded : *given; }
};

// Reads the checkpoint to resume and the data, checks that they belong together and checks
// (and upgrades) an existing loss log: everything before any network exists.
Result<RunStart> prepare_run(const TrainOptions& options, const Dataset* given,
                             Clock::time_point run_start) {
  // A resumed run keeps the normalization it started with, even on other data.
  RunStart start;
  if (!options.resume_dir.empty()) {
    Result<CheckpointState> s = read_state(options.resume_dir);
    if (!s) return Error{s.error()};
    start.state = *s;
    const fs::path model_path = fs::path(options.resume_dir) / kCheckpointModel;
    if (fs::exists(model_path)) {
      Result<ModelFile> m = read_model_file(model_path.string());
      if (!m) return Error{m.error()};
      start.resumed_model = std::move(m).value();
    }
  }
  if (given == nullptr) {
    DatasetOptions dataset_options = options.dataset;
    if (start.resumed_model) dataset_options.fixed_normalizer = start.resumed_model->normalizer;
    Result<Dataset> data = load_dataset(options.data_dir, dataset_options);
    if (!data) return Error{data.error()};
    start.loaded = std::move(data).value();
  }
  start.given = given;
  const Dataset& data = start.data();
  if (start.resumed_model) {
    const std::string where = (fs::path(options.resume_dir) / kCheckpointModel).string();
    if (start.resumed_model->styles != data.styles ||
        start.resumed_model->contents != data.contents) {
      return Error{where + ": the checkpoint's styles and contents are not the data's"};
    }
    if (!same_normalizer(start.resumed_model->normalizer, data.normalizer)) {
      return Error{where + ": the data was normalized otherwise than the checkpoint's run"};
    }
  }
  if (options.progress) {
    std::fprintf(
        stderr,
        "data: %zu clips%s, %d frames, %zu windows of %d, %zu styles, %zu contents (%.1f s)\n",
        data.clips.size(), copies_note(data).c_str(), data.num_frames(), data.windows.size(),
        data.window_frames, data.styles.size(), data.contents.size(), seconds_since(run_start));
  }
  start.csv_path = options.csv_path.empty() ? options.out_path + ".csv" : options.csv_path;
  start.ckpt_dir =
      options.checkpoint_dir.empty() ? options.out_path + ".ckpt" : options.checkpoint_dir;
  // An existing log is checked (and brought to the current columns) before any training.
  if (fs::exists(start.csv_path) && fs::file_size(start.csv_path) > 0) {
    if (Status upgraded = upgrade_csv(start.csv_path); !upgraded) return Error{upgraded.error()};
  }
  return start;
}

// Builds what this run uses that is not there yet: the classifiers of its terms, and the
// average, which starts from the current weights (a fresh run, or a checkpoint without one).
Status complete_networks(Networks& n, const Terms& terms, const ModelFile& metadata,
                         const Tensors& t, const TrainOptions& options) {
  if (terms.content_pose && !n.pose_classifier) {
    Status made = build_plain_classifier(n.pose_classifier, n.opt_p, t, t.nC, options);
    if (!made) return made;
  }
  if (terms.style && !n.style_classifier) {
    Status made = build_plain_classifier(n.style_classifier, n.opt_s, t, t.nS, options);
    if (!made) return made;
  }
  if (terms.ema && !n.generator_ema) {
    return guard_torch("train", [&] {
      n.generator_ema = StyleErd(metadata);
      torch::NoGradGuard no_grad;
      auto from = n.generator->parameters();
      auto to = n.generator_ema->parameters();
      for (size_t i = 0; i < to.size(); ++i) to[i].copy_(from[i]);
      auto from_b = n.generator->buffers();
      auto to_b = n.generator_ema->buffers();
      for (size_t i = 0; i < to_b.size(); ++i) to_b[i].copy_(from_b[i]);
    });
  }
  return Status::Ok();
}

// The per-batch values of the generator stage, which its EpochLog averages over the epoch.
constexpr double EpochLog::*kGeneratorValues[] = {
    &EpochLog::rec,
    &EpochLog::quat,
    &EpochLog::pos,
    &EpochLog::vel,
    &EpochLog::adv,
    &EpochLog::per,
    &EpochLog::cri,
    &EpochLog::gp,
    &EpochLog::score_real,
    &EpochLog::score_fake,
    &EpochLog::score_mismatch,
    &EpochLog::score_mismatch_content,
    &EpochLog::content_ce,
    &EpochLog::content_acc,
    &EpochLog::content_pose_ce,
    &EpochLog::content_pose_acc,
    &EpochLog::style_ce,
    &EpochLog::style_acc,
    &EpochLog::accel,
    &EpochLog::jerk,
};

// A prepared run's two stages and what they share: the data as tensors, the networks, the
// batching, the time limit, the checkpoint state, the log and the summary.
class TrainingRun {
 public:
  TrainingRun(const TrainOptions& options, RunStart start, Clock::time_point run_start)
      : options_(options),
        terms_(options),
        start_(std::move(start)),
        state_(start_.state),
        run_start_(run_start),
        metadata_(model_metadata(start_.data(), options)),
        t_(make_tensors(start_.data())),
        // Each joint's acceleration and jerk limits for L_accel and L_jerk (logged even when
        // off).
        accel_limits_(real_difference_limits(t_, 2, options.accel_quantile)),
        jerk_limits_(real_difference_limits(t_, 3, options.jerk_quantile)),
        num_windows_(t_.window_start.size(0)),
        batch_size_(std::min<int64_t>(options.batch_size, num_windows_)),
        batches_per_epoch_(num_windows_ / batch_size_),
        limit_s_(options.time_limit_minutes > 0 ? options.time_limit_minutes * 60.0 : 1e30),
        progress_(options.progress) {
    metadata_.notes = options.command_line;
    if (options.max_batches_per_epoch > 0) {
      batches_per_epoch_ = std::min<int64_t>(batches_per_epoch_, options.max_batches_per_epoch);
    }
  }

  // The networks and optimizers: new, then the checkpoint's over them when resuming, then
  // those this run adds.
  Status build_networks();
  // Fixed windows for the before/after reconstruction measure, and L_rec on them before.
  void measure_before();
  // Stage 1: the content classifiers (and D_S) are trained on real windows, then frozen.
  void train_classifiers();
  // Stage 2: generator and discriminator, epoch after epoch, with checkpoints.
  void train_generator();
  // L_rec on the same windows after (the average's, when there is one).
  void measure_after();
  Status save() { return save_run(nets_, state_, metadata_, start_.ckpt_dir, options_); }
  TrainSummary summary() {
    summary_.wall_seconds = seconds_since(run_start_);
    return summary_;
  }

 private:
  // One classifier's epochs up to options.classifier_epochs, on the windows' styles (by_style)
  // or contents; `stage` names it in the log, stage_id in its seeds.
  void train_classifier(ContentClassifier& net, torch::optim::Adam& opt, int& epochs_done,
                        const std::string& stage, uint64_t stage_id, bool by_style,
                        double& accuracy);
  // One generator epoch from where the checkpoint state says it is, up to its end or a stop.
  EpochLog generator_epoch();
  // One stage-2 step on a batch: the generator's losses and step (and the average's), then
  // the critic's. Returns the step's values in the fields of kGeneratorValues.
  EpochLog generator_step(const Batch& b);
  // The transfer as the classifiers judge it: the perceptual loss, the content, pose-content
  // and style terms, each added to loss_g when on.
  void add_classifier_terms(const Batch& b, const GeneratorPass& pass, torch::Tensor& loss_g,
                            EpochLog& v);
  // A frozen classifier's cross-entropy of the judged transfer against `labels`, added with
  // `weight`; its value and the share read right are returned in ce_value and acc_value.
  void add_classifier_term(ContentClassifier& judge, const torch::Tensor& judged_input,
                           const torch::Tensor& labels, double weight, torch::Tensor& loss_g,
                           double& ce_value, double& acc_value);
  // The critic's step on the batch's real windows and the transfer (`fake`, as the critic
  // sees it), with the mismatched pairs when on.
  void critic_step(const Batch& b, const GeneratorPass& pass, const torch::Tensor& fake,
                   EpochLog& v);
  void update_ema();
  // Appends a finished (or stopped) generator epoch to the log and the CSV, and prints it.
  void log_generator_epoch(const EpochLog& e);

  bool out_of_time(double margin_s) const {
    return seconds_since(run_start_) + margin_s > limit_s_;
  }
  bool stop_by_count() const {
    return options_.stop_after_generator_batches > 0 &&
           batches_this_run_ >= options_.stop_after_generator_batches;
  }
  torch::Tensor window_order(uint64_t stage, uint64_t epoch) const {
    torch::manual_seed(stream_seed(options_.seed, stage, epoch, kPermutationDraw));
    return stage == kGeneratorStage ? epoch_window_order(t_, options_.balance_styles)
                                    : torch::randperm(num_windows_, torch::kInt64);
  }
  Batch batch(const torch::Tensor& order, int64_t k) const {
    return make_batch(t_, order.slice(0, k * batch_size_, (k + 1) * batch_size_));
  }

  const TrainOptions& options_;
  const Terms terms_;
  RunStart start_;
  CheckpointState& state_;
  const Clock::time_point run_start_;
  ModelFile metadata_;
  const Tensors t_;
  const torch::Tensor accel_limits_, jerk_limits_;
  const int64_t num_windows_, batch_size_;
  int64_t batches_per_epoch_;
  const double limit_s_;
  Networks nets_;
  std::vector<torch::Tensor> ema_params_, live_params_;
  torch::Tensor eval_windows_;
  Progress progress_;
  TrainSummary summary_;
  // Stage 2's counts in this run.
  double generator_seconds_ = 0.0;
  int64_t generator_windows_ = 0;
  double last_epoch_s_ = 0.0;
  int64_t batches_this_run_ = 0;
};

Status TrainingRun::build_networks() {
  if (Status built = build_fresh_networks(nets_, metadata_, t_, options_); !built) return built;
  if (!options_.resume_dir.empty()) {
    Status restored = restore_networks(nets_, state_, metadata_, t_, options_);
    if (!restored) return restored;
  }
  Status completed = complete_networks(nets_, terms_, metadata_, t_, options_);
  if (!completed) return completed;
  if (terms_.ema) {
    ema_params_ = nets_.generator_ema->parameters();
    live_params_ = nets_.generator->parameters();
    nets_.generator_ema->eval();
  }
  return Status::Ok();
}

void TrainingRun::measure_before() {
  torch::manual_seed(stream_seed(options_.seed, kEvaluationStage, 0, 0));
  eval_windows_ = torch::randperm(num_windows_, torch::kInt64)
                      .slice(0, 0, std::min<int64_t>(512, num_windows_));
  summary_.initial_rec = evaluate_rec(nets_.generator, t_, eval_windows_, 256);
}

void TrainingRun::measure_after() {
  summary_.final_rec =
      evaluate_rec(terms_.ema ? nets_.generator_ema : nets_.generator, t_, eval_windows_, 256);
}

void TrainingRun::train_classifiers() {
  if (terms_.content_classifier()) {
    train_classifier(nets_.classifier, *nets_.opt_c, state_.classifier_epochs_done, "classifier", 1,
                     false, summary_.classifier_accuracy);
  }
  if (terms_.content_pose) {
    train_classifier(nets_.pose_classifier, *nets_.opt_p, state_.pose_classifier_epochs_done,
                     "pose-classifier", 2, false, summary_.pose_classifier_accuracy);
  }
  if (terms_.style) {
    train_classifier(nets_.style_classifier, *nets_.opt_s, state_.style_classifier_epochs_done,
                     "style-classifier", 3, true, summary_.style_classifier_accuracy);
  }
  // All are frozen from here on.
  for (ContentClassifier* frozen :
       {&nets_.classifier, &nets_.pose_classifier, &nets_.style_classifier}) {
    if (*frozen) {
      (*frozen)->eval();
      set_requires_grad(**frozen, false);
    }
  }
}

void TrainingRun::train_classifier(ContentClassifier& net, torch::optim::Adam& opt,
                                   int& epochs_done, const std::string& stage, uint64_t stage_id,
                                   bool by_style, double& accuracy) {
  while (epochs_done < options_.classifier_epochs && !out_of_time(0)) {
    const Clock::time_point epoch_start = Clock::now();
    const torch::Tensor order = window_order(stage_id, epochs_done + 1);
    EpochLog e;
    e.stage = stage;
    e.epoch = epochs_done + 1;
    int64_t correct = 0, seen = 0;
    for (int64_t k = 0; k < batches_per_epoch_; ++k) {
      const Batch b = batch(order, k);
      const torch::Tensor x = b.x_norm.slice(-1, 0, 10 * t_.J);
      const ContentClassifierOutput out = net(x);
      const torch::Tensor& label = by_style ? b.style : b.content;
      const torch::Tensor loss = torch::cross_entropy_loss(out.logits, label);
      opt.zero_grad();
      loss.backward();
      opt.step();
      e.cls_loss += loss.item<double>() / batches_per_epoch_;
      correct += out.logits.argmax(1).eq(label).sum().item<int64_t>();
      seen += label.size(0);
      progress_.update(stage + " epoch " + std::to_string(e.epoch) + "/" +
                       std::to_string(options_.classifier_epochs) + " batch " +
                       std::to_string(k + 1) + "/" + std::to_string(batches_per_epoch_) + " loss " +
                       std::to_string(loss.item<double>()));
    }
    e.cls_accuracy = seen > 0 ? static_cast<double>(correct) / seen : 0.0;
    e.seconds = seconds_since(epoch_start);
    e.windows_per_second = seen / std::max(e.seconds, 1e-9);
    accuracy = e.cls_accuracy;
    ++epochs_done;
    summary_.log.push_back(e);
    Status logged = append_csv(start_.csv_path, e);
    if (!logged) throw std::runtime_error(logged.error());
    char line[200];
    std::snprintf(line, sizeof(line), "%s epoch %d: loss %.4f accuracy %.3f (%.0f win/s)",
                  stage.c_str(), e.epoch, e.cls_loss, e.cls_accuracy, e.windows_per_second);
    progress_.update(line, true);
  }
}

void TrainingRun::train_generator() {
  Clock::time_point last_checkpoint = Clock::now();
  while (state_.generator_epochs_done < options_.epochs && !out_of_time(last_epoch_s_ + 30.0) &&
         !stop_by_count()) {
    log_generator_epoch(generator_epoch());
    if (seconds_since(last_checkpoint) > options_.checkpoint_minutes * 60.0) {
      Status saved = save();
      if (!saved) throw std::runtime_error(saved.error());
      last_checkpoint = Clock::now();
    }
  }
  summary_.windows_per_second = generator_windows_ / std::max(generator_seconds_, 1e-9);
  summary_.generator_epochs = state_.generator_epochs_done;
  summary_.generator_batches = batches_this_run_;
}

EpochLog TrainingRun::generator_epoch() {
  const Clock::time_point epoch_start = Clock::now();
  const uint64_t epoch_id = static_cast<uint64_t>(state_.generator_epochs_done) + 1;
  const torch::Tensor order = window_order(kGeneratorStage, epoch_id);
  EpochLog e;
  e.stage = "generator";
  e.epoch = state_.generator_epochs_done + 1;
  int64_t done = 0;
  const int64_t first_batch = std::min<int64_t>(state_.generator_batches_done, batches_per_epoch_);
  int64_t k = first_batch;
  for (; k < batches_per_epoch_; ++k) {
    if (out_of_time(30.0) || stop_by_count()) break;  // leave time to save
    torch::manual_seed(stream_seed(options_.seed, kGeneratorStage, epoch_id, k));
    const Batch b = batch(order, k);
    const EpochLog step = generator_step(b);
    done += b.style.size(0);
    ++batches_this_run_;
    const double n = static_cast<double>(k - first_batch + 1);
    for (double EpochLog::*value : kGeneratorValues) e.*value += (step.*value - e.*value) / n;

    const double elapsed = seconds_since(epoch_start);
    const double rate = done / std::max(elapsed, 1e-9);
    const double epoch_eta = (batches_per_epoch_ - k - 1) * batch_size_ / std::max(rate, 1e-9);
    const double run_eta = epoch_eta + (options_.epochs - e.epoch) * batches_per_epoch_ *
                                           batch_size_ / std::max(rate, 1e-9);
    const double eta = std::min(run_eta, limit_s_ - seconds_since(run_start_));
    char line[256];
    std::snprintf(line, sizeof(line),
                  "epoch %d/%d %3d%% %.0f win/s ETA %s | rec %.4f adv %.3f per %.4f cri %.3f "
                  "gp %.4f",
                  e.epoch, options_.epochs, static_cast<int>(100 * (k + 1) / batches_per_epoch_),
                  rate, format_duration(eta).c_str(), e.rec, e.adv, e.per, e.cri, e.gp);
    progress_.update(line);
  }
  e.seconds = seconds_since(epoch_start);
  e.windows_per_second = done / std::max(e.seconds, 1e-9);
  last_epoch_s_ = e.seconds;
  generator_seconds_ += e.seconds;
  generator_windows_ += done;
  if (k < batches_per_epoch_) {
    // Stopped inside the epoch: log it; the checkpoint records where, and a resumed run
    // trains the rest of this epoch.
    e.stage = "generator-partial";
    state_.generator_batches_done = static_cast<int>(k);
  } else {
    ++state_.generator_epochs_done;
    state_.generator_batches_done = 0;
  }
  return e;
}

EpochLog TrainingRun::generator_step(const Batch& b) {
  EpochLog v;
  const GeneratorPass pass = run_generator(nets_.generator, t_, b, options_.routed,
                                           terms_.transfer(), options_.styled_to_styled);
  const RecLoss rec = reconstruction_loss(t_, b, pass.rec, pass.rec_positions_norm);
  torch::Tensor loss_g = rec.total;
  torch::Tensor fake;  // the transfer as the critic sees it
  if (terms_.adv) {
    fake = torch::cat({pass.transfer_positions_norm, pass.transfer.velocities_norm}, -1);
    set_requires_grad(*nets_.discriminator, false);
    const torch::Tensor adv =
        lsgan_generator_loss(nets_.discriminator(fake, pass.target_onehot, b.content_onehot));
    set_requires_grad(*nets_.discriminator, true);
    loss_g = loss_g + options_.w_adv * adv;
    v.adv = adv.item<double>();
  }
  add_classifier_terms(b, pass, loss_g, v);
  if (terms_.transfer()) {
    const torch::Tensor accel = difference_excess_loss(pass.transfer.positions_m, accel_limits_, 2);
    if (terms_.accel) loss_g = loss_g + options_.w_accel * accel;
    v.accel = accel.item<double>();
    const torch::Tensor jerk = difference_excess_loss(pass.transfer.positions_m, jerk_limits_, 3);
    if (terms_.jerk) loss_g = loss_g + options_.w_jerk * jerk;
    v.jerk = jerk.item<double>();
  }
  nets_.opt_g->zero_grad();
  loss_g.backward();
  nets_.opt_g->step();
  if (terms_.ema) update_ema();
  if (terms_.adv) critic_step(b, pass, fake, v);
  v.rec = rec.total.item<double>();
  v.quat = rec.quat.item<double>();
  v.pos = rec.pos.item<double>();
  v.vel = rec.vel.item<double>();
  return v;
}

void TrainingRun::add_classifier_terms(const Batch& b, const GeneratorPass& pass,
                                       torch::Tensor& loss_g, EpochLog& v) {
  if (!terms_.judged()) return;
  const torch::Tensor judged_input =
      classifier_input(t_, pass.transfer, pass.transfer_positions_norm);
  if (terms_.content_classifier()) {
    const ContentClassifierOutput judged = nets_.classifier(judged_input);
    if (terms_.per) {
      std::vector<torch::Tensor> reference;
      {
        torch::NoGradGuard no_grad;
        reference = nets_.classifier(b.x_norm.slice(-1, 0, 10 * t_.J)).features;
      }
      const torch::Tensor per = perceptual_loss(judged.features, reference);
      loss_g = loss_g + options_.w_per * per;
      v.per = per.item<double>();
    }
    // Logged whenever D_C runs, so runs with and without the term can be compared.
    const torch::Tensor ce = torch::cross_entropy_loss(judged.logits, b.content);
    v.content_ce = ce.item<double>();
    v.content_acc = judged.logits.argmax(1).eq(b.content).to(torch::kFloat64).mean().item<double>();
    if (terms_.content) loss_g = loss_g + options_.w_content * ce;
  }
  if (terms_.content_pose) {
    add_classifier_term(nets_.pose_classifier, judged_input, b.content, options_.w_content_pose,
                        loss_g, v.content_pose_ce, v.content_pose_acc);
  }
  if (terms_.style) {
    add_classifier_term(nets_.style_classifier, judged_input, pass.target, options_.w_style, loss_g,
                        v.style_ce, v.style_acc);
  }
}

void TrainingRun::add_classifier_term(ContentClassifier& judge, const torch::Tensor& judged_input,
                                      const torch::Tensor& labels, double weight,
                                      torch::Tensor& loss_g, double& ce_value, double& acc_value) {
  const torch::Tensor logits = judge(judged_input).logits;
  const torch::Tensor ce = torch::cross_entropy_loss(logits, labels);
  loss_g = loss_g + weight * ce;
  ce_value = ce.item<double>();
  acc_value = logits.argmax(1).eq(labels).to(torch::kFloat64).mean().item<double>();
}

void TrainingRun::critic_step(const Batch& b, const GeneratorPass& pass, const torch::Tensor& fake,
                              EpochLog& v) {
  FTAttDiscriminator& critic = nets_.discriminator;
  const torch::Tensor real =
      torch::cat({positions_part(t_, b.x_norm), velocities_part(t_, b.x_norm)}, -1)
          .detach()
          .requires_grad_(true);
  const torch::Tensor real_scores = critic(real, b.style_onehot, b.content_onehot);
  const torch::Tensor gp = r1_penalty(real_scores, real);
  const torch::Tensor fake_scores = critic(fake.detach(), pass.target_onehot, b.content_onehot);
  torch::Tensor cri = lsgan_critic_loss(real_scores, fake_scores);
  if (options_.w_mismatch > 0) {
    const torch::Tensor wrong = other_labels(b.style, t_.nS);
    const torch::Tensor mismatch_scores =
        critic(real.detach(), torch::one_hot(wrong, t_.nS).to(torch::kFloat32), b.content_onehot);
    cri = cri + options_.w_mismatch * lsgan_fake_loss(mismatch_scores);
    v.score_mismatch = mismatch_scores.mean().item<double>();
  }
  if (options_.w_mismatch_content > 0 && t_.nC > 1) {
    const torch::Tensor wrong = other_labels(b.content, t_.nC);
    const torch::Tensor mismatch_scores =
        critic(real.detach(), b.style_onehot, torch::one_hot(wrong, t_.nC).to(torch::kFloat32));
    cri = cri + options_.w_mismatch_content * lsgan_fake_loss(mismatch_scores);
    v.score_mismatch_content = mismatch_scores.mean().item<double>();
  }
  const torch::Tensor loss_d = cri + options_.w_gp * gp;
  nets_.opt_d->zero_grad();
  loss_d.backward();
  nets_.opt_d->step();
  v.cri = cri.item<double>();
  v.gp = gp.item<double>();
  v.score_real = real_scores.mean().item<double>();
  v.score_fake = fake_scores.mean().item<double>();
}

void TrainingRun::update_ema() {
  torch::NoGradGuard no_grad;
  const double d = options_.ema_decay;
  for (size_t i = 0; i < ema_params_.size(); ++i) {
    ema_params_[i].mul_(d).add_(live_params_[i], 1.0 - d);
  }
}

void TrainingRun::log_generator_epoch(const EpochLog& e) {
  summary_.log.push_back(e);
  Status logged = append_csv(start_.csv_path, e);
  if (!logged) throw std::runtime_error(logged.error());
  char line[400];
  int n = std::snprintf(line, sizeof(line),
                        "epoch %d done in %.1f s (%.0f win/s): rec %.4f (quat %.4f pos %.4f vel "
                        "%.4f) adv %.3f per %.4f cri %.3f gp %.4f D(real) %.2f D(fake) %.2f",
                        e.epoch, e.seconds, e.windows_per_second, e.rec, e.quat, e.pos, e.vel,
                        e.adv, e.per, e.cri, e.gp, e.score_real, e.score_fake);
  auto append = [&](bool shown, const char* format, double a, double b) {
    if (shown && n > 0 && n < static_cast<int>(sizeof(line))) {
      n += std::snprintf(line + n, sizeof(line) - n, format, a, b);
    }
  };
  append(options_.w_mismatch > 0, " D(mismatch) %.2f", e.score_mismatch, 0.0);
  append(options_.w_mismatch_content > 0, " D(mismatch content) %.2f", e.score_mismatch_content,
         0.0);
  append(terms_.content_classifier(), " content CE %.3f (acc %.3f)", e.content_ce, e.content_acc);
  append(terms_.content_pose, " pose-content CE %.3f (acc %.3f)", e.content_pose_ce,
         e.content_pose_acc);
  append(terms_.style, " style CE %.3f (acc %.3f)", e.style_ce, e.style_acc);
  append(terms_.accel, " accel %.5f", e.accel, 0.0);
  append(terms_.jerk, " jerk %.5f", e.jerk, 0.0);
  progress_.update(line, true);
}

}  // namespace

Result<int> checkpoint_generator_epochs(const std::string& checkpoint_dir) {
  Result<CheckpointState> state = read_state(checkpoint_dir);
  if (!state) return Error{state.error()};
  return state->generator_epochs_done;
}

Result<TrainSummary> train_model(const TrainOptions& options, const Dataset* preloaded) {
  const Clock::time_point run_start = Clock::now();
  if (Status valid = check_options(options); !valid) return Error{valid.error()};
  set_torch_threads(options.num_threads);
  torch::manual_seed(options.seed);  // the networks' initial weights
  Result<RunStart> start = prepare_run(options, preloaded, run_start);
  if (!start) return Error{start.error()};
  TrainingRun run(options, std::move(start).value(), run_start);
  if (Status built = run.build_networks(); !built) return Error{built.error()};
  Status trained = guard_torch("train", [&] {
    run.measure_before();
    run.train_classifiers();
    run.train_generator();
    run.measure_after();
  });
  if (!trained) return Error{trained.error()};
  if (Status saved = run.save(); !saved) return Error{saved.error()};
  return run.summary();
}

}  // namespace styleerd
