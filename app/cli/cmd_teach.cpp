// styleerd teach: adds a style to a copy of a Style-ERD model from a few clips
// (core/train/teacher.h).
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "app/cli/commands.h"
#include "app/flags/flags.h"
#include "core/model/stylizer.h"
#include "core/train/teacher.h"

namespace styleerd::cli {

namespace {

namespace fs = std::filesystem;

// The shared data's bandai2/train: $STYLEERD_SHARED_DATA, else ../shared/data beside the
// source tree the default model is in; "" when neither exists.
std::string default_neutral_dir() {
  std::vector<fs::path> candidates;
  if (const char* env = std::getenv("STYLEERD_SHARED_DATA"); env && *env) {
    candidates.push_back(fs::path(env) / "bandai2" / "train");
  }
  const fs::path root = fs::path(default_model_path()).parent_path().parent_path().parent_path();
  candidates.push_back(root.parent_path() / "shared" / "data" / "bandai2" / "train");
  candidates.push_back(fs::path("..") / "shared" / "data" / "bandai2" / "train");
  for (const fs::path& c : candidates) {
    std::error_code ec;
    if (fs::is_directory(c, ec)) return c.lexically_normal().string();
  }
  return "";
}

void declare_flags(CLI::App& app, TeachOptions& o) {
  app.footer(
      "Adds style NAME to a copy of MODEL, taught from 1 to 20 clips of it (BVH, glTF, GLB, on\n"
      "any humanoid skeleton, mapped as `styleerd stylize` maps them). Only the new style's\n"
      "recurrent branch, its initial state and its conditioning columns of encoder and decoder\n"
      "are trained, adversarially against the model's critic with a new style input, keeping\n"
      "the transfers' content; every other weight stays as it was, so the old styles' transfers\n"
      "are unchanged. Neutral takes for the transfers come from DIR. The best state so far\n"
      "(the latest that keeps the transfers' content) is written to NEW.model\n"
      "at the end, or when Ctrl+C stops it; NEW.model.ckpt.model holds it meanwhile. A failed\n"
      "run leaves NEW.model as it was.");
  app.add_option("CLIP", o.clip_paths, "clips of the new style (1 to 20)")->required();
  app.add_option("--name", o.name,
                 "the new style: letters, digits, '-', '_'; not a style of\n"
                 "MODEL")
      ->type_name("NAME")
      ->required();
  app.add_option("-o,--output", o.out_path, "the model file to write")
      ->type_name("NEW.model")
      ->required();
  app.add_option("--model", o.model_path,
                 "the model to start from (default: the default model); its\n"
                 "training checkpoint beside it (MODEL.ckpt/), when present,\n"
                 "gives the critic and the content classifier")
      ->type_name("MODEL");
  app.add_option("--neutral", o.neutral_dir,
                 "neutral takes on the model's skeleton, labelled by file name or\n"
                 "labels.csv (default: bandai2/train of the shared data)")
      ->type_name("DIR");
  app.add_option("--neutral-style", o.neutral_style, "their label")
      ->type_name("STYLE")
      ->capture_default_str();
  flags::add_whole_number(app, "--steps", o.steps, "training steps", {1, 1e6});
  flags::add_number(app, "--time-limit-min", o.time_limit_minutes,
                    "stop before M minutes, keeping the best so far\n(0: none)", {0, 1e6}, "M");
  flags::add_whole_number(app, "--batch", o.batch_size, "neutral and clip windows per step",
                          {kMinTeachBatchSize, 1e6});
  flags::add_whole_number(app, "--neutral-takes", o.max_neutral_files,
                          "neutral takes read, spread over DIR", {1, 1e6});
  flags::add_whole_number(app, "--seed", o.seed, "random seed", {0, 4294967295.0});
  flags::add_whole_number(app, "--threads", o.num_threads, "LibTorch threads", {1, 1024});
  const flags::Interval rate{0, 1, true, true};
  flags::add_number(app, "--lr-g", o.lr_generator, "learning rate of the new weights", rate, "R");
  flags::add_number(app, "--lr-d", o.lr_discriminator, "learning rate of the critic", rate, "R");
  const flags::Interval weight{0, kMaxTeachLossWeight};
  flags::add_number(app, "--w-adv", o.w_adv, "weight of the adversarial loss", weight, "W");
  flags::add_number(app, "--w-rec", o.w_rec, "weight of the clips' reconstruction loss", weight,
                    "W");
  flags::add_number(app, "--w-per", o.w_per, "weight of the perceptual loss", weight, "W");
  flags::add_number(app, "--w-content", o.w_content, "weight of the content classifier's term",
                    weight, "W");
  flags::add_number(app, "--w-mismatch", o.w_mismatch, "weight of mismatched pairs in the critic",
                    weight, "W");
  flags::add_number(app, "--w-stats", o.w_stats,
                    "weight of the statistics term: the transfers' per-feature mean\n"
                    "and spread matched to the clips', per content",
                    weight, "W");
  flags::add_whole_number(app, "--stats-batch", o.stats_batch,
                          "neutral windows per content per step for --w-stats", {2, 1e6});
  app.add_flag("--mirror", o.mirror,
               "also teach from each clip mirrored left for right (twice the clips)");
  app.add_flag("--stats-alphas", o.stats_alphas,
               "with --w-stats, also match at a random intensity: alpha of the\n"
               "way from the untouched transfer's statistics to the clips'");
  app.add_flag("--keep-last", o.keep_last, "write the last state, even one that loses the content");
  app.add_flag("--keep-closest", o.keep_lowest_distance,
               "write the state closest to the clips' statistics (among those\n"
               "that keep the content) instead of the latest such state");
  app.add_flag_callback(
      "--no-checkpoint", [&o] { o.use_checkpoint = false; },
      "do not use MODEL's checkpoint (train a content classifier and\n"
      "a fresh critic)");
  app.add_flag_callback(
      "--quiet", [&o] { o.progress = false; }, "no progress output");
  app.add_flag_callback(
      "--progress-lines",
      [&o] {
        o.on_step = [](int step, int steps) {
          std::printf("progress %d %d\n", step, steps);
          std::fflush(stdout);
        };
      },
      "also print 'progress STEP STEPS' on stdout after every step\n"
      "(for programs that run teach, such as the editor)");
}

std::atomic<bool> g_cancel{false};

extern "C" void on_interrupt(int) { g_cancel.store(true); }

int run_teach(TeachOptions options, const std::vector<std::string>& argv) {
  if (options.neutral_dir.empty()) {
    std::fprintf(stderr,
                 "styleerd teach: needs neutral takes for the transfers it trains on: pass "
                 "--neutral DIR, a folder of neutral BVH takes on the model's skeleton (such "
                 "as bandai2's train/; ../shared/data/bandai2/train is used when present)\n");
    return 2;
  }
  // Checked before any training: the clips exist and the output can be written.
  for (const std::string& clip : options.clip_paths) {
    std::error_code ec;
    if (!fs::is_regular_file(clip, ec)) {
      std::fprintf(stderr, "styleerd teach: %s: no such file\n", clip.c_str());
      return 1;
    }
  }
  const fs::path out_dir = fs::absolute(options.out_path).parent_path();
  std::error_code ec;
  if (fs::is_directory(options.out_path, ec)) {
    std::fprintf(stderr, "styleerd teach: %s: is a folder, not a model file\n",
                 options.out_path.c_str());
    return 1;
  }
  if (!fs::is_directory(out_dir, ec)) {
    std::fprintf(stderr, "styleerd teach: %s: its folder %s does not exist\n",
                 options.out_path.c_str(), out_dir.c_str());
    return 1;
  }
  options.command_line = "styleerd teach";
  for (const std::string& a : argv) options.command_line += " " + a;
  options.cancel = &g_cancel;
  std::signal(SIGINT, on_interrupt);
  Result<TeachSummary> taught = teach_style(options);
  std::signal(SIGINT, SIG_DFL);
  if (!taught) {
    std::fprintf(stderr, "styleerd teach: %s\n", taught.error().c_str());
    return 1;
  }
  std::printf(
      "taught style '%s' from %zu clips in %.1f s (%d steps%s), starting from %s's branch: "
      "style distance %.4f -> %.4f (best at step %d), content kept %.1f%% (inputs %.1f%%); "
      "wrote %s\n",
      taught->name.c_str(), taught->clips.size(), taught->seconds, taught->steps,
      taught->cancelled ? ", stopped by Ctrl+C" : (taught->timed_out ? ", time limit" : ""),
      taught->copied_from.c_str(), taught->initial_distance, taught->best_distance,
      taught->best_step, 100 * taught->best_content_accuracy, 100 * taught->input_content_accuracy,
      options.out_path.c_str());
  if (!taught->stats_contents.empty()) {
    std::string contents;
    for (const std::string& c : taught->stats_contents)
      contents += (contents.empty() ? "" : ", ") + c;
    std::printf("statistics term (%s): %.4f at the first step, %.4f at the last\n",
                contents.c_str(), taught->stats_first, taught->stats_last);
  }
  return 0;
}

}  // namespace

CommandRun teach_command(CLI::App& app) {
  auto options = std::make_shared<TeachOptions>();
  options->model_path = default_model_path();
  options->neutral_dir = default_neutral_dir();
  declare_flags(app, *options);
  return [options](const std::vector<std::string>& args, const CliContext&) {
    return run_teach(*options, args);
  };
}

}  // namespace styleerd::cli
