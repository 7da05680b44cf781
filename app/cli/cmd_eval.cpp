// styleerd eval: judges, FMD, style and content accuracy, responsiveness and foot slide of a
// Style-ERD model on a folder of test clips (core/train/evaluation.h).
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <sstream>

#include "app/cli/cli_args.h"
#include "app/cli/commands.h"
#include "core/io/atomic_file.h"
#include "core/judge/motion_judges.h"
#include "core/model/stylizer.h"
#include "core/model/torch_util.h"
#include "core/train/evaluation.h"
#include "core/train/taught_eval.h"

namespace styleerd::cli {

namespace {

constexpr const char* kHelp =
    "usage: styleerd eval [--data DIR] [--model MODEL] [options]\n"
    "\n"
    "Evaluates MODEL on the labelled clips in DIR (default bandai2/val: choose by val/, measure\n"
    "test/ once at the end): the judges' accuracy on real clips (clean, with rotation noise,\n"
    "blurred), then per target style FMD beside the identity and real-vs-real floors, style\n"
    "and content accuracy for each alpha, the target style x content cells, responsiveness\n"
    "(first 10 frames) and foot slide. Without --model: judges and floors only.\n"
    "Two families of judges: the conv judges (denoising autoencoder, style and content\n"
    "classifiers; trained once on TRAIN_DIR and saved to JUDGES) and the motion judges\n"
    "(hand-made motion features, logistic regression; MOTION_JUDGES, also the stylizer's label\n"
    "detector). Every accuracy is given by both; the headline is the lower of the two.\n"
    "\n"
    "  --data DIR            labelled clips (default: $STYLEERD_SHARED_DATA/bandai2/val, else\n"
    "                        ../shared/data/bandai2/val beside the source tree)\n"
    "  --model MODEL         Style-ERD model file to evaluate\n"
    "  --out FILE            also write the tables as Markdown to FILE\n"
    "  --judges JUDGES       judges file (default: judges.model beside the default model,\n"
    "                        assets/models/ in the source tree)\n"
    "  --train-judges        train the judges even when JUDGES exists\n"
    "  --motion-judges F     motion judges file (default: motion_judges.txt beside the\n"
    "                        default model)\n"
    "  --train-motion-judges train the motion judges on TRAIN_DIR, calibrate them on VAL_DIR\n"
    "                        and save them to F (also done when F does not exist)\n"
    "  --val-data DIR        held-out clips for the motion judges' calibration (default\n"
    "                        DIR/../val)\n"
    "  --seed N              the motion judges' augmentation seed (default 1)\n"
    "  --train-data DIR      clips to train the judges on (default DIR/../train)\n"
    "  --judge-epochs N      judge training epochs (default 8)\n"
    "  --judge-minutes M     stop judge training after the epoch that passes M minutes\n"
    "                        (default 5)\n"
    "  --max-per-group N     use at most N clips per (style, content) pair (default all)\n"
    "  --neutral STYLE       the neutral style (default normal)\n"
    "  --no-foot-lock        evaluate the stylizer without its foot lock\n"
    "  --threads N           LibTorch threads (default 1: the judges are small, and more\n"
    "                        threads only wait on each other on a busy machine)\n"
    "  --quiet               no progress output\n"
    "\n"
    "A taught style (styleerd teach): --taught STYLE --model TAUGHT --taught-takes DIR trains\n"
    "a style judge (motion features) on DIR's takes of STYLE against its neutral takes,\n"
    "leaving out the teaching clips' contents, and judges the neutral inputs of DIR (--data)\n"
    "transferred to STYLE: the share read as STYLE, the content kept (conv judge), FMD.\n"
    "  --taught STYLE        the taught style\n"
    "  --taught-takes DIR    real takes of STYLE and neutral takes of the same actors\n"
    "                        (e.g. bandai1/styles)\n"
    "  --teaching-contents L contents of the teaching clips, comma-separated (default\n"
    "                        walk,run): no take of them trains the judge\n"
    "  --input-contents L    contents of the neutral inputs transferred (default walk,run)\n";

// bandai2/val of the shared data: $STYLEERD_SHARED_DATA, else ../shared/data beside the
// source tree (the default model's assets/models/ is in it).
std::string default_val_dir() {
  if (const char* env = std::getenv("STYLEERD_SHARED_DATA"); env && *env) {
    return (std::filesystem::path(env) / "bandai2" / "val").string();
  }
  const std::filesystem::path root =
      std::filesystem::path(default_model_path()).parent_path().parent_path().parent_path();
  return (root.parent_path() / "shared" / "data" / "bandai2" / "val").lexically_normal().string();
}

// Trains the motion judges on train_dir, calibrated on val_dir, and saves them to `path`.
Result<MotionJudges> train_motion_judges(const std::string& train_dir, const std::string& val_dir,
                                         const LoadOptions& load, const MotionJudgeOptions& options,
                                         const std::string& path,
                                         const std::function<void(const std::string&)>& log) {
  log("motion judges: training on " + train_dir + ", calibrating on " + val_dir);
  auto train = load_labeled_clips(train_dir, load);
  if (!train) return Error{train.error()};
  auto held = load_labeled_clips(val_dir, load);
  if (!held) return Error{held.error()};
  auto takes = [](const std::vector<LabeledClip>& clips) {
    std::vector<JudgeTake> out;
    for (const LabeledClip& c : clips) out.push_back({&c.model_clip, c.style, c.content});
    return out;
  };
  log("motion judges: " + std::to_string(train->size()) + " training and " +
      std::to_string(held->size()) + " held-out clips loaded");
  Result<MotionJudges> judges = MotionJudges::train(takes(*train), takes(*held), options, log);
  if (!judges) return Error{judges.error()};
  if (Status s = judges->save(path); !s) return Error{s.error()};
  log("motion judges: saved to " + path);
  return judges;
}

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

std::string command_line(const std::vector<std::string>& argv) {
  std::string line = "styleerd eval";
  for (const std::string& a : argv) line += " " + a;
  return line;
}

// Whole-clip mode: prepare each input once, then stylize for every target and alpha. Empty
// without a stylizer.
TransferFn transfer_with(Stylizer* stylizer) {
  if (stylizer == nullptr) return {};
  return [stylizer, prepared = std::string()](const LabeledClip& input, const std::string& target,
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

// Prints the report's Markdown and, with --out, writes it there too (atomically).
int print_report(const std::string& markdown, const Args& args,
                 const std::function<void(const std::string&)>& log) {
  std::fputs(markdown.c_str(), stdout);
  if (auto out = args.value("out")) {
    if (Status s = write_file_atomically(*out, markdown); !s) {
      std::fprintf(stderr, "styleerd eval: %s\n", s.error().c_str());
      return 1;
    }
    log("wrote " + *out);
  }
  return 0;
}

// `styleerd eval --taught STYLE`: taught_eval.h.
int run_taught_eval(const Args& args, const std::string& style, const Judges& judges,
                    Stylizer* stylizer, const std::string& data_dir, const LoadOptions& load,
                    const std::function<void(const std::string&)>& log,
                    const std::string& command) {
  if (stylizer == nullptr || !args.has("taught-takes")) {
    std::fprintf(stderr, "styleerd eval: --taught needs --model and --taught-takes\n");
    return 2;
  }
  if (stylizer->find_style(style) < 0) {
    std::fprintf(stderr, "styleerd eval: %s has no style '%s'\n", args.value("model")->c_str(),
                 style.c_str());
    return 1;
  }
  TaughtEvalOptions options;
  options.style = style;
  options.neutral_style = args.value_or("neutral", options.neutral_style);
  if (auto l = args.value("teaching-contents")) options.teaching_contents = split_list(*l);
  if (auto l = args.value("input-contents")) options.input_contents = split_list(*l);
  options.log = log;
  auto takes = load_labeled_clips(*args.value("taught-takes"), load);
  if (!takes) {
    std::fprintf(stderr, "styleerd eval: %s\n", takes.error().c_str());
    return 1;
  }
  // The takes on the model skeleton as stylize maps them (the transfers' skeleton), so the
  // judge does not tell the actors' proportions apart instead of the style.
  for (LabeledClip& take : *takes) {
    if (Status s = stylizer->prepare(take.model_clip, stylizer->neutral_style(), 0); !s) {
      std::fprintf(stderr, "styleerd eval: %s: %s\n", take.path.c_str(), s.error().c_str());
      return 1;
    }
    take.model_clip = stylizer->prepared_model_clip();
    Result<ClipFeatures> features = extract_features(take.model_clip);
    if (!features) {
      std::fprintf(stderr, "styleerd eval: %s: %s\n", take.path.c_str(), features.error().c_str());
      return 1;
    }
    take.features = std::move(features).value();
  }
  auto inputs = load_labeled_clips(data_dir, load);
  if (!inputs) {
    std::fprintf(stderr, "styleerd eval: %s\n", inputs.error().c_str());
    return 1;
  }
  auto report = evaluate_taught_style(*takes, *inputs, judges, transfer_with(stylizer), options);
  if (!report) {
    std::fprintf(stderr, "styleerd eval: %s\n", report.error().c_str());
    return 1;
  }
  std::ostringstream md;
  md << "Produced by `" << command << "` (model " << *args.value("model") << ", inputs " << data_dir
     << ").\n\n"
     << format_taught_markdown(*report);
  return print_report(md.str(), args, log);
}

}  // namespace

int run_eval(const std::vector<std::string>& argv, const CliContext& /*context*/) {
  Args args(argv,
            {"data", "model", "out", "judges", "train-data", "judge-epochs", "judge-minutes",
             "max-per-group", "neutral", "threads", "motion-judges", "val-data", "seed", "taught",
             "taught-takes", "teaching-contents", "input-contents"},
            {"train-judges", "no-foot-lock", "quiet", "train-motion-judges"});
  if (args.has("help")) {
    std::fputs(kHelp, stdout);
    return 0;
  }
  if (!args.ok() || !args.positional().empty()) {
    std::fprintf(stderr, "styleerd eval: %s\n\n%s",
                 !args.ok() ? args.error().c_str() : "unexpected positional argument", kHelp);
    return 2;
  }
  std::string error;
  const std::string data_dir = args.value_or("data", default_val_dir());
  // Beside the default model (assets/models/ of the source tree), wherever eval is run from.
  const std::string judges_path = args.value_or(
      "judges",
      (std::filesystem::path(default_model_path()).parent_path() / "judges.model").string());
  const std::string train_dir = args.value_or(
      "train-data",
      (std::filesystem::path(data_dir).lexically_normal().parent_path() / "train").string());
  const std::string val_dir = args.value_or(
      "val-data",
      (std::filesystem::path(data_dir).lexically_normal().parent_path() / "val").string());
  const std::string motion_path = args.value_or(
      "motion-judges",
      (std::filesystem::path(default_model_path()).parent_path() / "motion_judges.txt").string());
  MotionJudgeOptions motion_options;
  motion_options.seed = static_cast<uint32_t>(args.number_or("seed", 1, &error));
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

  if (auto taught = args.value("taught")) {
    return run_taught_eval(args, *taught, *judges, stylizer.get(), data_dir, load_options, log,
                           command_line(argv));
  }

  std::optional<MotionJudges> motion;
  if (!args.has("train-motion-judges") && std::filesystem::exists(motion_path)) {
    Result<MotionJudges> loaded = MotionJudges::load(motion_path);
    if (!loaded) {
      std::fprintf(stderr, "styleerd eval: %s\n", loaded.error().c_str());
      return 1;
    }
    motion = std::move(loaded).value();
    log("motion judges: loaded " + motion_path);
  } else {
    Result<MotionJudges> trained =
        train_motion_judges(train_dir, val_dir, load_options, motion_options, motion_path, log);
    if (!trained) {
      std::fprintf(stderr, "styleerd eval: %s\n", trained.error().c_str());
      return 1;
    }
    motion = std::move(trained).value();
  }

  auto test = load_labeled_clips(data_dir, load_options);
  if (!test) {
    std::fprintf(stderr, "styleerd eval: %s\n", test.error().c_str());
    return 1;
  }
  log("evaluating on " + std::to_string(test->size()) + " clips from " + data_dir);

  const TransferFn transfer = transfer_with(stylizer.get());
  EvalOptions eval_options;
  eval_options.neutral_style = args.value_or("neutral", eval_options.neutral_style);
  eval_options.log = log;
  eval_options.motion_judges = &*motion;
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
  return print_report(md.str(), args, log);
}

}  // namespace styleerd::cli
