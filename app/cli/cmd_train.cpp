// styleerd train: trains a Style-ERD model on a folder of BVH files (core/train/trainer.h).
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "app/cli/commands.h"
#include "app/cli/train_config.h"
#include "app/flags/flags.h"
#include "core/io/atomic_file.h"
#include "core/train/trainer.h"

namespace styleerd::cli {

namespace {

struct TrainFlags {
  std::string config_path;
  TrainOptions options;
};

// Every flag of `train`, once: the command line and a config's keys are both parsed by it.
void declare_flags(CLI::App& app, TrainFlags& flags) {
  TrainOptions& o = flags.options;
  app.footer(
      "Trains the Style-ERD generator with the paper's objective: the content classifier first,\n"
      "then generator and FT-Att discriminator (reconstruction, LSGAN, R1, perceptual loss).\n"
      "Writes MODEL (at every checkpoint and at the end), MODEL.csv (every loss per epoch) and\n"
      "MODEL.ckpt/ (models and optimizers, for --resume).");
  app.add_option("--config", flags.config_path,
                 "a training recipe in JSON (every flag below, by name without\n"
                 "the dashes, and optional \"stages\" that train to an epoch\n"
                 "each with flags of their own; see assets/models/*.train.json);\n"
                 "flags given here override the file's. With --resume, stages\n"
                 "the checkpoint has finished are skipped")
      ->type_name("FILE");
  app.add_option("--data", o.data_dir, "folder of BVH files, labelled by file name or labels.csv")
      ->type_name("DIR");
  app.add_option("--out", o.out_path, "the model file to write")->type_name("MODEL");
  flags::add_whole_number(app, "--epochs", o.epochs, "generator epochs in total", {0, 1e6});
  flags::add_number(app, "--time-limit-min", o.time_limit_minutes,
                    "stop and save before M minutes have passed (0: none)", {0, 1e6}, "M");
  flags::add_whole_number(app, "--batch", o.batch_size, "windows per batch", {kMinBatchSize, 1e6});
  flags::add_whole_number(app, "--seed", o.seed, "random seed", {0, 4294967295.0});
  app.add_option("--resume", o.resume_dir, "continue from a checkpoint folder (MODEL.ckpt)")
      ->type_name("CKPT");
  flags::add_whole_number(app, "--classifier-epochs", o.classifier_epochs,
                          "content classifier epochs before the generator; with --resume,\n"
                          "a larger N trains the checkpoint's classifier on to N epochs\n"
                          "before the generator continues",
                          {0, 1e6});
  flags::add_whole_number(app, "--stride", o.dataset.stride_frames,
                          "frames between window starts (windows are 24)", {1, 1e4});
  app.add_flag("--balance-styles", o.balance_styles,
               "the generator sees each style's windows as often as any other's (drawn with\n"
               "replacement, weighted by 1 / the style's window count)");
  app.add_option("--speeds", o.dataset.speeds,
                 "also train on every take played at these speeds, e.g. 0.9,1.1 (each in\n"
                 "[0.5, 2], not 1; the labels unchanged)")
      ->delimiter(',')
      ->type_name("K,...");
  app.add_flag("--mirror", o.dataset.mirror,
               "also train on every take mirrored left for right, its content's left and\n"
               "right swapped (raise-up-left-hand <-> raise-up-right-hand)");
  app.add_option("--neutral", o.dataset.neutral_style, "the neutral style")
      ->type_name("STYLE")
      ->capture_default_str();
  flags::add_whole_number(app, "--threads", o.num_threads, "LibTorch threads", {1, 1024});
  flags::add_number(app, "--checkpoint-min", o.checkpoint_minutes, "minutes between checkpoints",
                    {0, 1e6, true}, "M");
  flags::add_whole_number(app, "--max-batches", o.max_batches_per_epoch,
                          "at most N batches per epoch (for quick runs; 0: all)", {0, 1e9});
  flags::add_whole_number(app, "--stop-after-batches", o.stop_after_generator_batches,
                          "stop and save after N generator batches, as a time limit\n"
                          "would (mid-epoch too): --resume continues exactly there (0: never)",
                          {0, 2147483647.0});
  const flags::Interval rate{0, 1, true, true};
  flags::add_number(app, "--lr-g", o.lr_generator,
                    "Adam learning rate of the generator (the paper's)", rate, "R");
  flags::add_number(app, "--lr-d", o.lr_discriminator,
                    "Adam learning rate of the discriminator (the paper's)", rate, "R");
  const flags::Interval weight{0, kMaxLossWeight};
  flags::add_number(app, "--w-adv", o.w_adv, "weight of the adversarial loss (the paper's)",
                    weight);
  flags::add_number(app, "--w-per", o.w_per, "weight of the perceptual loss (the paper's)", weight);
  flags::add_number(app, "--ema", o.ema_decay,
                    "write the moving average of the generator's weights (decay D\n"
                    "per step, e.g. 0.999; 0: the weights themselves)",
                    {0, 1, false, true}, "D");
  flags::add_number(app, "--w-mismatch", o.w_mismatch,
                    "weight of mismatched pairs in the critic: real windows scored\n"
                    "under a style they do not have count as fakes, so the critic\n"
                    "must tell styles apart (0: the paper's objective)",
                    weight);
  flags::add_number(app, "--w-mismatch-content", o.w_mismatch_content,
                    "the same for contents: the critic checks that the transfer\n"
                    "keeps the input's content",
                    weight);
  flags::add_number(app, "--w-content", o.w_content,
                    "weight of the content classifier's cross-entropy on the\n"
                    "transfer: it must still read as the input's content\n"
                    "(0: the paper's objective)",
                    weight);
  flags::add_number(app, "--w-content-pose", o.w_content_pose,
                    "the same from a second content classifier without\n"
                    "InstanceNorm, trained beside the first: it also sees held\n"
                    "poses and how wide a motion is (a raise vs a wave)",
                    weight);
  flags::add_number(app, "--w-style", o.w_style,
                    "weight of a style classifier's cross-entropy on the transfer:\n"
                    "it must read as the target style (the classifier, without\n"
                    "InstanceNorm, is trained on the real windows' styles first;\n"
                    "0: the paper's objective)",
                    weight);
  flags::add_number(app, "--w-accel", o.w_accel,
                    "weight of a penalty on the transfer's joint accelerations\n"
                    "beyond each joint's 99.9th percentile in the real windows:\n"
                    "against single-frame spikes (0: the paper's objective)",
                    weight);
  flags::add_number(app, "--w-jerk", o.w_jerk,
                    "the same for the jerk beyond each joint's 95th percentile:\n"
                    "against jitter (0: the paper's objective)",
                    weight);
  flags::add_number(app, "--styled-to-styled", o.styled_to_styled,
                    "share of the styled windows transferred to another styled\n"
                    "target instead of the neutral style: trains style-to-style\n"
                    "transfer (0: the paper's objective)",
                    flags::Interval{0.0, 1.0});
  auto off = [&app](const char* name, bool& value, const char* help) {
    app.add_flag_callback(
        name, [&value] { value = false; }, help);
  };
  off("--no-adv", o.adversarial, "ablation: no adversarial loss");
  off("--no-per", o.perceptual, "ablation: no perceptual loss");
  off("--no-attention", o.attention, "ablation: plain multi-head discriminator");
  off("--no-init-states", o.learned_initial_states, "ablation: zero initial LSTM states");
  app.add_flag("--rec-only", o.reconstruction_only, "ablation: reconstruction loss only");
  off("--no-routing", o.routed, "run every style branch on every sample (slow baseline)");
  off("--quiet", o.progress, "no progress output");
}

// One train_model call: its flags as words, and the epoch it trains to (0: --epochs).
struct PlannedRun {
  std::vector<std::string> words;
  int until_epoch = 0;
};

std::vector<std::string> joined(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// A run's options from its words (a config's flags, then the command line's), parsed by the
// same declarations as the command line; "" or what is wrong, naming the flag.
std::string options_from_words(const std::vector<std::string>& words, TrainOptions* options) {
  CLI::App app{"", "train"};
  flags::use_house_style(app);
  TrainFlags parsed;
  declare_flags(app, parsed);
  try {
    app.parse(std::vector<std::string>(words.rbegin(), words.rend()));
  } catch (const CLI::ParseError& e) {
    return e.what();
  }
  *options = std::move(parsed.options);
  return "";
}

int run_train(const CLI::App& app, const TrainFlags& flags, const std::vector<std::string>& argv) {
  // The plan: one run, or one per stage of the config; the command line wins over the config.
  std::vector<PlannedRun> plan;
  std::string notes = "styleerd train";
  for (const std::string& a : argv) notes += " " + a;
  const std::string& config_path = flags.config_path;
  if (!config_path.empty()) {
    Result<TrainConfig> config = read_train_config(config_path, app);
    if (!config) {
      std::fprintf(stderr, "styleerd train: %s\n", config.error().c_str());
      return 2;
    }
    if (!config->stages.empty() && app.count("--epochs") > 0) {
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
    TrainOptions options = flags.options;
    if (!config_path.empty()) {
      if (std::string error = options_from_words(planned.words, &options); !error.empty()) {
        std::fprintf(stderr, "styleerd train: %s: %s (its flags and the command line's)\n",
                     config_path.c_str(), error.c_str());
        return 2;
      }
    }
    if (options.data_dir.empty() || options.out_path.empty()) {
      std::fprintf(stderr,
                   "styleerd train: --data and --out are required (on the command line "
                   "or in the config)\n'styleerd train --help' describes every flag.\n");
      return 2;
    }
    options.dataset.num_threads = options.num_threads;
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

}  // namespace

CommandRun train_command(CLI::App& app) {
  auto flags = std::make_shared<TrainFlags>();
  declare_flags(app, *flags);
  return [&app, flags](const std::vector<std::string>& args, const CliContext&) {
    return run_train(app, *flags, args);
  };
}

}  // namespace styleerd::cli
