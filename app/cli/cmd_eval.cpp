// styleerd eval: judges, FMD, style and content accuracy, responsiveness and foot slide of a
// Style-ERD model on a folder of test clips (core/train/evaluation.h).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>

#include "app/cli/cli_args.h"
#include "app/cli/commands.h"
#include "core/io/atomic_file.h"
#include "core/model/stylizer.h"
#include "core/model/torch_util.h"
#include "core/train/evaluation.h"

namespace styleerd::cli {

namespace {

constexpr const char* kHelp =
    "usage: styleerd eval --data DIR [--model MODEL] [options]\n"
    "\n"
    "Evaluates MODEL on the labelled clips in DIR (e.g. bandai2/test): the judges' accuracy on\n"
    "real clips (clean, with rotation noise, blurred), then per target style FMD beside the\n"
    "identity and real-vs-real floors, style and content accuracy for each alpha,\n"
    "responsiveness (first 10 frames) and foot slide. Without --model: judges and floors only.\n"
    "The judges (denoising autoencoder, style and content classifiers) are trained once on\n"
    "TRAIN_DIR and saved to JUDGES; later runs load them.\n"
    "\n"
    "  --data DIR            labelled test clips\n"
    "  --model MODEL         Style-ERD model file to evaluate\n"
    "  --out FILE            also write the tables as Markdown to FILE\n"
    "  --judges JUDGES       judges file (default: judges.model beside the default model,\n"
    "                        assets/models/ in the source tree)\n"
    "  --train-judges        train the judges even when JUDGES exists\n"
    "  --train-data DIR      clips to train the judges on (default DIR/../train)\n"
    "  --judge-epochs N      judge training epochs (default 8)\n"
    "  --judge-minutes M     stop judge training after the epoch that passes M minutes\n"
    "                        (default 5)\n"
    "  --max-per-group N     use at most N clips per (style, content) pair (default all)\n"
    "  --neutral STYLE       the neutral style (default normal)\n"
    "  --no-foot-lock        evaluate the stylizer without its foot lock\n"
    "  --threads N           LibTorch threads (default 1: the judges are small, and more\n"
    "                        threads only wait on each other on a busy machine)\n"
    "  --quiet               no progress output\n";

std::string command_line(const std::vector<std::string>& argv) {
  std::string line = "styleerd eval";
  for (const std::string& a : argv) line += " " + a;
  return line;
}

}  // namespace

int run_eval(const std::vector<std::string>& argv) {
  Args args(argv,
            {"data", "model", "out", "judges", "train-data", "judge-epochs", "judge-minutes",
             "max-per-group", "neutral", "threads"},
            {"train-judges", "no-foot-lock", "quiet"});
  if (args.has("help")) {
    std::fputs(kHelp, stdout);
    return 0;
  }
  if (!args.ok() || !args.positional().empty() || !args.has("data")) {
    std::fprintf(stderr, "styleerd eval: %s\n\n%s",
                 !args.ok()                   ? args.error().c_str()
                 : !args.positional().empty() ? "unexpected positional argument"
                                              : "--data is required",
                 kHelp);
    return 2;
  }
  std::string error;
  const std::string data_dir = *args.value("data");
  // Beside the default model (assets/models/ of the source tree), wherever eval is run from.
  const std::string judges_path = args.value_or(
      "judges",
      (std::filesystem::path(default_model_path()).parent_path() / "judges.model").string());
  const std::string train_dir = args.value_or(
      "train-data",
      (std::filesystem::path(data_dir).lexically_normal().parent_path() / "train").string());
  JudgeOptions judge_options;
  judge_options.epochs =
      static_cast<int>(args.number_or("judge-epochs", judge_options.epochs, &error));
  judge_options.max_train_seconds = 60.0 * args.number_or("judge-minutes", 5.0, &error);
  LoadOptions load_options;
  load_options.max_per_group = static_cast<int>(args.number_or("max-per-group", 0, &error));
  const int threads = static_cast<int>(args.number_or("threads", 1, &error));
  if (!error.empty()) {
    std::fprintf(stderr, "styleerd eval: %s\n", error.c_str());
    return 2;
  }
  const bool quiet = args.has("quiet");
  auto log = [quiet](const std::string& line) {
    if (!quiet) std::fprintf(stderr, "%s\n", line.c_str());
  };
  set_torch_threads(threads);

  std::unique_ptr<Stylizer> stylizer;
  if (auto model = args.value("model")) {
    auto loaded = Stylizer::load(*model);
    if (!loaded) {
      std::fprintf(stderr, "styleerd eval: %s\n", loaded.error().c_str());
      return 1;
    }
    stylizer = std::move(*loaded);
    StylizeOptions options = stylizer->options();
    options.foot_lock = !args.has("no-foot-lock");
    stylizer->set_options(options);
  }

  std::unique_ptr<Judges> judges;
  if (!args.has("train-judges") && std::filesystem::exists(judges_path)) {
    auto loaded = Judges::load(judges_path);
    if (!loaded) {
      std::fprintf(stderr, "styleerd eval: %s\n", loaded.error().c_str());
      return 1;
    }
    judges = std::move(*loaded);
    log("judges: loaded " + judges_path);
  } else {
    log("judges: training on " + train_dir);
    auto train = load_labeled_clips(train_dir, load_options);
    if (!train) {
      std::fprintf(stderr, "styleerd eval: %s\n", train.error().c_str());
      return 1;
    }
    log("judges: " + std::to_string(train->size()) + " training clips loaded");
    auto trained = Judges::train(*train, judge_options, log);
    if (!trained) {
      std::fprintf(stderr, "styleerd eval: %s\n", trained.error().c_str());
      return 1;
    }
    judges = std::move(*trained);
    if (Status saved = judges->save(judges_path); !saved) {
      std::fprintf(stderr, "styleerd eval: %s\n", saved.error().c_str());
      return 1;
    }
    log("judges: " + judges->training_summary() + "; saved to " + judges_path);
  }

  auto test = load_labeled_clips(data_dir, load_options);
  if (!test) {
    std::fprintf(stderr, "styleerd eval: %s\n", test.error().c_str());
    return 1;
  }
  log("evaluating on " + std::to_string(test->size()) + " clips from " + data_dir);

  TransferFn transfer;
  if (stylizer) {
    // Whole-clip mode: prepare each input once, then stylize for every target and alpha.
    transfer = [&stylizer, prepared = std::string()](const LabeledClip& input,
                                                     const std::string& target,
                                                     float alpha) mutable -> Result<Clip> {
      const int input_style = stylizer->find_style(input.style);
      const int content = stylizer->find_content(input.content);
      const int target_style = stylizer->find_style(target);
      if (input_style < 0 || content < 0 || target_style < 0) {
        return Error{"the model does not know style '" + input.style + "', '" + target +
                     "' or content '" + input.content + "'"};
      }
      if (prepared != input.path) {
        if (Status s = stylizer->prepare(input.model_clip, input_style, content); !s) {
          return Error{s.error()};
        }
        prepared = input.path;
      }
      StyleControl control;
      control.style_a = target_style;
      control.alpha = alpha;
      auto out = stylizer->stylize(control);
      if (!out) return Error{out.error()};
      return stylizer->last_model_clip();
    };
  }
  EvalOptions eval_options;
  eval_options.neutral_style = args.value_or("neutral", eval_options.neutral_style);
  eval_options.log = log;
  auto report = evaluate(*judges, *test, transfer, eval_options);
  if (!report) {
    std::fprintf(stderr, "styleerd eval: %s\n", report.error().c_str());
    return 1;
  }
  std::ostringstream md;
  md << "Produced by `" << command_line(argv) << "`";
  if (auto model = args.value("model")) {
    md << " (model " << *model << ", foot lock " << (args.has("no-foot-lock") ? "off" : "on")
       << ")";
  } else {
    md << " (no model: judges and floors only)";
  }
  md << ".\n\n" << format_markdown(*report);
  std::fputs(md.str().c_str(), stdout);
  if (auto out = args.value("out")) {
    if (Status s = write_file_atomically(*out, md.str()); !s) {
      std::fprintf(stderr, "styleerd eval: %s\n", s.error().c_str());
      return 1;
    }
    log("wrote " + *out);
  }
  return 0;
}

}  // namespace styleerd::cli
