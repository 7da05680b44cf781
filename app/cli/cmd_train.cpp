// styleerd train: trains a Style-ERD model on a folder of BVH files (core/train/trainer.h).
#include <cstdio>
#include <set>
#include <string>
#include <vector>

#include "app/cli/cli_args.h"
#include "app/cli/commands.h"
#include "app/cli/train_config.h"
#include "core/io/atomic_file.h"
#include "core/train/trainer.h"

namespace styleerd::cli {

namespace {

constexpr const char* kHelp =
    "usage: styleerd train --data DIR --out MODEL [options]\n"
    "\n"
    "Trains the Style-ERD generator with the paper's objective: the content classifier first,\n"
    "then generator and FT-Att discriminator (reconstruction, LSGAN, R1, perceptual loss).\n"
    "Writes MODEL (at every checkpoint and at the end), MODEL.csv (every loss per epoch) and\n"
    "MODEL.ckpt/ (models and optimizers, for --resume).\n"
    "\n"
    "  --config FILE           a training recipe in JSON (every flag below, by name without\n"
    "                          the dashes, and optional \"stages\" that train to an epoch\n"
    "                          each with flags of their own; see assets/models/*.train.json);\n"
    "                          flags given here override the file's. With --resume, stages\n"
    "                          the checkpoint has finished are skipped\n"
    "  --data DIR              folder of BVH files, labelled by file name or labels.csv\n"
    "  --out MODEL             the model file to write\n"
    "  --epochs N              generator epochs in total (default 100)\n"
    "  --time-limit-min M      stop and save before M minutes have passed (default: none)\n"
    "  --batch B               windows per batch (default 64)\n"
    "  --seed S                random seed (default 1)\n"
    "  --resume CKPT           continue from a checkpoint folder (MODEL.ckpt)\n"
    "  --classifier-epochs N   content classifier epochs before the generator (default 40);\n"
    "                          with --resume, a larger N trains the checkpoint's classifier\n"
    "                          on to N epochs before the generator continues\n"
    "  --stride N              frames between window starts (default 8; windows are 24)\n"
    "  --neutral STYLE         the neutral style (default normal)\n"
    "  --threads N             LibTorch threads (default 2)\n"
    "  --checkpoint-min M      minutes between checkpoints (default 5)\n"
    "  --max-batches N         at most N batches per epoch (for quick runs)\n"
    "  --stop-after-batches N  stop and save after N generator batches, as a time limit\n"
    "                          would (mid-epoch too): --resume continues exactly there\n"
    "  --lr-g R, --lr-d R      Adam learning rates of generator and discriminator\n"
    "                          (default 1e-4 and 5e-5, the paper's)\n"
    "  --w-adv W, --w-per W    weights of the adversarial and perceptual losses\n"
    "                          (default 1 and 0.1, the paper's)\n"
    "  --ema D                 write the moving average of the generator's weights (decay D\n"
    "                          per step, e.g. 0.999; default 0: the weights themselves)\n"
    "  --w-mismatch W          weight of mismatched pairs in the critic: real windows scored\n"
    "                          under a style they do not have count as fakes, so the critic\n"
    "                          must tell styles apart (default 0, the paper's objective)\n"
    "  --w-mismatch-content W  the same for contents: the critic checks that the transfer\n"
    "                          keeps the input's content (default 0)\n"
    "  --w-content W           weight of the content classifier's cross-entropy on the\n"
    "                          transfer: it must still read as the input's content\n"
    "                          (default 0, the paper's objective)\n"
    "  --w-content-pose W      the same from a second content classifier without\n"
    "                          InstanceNorm, trained beside the first: it also sees held\n"
    "                          poses and how wide a motion is (a raise vs a wave; default 0)\n"
    "  --w-style W             weight of a style classifier's cross-entropy on the transfer:\n"
    "                          it must read as the target style (the classifier, without\n"
    "                          InstanceNorm, is trained on the real windows' styles first;\n"
    "                          default 0, the paper's objective)\n"
    "  --w-accel W             weight of a penalty on the transfer's joint accelerations\n"
    "                          beyond each joint's 99.9th percentile in the real windows:\n"
    "                          against single-frame spikes (default 0, the paper's objective)\n"
    "  --w-jerk W              the same for the jerk beyond each joint's 95th percentile:\n"
    "                          against jitter (default 0, the paper's objective)\n"
    "  --no-adv                ablation: no adversarial loss\n"
    "  --no-per                ablation: no perceptual loss\n"
    "  --no-attention          ablation: plain multi-head discriminator\n"
    "  --no-init-states        ablation: zero initial LSTM states\n"
    "  --rec-only              ablation: reconstruction loss only\n"
    "  --no-routing            run every style branch on every sample (slow baseline)\n"
    "  --quiet                 no progress output\n";

// Fills *options from args: "" or the problem, naming the flag.
std::string options_from_args(const Args& args, TrainOptions* options) {
  std::string error;
  options->data_dir = args.value_or("data", "");
  options->out_path = args.value_or("out", "");
  options->resume_dir = args.value_or("resume", "");
  options->epochs = static_cast<int>(args.number_or("epochs", options->epochs, &error));
  options->time_limit_minutes = args.number_or("time-limit-min", 0.0, &error);
  options->batch_size = static_cast<int>(args.number_or("batch", options->batch_size, &error));
  options->seed = static_cast<uint64_t>(args.number_or("seed", 1, &error));
  options->classifier_epochs =
      static_cast<int>(args.number_or("classifier-epochs", options->classifier_epochs, &error));
  options->dataset.stride_frames =
      static_cast<int>(args.number_or("stride", options->dataset.stride_frames, &error));
  options->dataset.neutral_style = args.value_or("neutral", options->dataset.neutral_style);
  options->num_threads = static_cast<int>(args.number_or("threads", options->num_threads, &error));
  options->dataset.num_threads = options->num_threads;
  options->checkpoint_minutes =
      args.number_or("checkpoint-min", options->checkpoint_minutes, &error);
  options->max_batches_per_epoch = static_cast<int>(args.number_or("max-batches", 0, &error));
  options->lr_generator = args.number_or("lr-g", options->lr_generator, &error);
  options->lr_discriminator = args.number_or("lr-d", options->lr_discriminator, &error);
  options->ema_decay = args.number_or("ema", 0.0, &error);
  options->w_adv = args.number_or("w-adv", options->w_adv, &error);
  options->w_per = args.number_or("w-per", options->w_per, &error);
  options->w_mismatch = args.number_or("w-mismatch", options->w_mismatch, &error);
  options->w_mismatch_content =
      args.number_or("w-mismatch-content", options->w_mismatch_content, &error);
  options->w_content = args.number_or("w-content", options->w_content, &error);
  options->w_content_pose = args.number_or("w-content-pose", options->w_content_pose, &error);
  options->w_style = args.number_or("w-style", options->w_style, &error);
  options->w_accel = args.number_or("w-accel", options->w_accel, &error);
  options->w_jerk = args.number_or("w-jerk", options->w_jerk, &error);
  options->adversarial = !args.has("no-adv");
  options->perceptual = !args.has("no-per");
  options->attention = !args.has("no-attention");
  options->learned_initial_states = !args.has("no-init-states");
  options->reconstruction_only = args.has("rec-only");
  options->routed = !args.has("no-routing");
  options->progress = !args.has("quiet");
  options->stop_after_generator_batches =
      static_cast<int>(args.number_or("stop-after-batches", 0, &error));
  if (error.empty()) {
    if (options->epochs < 0 || options->classifier_epochs < 0) error = "epochs must be >= 0";
    if (options->batch_size < 2) error = "--batch must be at least 2";
    if (!(options->ema_decay >= 0 && options->ema_decay < 1)) error = "--ema must be in [0, 1)";
    if (!(options->w_adv >= 0 && options->w_adv <= 100)) error = "--w-adv must be in [0, 100]";
    if (!(options->w_per >= 0 && options->w_per <= 100)) error = "--w-per must be in [0, 100]";
    if (!(options->w_mismatch >= 0 && options->w_mismatch <= 100)) {
      error = "--w-mismatch must be in [0, 100]";
    }
    if (!(options->w_mismatch_content >= 0 && options->w_mismatch_content <= 100)) {
      error = "--w-mismatch-content must be in [0, 100]";
    }
    if (!(options->w_content >= 0 && options->w_content <= 100)) {
      error = "--w-content must be in [0, 100]";
    }
    if (!(options->w_content_pose >= 0 && options->w_content_pose <= 100)) {
      error = "--w-content-pose must be in [0, 100]";
    }
    if (!(options->w_style >= 0 && options->w_style <= 100))
      error = "--w-style must be in [0, 100]";
    if (!(options->w_accel >= 0 && options->w_accel <= 100))
      error = "--w-accel must be in [0, 100]";
    if (!(options->w_jerk >= 0 && options->w_jerk <= 100)) error = "--w-jerk must be in [0, 100]";
    if (options->time_limit_minutes < 0) error = "--time-limit-min must be >= 0";
    if (options->dataset.stride_frames < 1) error = "--stride must be at least 1";
    if (options->num_threads < 1) error = "--threads must be at least 1";
    if (options->checkpoint_minutes <= 0) error = "--checkpoint-min must be positive";
    if (options->max_batches_per_epoch < 0) error = "--max-batches must be >= 0";
    if (options->stop_after_generator_batches < 0) error = "--stop-after-batches must be >= 0";
    if (!(options->lr_generator > 0 && options->lr_generator < 1) ||
        !(options->lr_discriminator > 0 && options->lr_discriminator < 1)) {
      error = "learning rates must be in (0, 1)";
    }
  }
  return error;
}

const std::set<std::string> kValueFlags = {"data",
                                           "out",
                                           "epochs",
                                           "time-limit-min",
                                           "batch",
                                           "seed",
                                           "resume",
                                           "classifier-epochs",
                                           "stride",
                                           "neutral",
                                           "threads",
                                           "checkpoint-min",
                                           "max-batches",
                                           "lr-g",
                                           "lr-d",
                                           "ema",
                                           "w-adv",
                                           "w-per",
                                           "w-mismatch",
                                           "w-mismatch-content",
                                           "w-content",
                                           "w-content-pose",
                                           "w-style",
                                           "config",
                                           "stop-after-batches",
                                           "w-accel",
                                           "w-jerk"};
const std::set<std::string> kBoolFlags = {
    "no-adv", "no-per", "no-attention", "no-init-states", "rec-only", "no-routing", "quiet"};

// One train_model call: its flags as words, and the epoch it trains to (0: --epochs).
struct PlannedRun {
  std::vector<std::string> words;
  int until_epoch = 0;
};

std::vector<std::string> joined(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

}  // namespace

int run_train(const std::vector<std::string>& argv, const CliContext& /*context*/) {
  Args args(argv, kValueFlags, kBoolFlags);
  if (args.has("help")) {
    std::fputs(kHelp, stdout);
    return 0;
  }
  if (!args.ok() || !args.positional().empty()) {
    std::fprintf(stderr, "styleerd train: %s\n\n%s",
                 !args.ok() ? args.error().c_str() : "unexpected positional argument", kHelp);
    return 2;
  }
  // The plan: one run, or one per stage of the config; the command line wins over the config.
  std::vector<PlannedRun> plan;
  std::string notes = "styleerd train";
  for (const std::string& a : argv) notes += " " + a;
  if (args.has("config")) {
    const std::string config_path = *args.value("config");
    Result<TrainConfig> config = read_train_config(config_path, kValueFlags, kBoolFlags);
    if (!config) {
      std::fprintf(stderr, "styleerd train: %s\n", config.error().c_str());
      return 2;
    }
    if (!config->stages.empty() && args.has("epochs")) {
      std::fprintf(stderr,
                   "styleerd train: --epochs with a staged config (%s): its stages set the "
                   "epochs\n",
                   config_path.c_str());
      return 2;
    }
    if (config->stages.empty()) plan.push_back({joined(config->args, argv), 0});
    for (const TrainStage& stage : config->stages) {
      plan.push_back({joined(joined(config->args, stage.args), argv), stage.until_epoch});
    }
    if (Result<std::string> text = read_file_bytes(config_path); text) {
      notes += "\nconfig " + config_path + ":\n" + *text;
    }
  } else {
    plan.push_back({argv, 0});
  }
  // Every run's options are checked before any training starts.
  std::vector<TrainOptions> runs;
  for (const PlannedRun& planned : plan) {
    Args run_args(planned.words, kValueFlags, kBoolFlags);
    if (!run_args.ok()) {
      std::fprintf(stderr, "styleerd train: %s\n", run_args.error().c_str());
      return 2;
    }
    if (!run_args.has("data") || !run_args.has("out")) {
      std::fprintf(stderr,
                   "styleerd train: --data and --out are required (on the command line "
                   "or in the config)\n\n%s",
                   kHelp);
      return 2;
    }
    TrainOptions options;
    const std::string error = options_from_args(run_args, &options);
    if (!error.empty()) {
      if (args.has("config")) {
        std::fprintf(stderr, "styleerd train: %s: %s (its flags and the command line's)\n",
                     args.value("config")->c_str(), error.c_str());
      } else {
        std::fprintf(stderr, "styleerd train: %s\n", error.c_str());
      }
      return 2;
    }
    if (planned.until_epoch > 0) options.epochs = planned.until_epoch;
    options.command_line = notes;
    runs.push_back(std::move(options));
  }

  // Stages run in turn, each continuing from the checkpoint of the one before; a stage that a
  // resumed checkpoint has already finished is skipped.
  const bool staged = plan.size() > 1 || plan[0].until_epoch > 0;
  const std::string user_resume = runs[0].resume_dir;
  const double limit_minutes = runs[0].time_limit_minutes;
  int64_t batches_left = runs[0].stop_after_generator_batches;
  double minutes_used = 0.0;
  int done_epochs = 0;
  if (!user_resume.empty()) {
    Result<int> done = checkpoint_generator_epochs(user_resume);
    if (!done) {
      std::fprintf(stderr, "styleerd train: %s\n", done.error().c_str());
      return 1;
    }
    done_epochs = *done;
  }
  bool started = false;
  for (size_t i = 0; i < runs.size(); ++i) {
    TrainOptions& options = runs[i];
    if (staged && done_epochs >= options.epochs) continue;
    options.resume_dir = !started ? user_resume : options.out_path + ".ckpt";
    if (limit_minutes > 0) {
      options.time_limit_minutes = limit_minutes - minutes_used;
      if (options.time_limit_minutes <= 0) break;
    }
    if (runs[0].stop_after_generator_batches > 0) {
      if (batches_left <= 0) break;
      options.stop_after_generator_batches = static_cast<int>(batches_left);
    }
    if (staged && options.progress) {
      std::fprintf(stderr, "stage %zu of %zu: generator epochs to %d\n", i + 1, runs.size(),
                   options.epochs);
    }
    Result<TrainSummary> summary = train_model(options);
    if (!summary) {
      std::fprintf(stderr, "styleerd train: %s\n", summary.error().c_str());
      return 1;
    }
    started = true;
    minutes_used += summary->wall_seconds / 60.0;
    batches_left -= summary->generator_batches;
    done_epochs = summary->generator_epochs;
    std::printf(
        "%s: %d generator epochs, %.1f min, %.1f windows/s; reconstruction loss %.4f -> %.4f\n",
        options.out_path.c_str(), summary->generator_epochs, summary->wall_seconds / 60.0,
        summary->windows_per_second, summary->initial_rec, summary->final_rec);
    if (summary->generator_epochs < options.epochs) {
      if (staged) {
        std::printf("stopped in stage %zu of %zu; continue with --resume %s.ckpt\n", i + 1,
                    runs.size(), options.out_path.c_str());
      }
      break;
    }
  }
  if (!started) {
    std::printf(
        "%s: nothing to train: the checkpoint has %d generator epochs, the last stage "
        "ends at %d\n",
        user_resume.c_str(), done_epochs, runs.back().epochs);
  }
  return 0;
}

}  // namespace styleerd::cli
