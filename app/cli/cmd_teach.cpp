// styleerd teach: adds a style to a copy of a Style-ERD model from a few clips
// (core/train/teacher.h).
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "app/cli/cli_args.h"
#include "app/cli/commands.h"
#include "core/model/stylizer.h"
#include "core/train/teacher.h"

namespace styleerd::cli {

namespace {

namespace fs = std::filesystem;

constexpr const char* kHelp =
    "usage: styleerd teach --name NAME CLIP... -o NEW.model [options]\n"
    "\n"
    "Adds style NAME to a copy of MODEL, taught from 1 to 20 clips of it (BVH, glTF, GLB, on\n"
    "any humanoid skeleton, mapped as `styleerd stylize` maps them). Only the new style's\n"
    "recurrent branch, its initial state and its conditioning columns of encoder and decoder\n"
    "are trained, adversarially against the model's critic with a new style input, keeping\n"
    "the transfers' content; every other weight stays as it was, so the old styles' transfers\n"
    "are unchanged. Neutral takes for the transfers come from DIR. The best state so far\n"
    "(the latest that keeps the transfers' content) is written to NEW.model\n"
    "at the end, or when Ctrl+C stops it; NEW.model.ckpt.model holds it meanwhile. A failed\n"
    "run leaves NEW.model as it was.\n"
    "\n"
    "  --name NAME             the new style (letters, digits, '-', '_'; not a style of MODEL)\n"
    "  -o, --output NEW.model  the model file to write\n"
    "  --model MODEL           the model to start from (default: the default model); its\n"
    "                          training checkpoint beside it (MODEL.ckpt/), when present,\n"
    "                          gives the critic and the content classifier\n"
    "  --neutral DIR           neutral takes on the model's skeleton, labelled by file name or\n"
    "                          labels.csv (default: bandai2/train of the shared data)\n"
    "  --neutral-style STYLE   their label (default normal)\n"
    "  --steps N               training steps (default 400)\n"
    "  --time-limit-min M      stop before M minutes, keeping the best so far (default: none)\n"
    "  --batch B               neutral and clip windows per step (default 32)\n"
    "  --neutral-takes N       neutral takes read, spread over DIR (default 120)\n"
    "  --seed S                random seed (default 1)\n"
    "  --threads N             LibTorch threads (default 2)\n"
    "  --lr-g R, --lr-d R      learning rates of the new weights and the critic (default 1e-3\n"
    "                          and 2e-4)\n"
    "  --w-adv W, --w-rec W, --w-per W, --w-content W, --w-mismatch W\n"
    "                          loss weights (default 1, 1, 1, 4, 4)\n"
    "  --keep-last             write the last state, even one that loses the content\n"
    "  --keep-closest          write the state closest to the clips' statistics (among those\n"
    "                          that keep the content) instead of the latest such state\n"
    "  --no-checkpoint         do not use MODEL's checkpoint (train a content classifier and\n"
    "                          a fresh critic)\n"
    "  --quiet                 no progress output\n";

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

// Every flag of `teach`, in one place: fills *options or returns the problem ("" when none).
std::string parse_teach_flags(const std::vector<std::string>& argv, TeachOptions* options,
                              bool* help) {
  std::vector<std::string> words;
  for (const std::string& a : argv) words.push_back(a == "-o" ? "--output" : a);
  Args args(words,
            {"name", "output", "model", "neutral", "neutral-style", "steps", "time-limit-min",
             "batch", "neutral-takes", "seed", "threads", "lr-g", "lr-d", "w-adv", "w-rec", "w-per",
             "w-content", "w-mismatch"},
            {"no-checkpoint", "keep-last", "keep-closest", "quiet"});
  *help = args.has("help");
  if (*help) return "";
  if (!args.ok()) return args.error();
  std::string error;
  TeachOptions& o = *options;
  o.name = args.value_or("name", "");
  o.out_path = args.value_or("output", "");
  o.model_path = args.value_or("model", default_model_path());
  o.neutral_dir = args.value_or("neutral", default_neutral_dir());
  o.neutral_style = args.value_or("neutral-style", o.neutral_style);
  o.clip_paths = args.positional();
  o.steps = static_cast<int>(args.number_or("steps", o.steps, &error));
  o.time_limit_minutes = args.number_or("time-limit-min", 0.0, &error);
  o.batch_size = static_cast<int>(args.number_or("batch", o.batch_size, &error));
  o.max_neutral_files =
      static_cast<int>(args.number_or("neutral-takes", o.max_neutral_files, &error));
  o.seed = static_cast<uint64_t>(args.number_or("seed", 1, &error));
  o.num_threads = static_cast<int>(args.number_or("threads", o.num_threads, &error));
  o.lr_generator = args.number_or("lr-g", o.lr_generator, &error);
  o.lr_discriminator = args.number_or("lr-d", o.lr_discriminator, &error);
  o.w_adv = args.number_or("w-adv", o.w_adv, &error);
  o.w_rec = args.number_or("w-rec", o.w_rec, &error);
  o.w_per = args.number_or("w-per", o.w_per, &error);
  o.w_content = args.number_or("w-content", o.w_content, &error);
  o.w_mismatch = args.number_or("w-mismatch", o.w_mismatch, &error);
  o.use_checkpoint = !args.has("no-checkpoint");
  o.keep_last = args.has("keep-last");
  o.keep_lowest_distance = args.has("keep-closest");
  o.progress = !args.has("quiet");
  if (!error.empty()) return error;
  if (o.name.empty()) return "--name is required";
  if (o.out_path.empty()) return "-o (--output) is required";
  if (o.clip_paths.empty()) return "no clips of the new style given";
  if (o.steps < 1) return "--steps must be at least 1";
  if (o.batch_size < 2) return "--batch must be at least 2";
  if (o.max_neutral_files < 1) return "--neutral-takes must be at least 1";
  if (o.num_threads < 1) return "--threads must be at least 1";
  if (o.time_limit_minutes < 0) return "--time-limit-min must be >= 0";
  if (!(o.lr_generator > 0 && o.lr_generator < 1) ||
      !(o.lr_discriminator > 0 && o.lr_discriminator < 1)) {
    return "learning rates must be in (0, 1)";
  }
  return "";
}

std::atomic<bool> g_cancel{false};

extern "C" void on_interrupt(int) { g_cancel.store(true); }

}  // namespace

int run_teach(const std::vector<std::string>& argv, const CliContext& /*context*/) {
  TeachOptions options;
  bool help = false;
  const std::string usage = parse_teach_flags(argv, &options, &help);
  if (help) {
    std::fputs(kHelp, stdout);
    return 0;
  }
  if (!usage.empty()) {
    std::fprintf(stderr, "styleerd teach: %s\n\n%s", usage.c_str(), kHelp);
    return 2;
  }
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
  return 0;
}

}  // namespace styleerd::cli
