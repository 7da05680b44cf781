// styleerd train: trains a Style-ERD model on a folder of BVH files (core/train/trainer.h).
#include <cstdio>

#include "app/cli/cli_args.h"
#include "app/cli/commands.h"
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
    "  --no-adv                ablation: no adversarial loss\n"
    "  --no-per                ablation: no perceptual loss\n"
    "  --no-attention          ablation: plain multi-head discriminator\n"
    "  --no-init-states        ablation: zero initial LSTM states\n"
    "  --rec-only              ablation: reconstruction loss only\n"
    "  --no-routing            run every style branch on every sample (slow baseline)\n"
    "  --quiet                 no progress output\n";

}  // namespace

int run_train(const std::vector<std::string>& argv, const CliContext& /*context*/) {
  Args args(
      argv, {"data",        "out",
             "epochs",      "time-limit-min",
             "batch",       "seed",
             "resume",      "classifier-epochs",
             "stride",      "neutral",
             "threads",     "checkpoint-min",
             "max-batches", "lr-g",
             "lr-d",        "ema",
             "w-adv",       "w-per",
             "w-mismatch",  "w-mismatch-content",
             "w-content",   "w-content-pose",
             "w-style"},
      {"no-adv", "no-per", "no-attention", "no-init-states", "rec-only", "no-routing", "quiet"});
  if (args.has("help")) {
    std::fputs(kHelp, stdout);
    return 0;
  }
  if (!args.ok() || !args.positional().empty() || !args.has("data") || !args.has("out")) {
    std::fprintf(stderr, "styleerd train: %s\n\n%s",
                 !args.ok()                   ? args.error().c_str()
                 : !args.positional().empty() ? "unexpected positional argument"
                                              : "--data and --out are required",
                 kHelp);
    return 2;
  }
  TrainOptions options;
  std::string error;
  options.data_dir = *args.value("data");
  options.out_path = *args.value("out");
  options.resume_dir = args.value_or("resume", "");
  options.epochs = static_cast<int>(args.number_or("epochs", options.epochs, &error));
  options.time_limit_minutes = args.number_or("time-limit-min", 0.0, &error);
  options.batch_size = static_cast<int>(args.number_or("batch", options.batch_size, &error));
  options.seed = static_cast<uint64_t>(args.number_or("seed", 1, &error));
  options.classifier_epochs =
      static_cast<int>(args.number_or("classifier-epochs", options.classifier_epochs, &error));
  options.dataset.stride_frames =
      static_cast<int>(args.number_or("stride", options.dataset.stride_frames, &error));
  options.dataset.neutral_style = args.value_or("neutral", options.dataset.neutral_style);
  options.num_threads = static_cast<int>(args.number_or("threads", options.num_threads, &error));
  options.dataset.num_threads = options.num_threads;
  options.checkpoint_minutes = args.number_or("checkpoint-min", options.checkpoint_minutes, &error);
  options.max_batches_per_epoch = static_cast<int>(args.number_or("max-batches", 0, &error));
  options.lr_generator = args.number_or("lr-g", options.lr_generator, &error);
  options.lr_discriminator = args.number_or("lr-d", options.lr_discriminator, &error);
  options.ema_decay = args.number_or("ema", 0.0, &error);
  options.w_adv = args.number_or("w-adv", options.w_adv, &error);
  options.w_per = args.number_or("w-per", options.w_per, &error);
  options.w_mismatch = args.number_or("w-mismatch", options.w_mismatch, &error);
  options.w_mismatch_content =
      args.number_or("w-mismatch-content", options.w_mismatch_content, &error);
  options.w_content = args.number_or("w-content", options.w_content, &error);
  options.w_content_pose = args.number_or("w-content-pose", options.w_content_pose, &error);
  options.w_style = args.number_or("w-style", options.w_style, &error);
  options.adversarial = !args.has("no-adv");
  options.perceptual = !args.has("no-per");
  options.attention = !args.has("no-attention");
  options.learned_initial_states = !args.has("no-init-states");
  options.reconstruction_only = args.has("rec-only");
  options.routed = !args.has("no-routing");
  options.progress = !args.has("quiet");
  if (error.empty()) {
    if (options.epochs < 0 || options.classifier_epochs < 0) error = "epochs must be >= 0";
    if (options.batch_size < 2) error = "--batch must be at least 2";
    if (!(options.ema_decay >= 0 && options.ema_decay < 1)) error = "--ema must be in [0, 1)";
    if (!(options.w_adv >= 0 && options.w_adv <= 100)) error = "--w-adv must be in [0, 100]";
    if (!(options.w_per >= 0 && options.w_per <= 100)) error = "--w-per must be in [0, 100]";
    if (!(options.w_mismatch >= 0 && options.w_mismatch <= 100)) {
      error = "--w-mismatch must be in [0, 100]";
    }
    if (!(options.w_mismatch_content >= 0 && options.w_mismatch_content <= 100)) {
      error = "--w-mismatch-content must be in [0, 100]";
    }
    if (!(options.w_content >= 0 && options.w_content <= 100)) {
      error = "--w-content must be in [0, 100]";
    }
    if (!(options.w_content_pose >= 0 && options.w_content_pose <= 100)) {
      error = "--w-content-pose must be in [0, 100]";
    }
    if (!(options.w_style >= 0 && options.w_style <= 100)) error = "--w-style must be in [0, 100]";
    if (options.time_limit_minutes < 0) error = "--time-limit-min must be >= 0";
    if (options.dataset.stride_frames < 1) error = "--stride must be at least 1";
    if (options.num_threads < 1) error = "--threads must be at least 1";
    if (options.checkpoint_minutes <= 0) error = "--checkpoint-min must be positive";
    if (options.max_batches_per_epoch < 0) error = "--max-batches must be >= 0";
    if (!(options.lr_generator > 0 && options.lr_generator < 1) ||
        !(options.lr_discriminator > 0 && options.lr_discriminator < 1)) {
      error = "learning rates must be in (0, 1)";
    }
  }
  if (!error.empty()) {
    std::fprintf(stderr, "styleerd train: %s\n", error.c_str());
    return 2;
  }
  options.command_line = "styleerd train";
  for (const std::string& a : argv) options.command_line += " " + a;

  Result<TrainSummary> summary = train_model(options);
  if (!summary) {
    std::fprintf(stderr, "styleerd train: %s\n", summary.error().c_str());
    return 1;
  }
  std::printf(
      "%s: %d generator epochs, %.1f min, %.1f windows/s; reconstruction loss %.4f -> %.4f\n",
      options.out_path.c_str(), summary->generator_epochs, summary->wall_seconds / 60.0,
      summary->windows_per_second, summary->initial_rec, summary->final_rec);
  return 0;
}

}  // namespace styleerd::cli
