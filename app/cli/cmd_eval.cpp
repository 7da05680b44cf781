// styleerd eval: judges, FMD, style and content accuracy, responsiveness and foot slide of a
// Style-ERD model on a folder of test clips (core/train/evaluation.h).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <sstream>

#include "app/cli/commands.h"
#include "app/cli/stylize_options.h"
#include "app/flags/flags.h"
#include "core/io/atomic_file.h"
#include "core/judge/motion_judges.h"
#include "core/model/stylizer.h"
#include "core/model/torch_util.h"
#include "core/pipeline/stylize_pipeline.h"
#include "core/train/evaluation.h"
#include "core/train/taught_eval.h"

namespace styleerd::cli {

namespace {

// The judges' files beside the default model (assets/models/ of the source tree), wherever
// eval is run from.
std::string beside_default_model(const char* name) {
  return (std::filesystem::path(default_model_path()).parent_path() / name).string();
}

struct EvalFlags {
  std::string data_dir, model_path, out_path;
  std::string judges_path = beside_default_model("judges.model");
  std::string motion_path = beside_default_model("motion_judges.txt");
  std::string train_dir, val_dir;  // "": beside data_dir
  bool train_judges = false, train_motion = false, foot_lock = true, follow_stride = true,
       quiet = false;
  std::vector<float> smooth;  // empty: off; else min cutoff (Hz), beta
  InputResidual input_residual = StylizeOptions{}.input_residual;
  float min_knee_bend_deg = StylizeOptions{}.min_knee_bend_deg;
  bool via_neutral = StylizeOptions{}.via_neutral;
  bool lock_own_stance = StylizeOptions{}.lock_own_stance;
  bool stylizer_path = false;  // the stylizer's own whole-clip path, not the pipeline's
  bool feet_follow_input = PipelineSettings{}.feet_follow_input;
  MotionJudgeOptions motion_options;
  JudgeOptions judge_options;
  double judge_minutes = 5.0;
  LoadOptions load_options;
  int threads = 1;
  EvalOptions eval_options;
  // --taught STYLE (taught_eval.h); the lists comma-separated.
  std::string taught_style, taught_takes;
  std::string teaching_contents = "walk,run", input_contents = "walk,run";
  std::string taught_mix;  // built-in styles to mix the taught one with, comma-separated
  std::string taught_alphas = "1,0.5";
  float taught_mix_share = 0.5f;
};

void declare_flags(CLI::App& app, EvalFlags& flags) {
  app.footer(
      "Evaluates MODEL on the labelled clips in DIR (default bandai2/val: choose by val/, measure\n"
      "test/ once at the end): the judges' accuracy on real clips (clean, with rotation noise,\n"
      "blurred), then per target style FMD beside the identity and real-vs-real floors, style\n"
      "and content accuracy for each alpha, the target style x content cells, responsiveness\n"
      "(first 10 frames) and foot slide. Without --model: judges and floors only.\n"
      "Two families of judges: the conv judges (denoising autoencoder, style and content\n"
      "classifiers; trained once on TRAIN_DIR and saved to JUDGES) and the motion judges\n"
      "(hand-made motion features, logistic regression; MOTION_JUDGES, also the stylizer's label\n"
      "detector). Every accuracy is given by both; the headline is the lower of the two.");
  app.add_option("--data", flags.data_dir,
                 "labelled clips (default: $STYLEERD_SHARED_DATA/bandai2/val, else\n"
                 "../shared/data/bandai2/val beside the source tree)")
      ->type_name("DIR");
  app.add_option("--model", flags.model_path, "Style-ERD model file to evaluate")
      ->type_name("MODEL");
  app.add_option("--out", flags.out_path, "also write the tables as Markdown to FILE")
      ->type_name("FILE");
  app.add_option("--judges", flags.judges_path,
                 "judges file (default: judges.model beside the default model,\n"
                 "assets/models/ in the source tree)")
      ->type_name("JUDGES");
  app.add_flag("--train-judges", flags.train_judges, "train the judges even when JUDGES exists");
  app.add_option("--motion-judges", flags.motion_path,
                 "motion judges file (default: motion_judges.txt beside the\n"
                 "default model)")
      ->type_name("F");
  app.add_flag("--train-motion-judges", flags.train_motion,
               "train the motion judges on TRAIN_DIR, calibrate them on VAL_DIR\n"
               "and save them to F (also done when F does not exist)");
  app.add_option("--val-data", flags.val_dir,
                 "held-out clips for the motion judges' calibration (default\n"
                 "DIR/../val)")
      ->type_name("DIR");
  app.add_option("--seed", flags.motion_options.seed, "the motion judges' augmentation seed")
      ->type_name("N")
      ->check(flags::whole_number_in({0, 4294967295.0}))
      ->capture_default_str();
  app.add_option("--train-data", flags.train_dir,
                 "clips to train the judges on (default DIR/../train)")
      ->type_name("DIR");
  app.add_option("--judge-epochs", flags.judge_options.epochs, "judge training epochs")
      ->type_name("N")
      ->check(flags::whole_number_in({1, 100000}))
      ->capture_default_str();
  app.add_option("--judge-minutes", flags.judge_minutes,
                 "stop judge training after the epoch that passes M minutes")
      ->type_name("M")
      ->check(flags::number_in({0, 1e6, true}))
      ->capture_default_str();
  app.add_option("--max-per-group", flags.load_options.max_per_group,
                 "use at most N clips per (style, content) pair (default all)")
      ->type_name("N")
      ->check(flags::whole_number_in({0, 1e9}));
  app.add_option("--neutral", flags.eval_options.neutral_style, "the neutral style")
      ->type_name("STYLE")
      ->capture_default_str();
  CLI::Option* no_lock = app.add_flag_callback(
      "--no-foot-lock", [&flags] { flags.foot_lock = false; },
      "evaluate the stylizer without its foot lock");
  app.add_option("--smooth", flags.smooth,
                 "filter the output's rotations with the 1-euro filter: the cutoff\n"
                 "of a still joint (Hz) and beta (Hz per unit of speed)")
      ->type_name("HZ BETA")
      ->expected(2)
      ->check(flags::number_in({0, 1000}));
  app.add_flag_callback(
      "--keep-pace", [&flags] { flags.follow_stride = false; },
      "evaluate the stylizer with the input's root speed (not its legs' pace)");
  add_residual_option(app, flags.input_residual,
                      "the input's own detail in the output (fade, full, off: stylizer.h)");
  add_knee_option(app, flags.min_knee_bend_deg);
  add_direct_option(app, flags.via_neutral);
  add_stance_option(app, flags.lock_own_stance, no_lock);
  CLI::Option* follow = add_follow_option(app, flags.feet_follow_input)->excludes(no_lock);
  app.add_flag("--stylizer-path", flags.stylizer_path,
               "make the transfers by the stylizer's own whole-clip path (its foot lock holds\n"
               "each planted foot where it lands, on the model skeleton, without a floor)\n"
               "instead of the path of `styleerd stylize` and the editor (the lock on the\n"
               "input's skeleton, above the input's floor)")
      ->excludes(follow);
  app.add_option("--mix-share", flags.eval_options.mix_share,
                 "the second style's share in the mixing table's pairs")
      ->type_name("S")
      ->check(flags::number_in({0, 1, true, true}))
      ->capture_default_str();
  app.add_option("--threads", flags.threads,
                 "LibTorch threads (the judges are small, and more threads only\n"
                 "wait on each other on a busy machine)")
      ->type_name("N")
      ->check(flags::whole_number_in({1, 1024}))
      ->capture_default_str();
  app.add_flag("--quiet", flags.quiet, "no progress output");

  CLI::Option* taught =
      app.add_option("--taught", flags.taught_style,
                     "evaluate this taught style (styleerd teach) instead: a style\n"
                     "judge (motion features) trained on the --taught-takes of\n"
                     "STYLE against their neutral takes, leaving out the teaching\n"
                     "clips' contents, judges DIR's neutral inputs transferred to\n"
                     "STYLE: the share read as STYLE, the content kept (conv\n"
                     "judge), FMD")
          ->type_name("STYLE")
          ->group("a taught style")
          ->needs(app.get_option("--model"));
  CLI::Option* takes = app.add_option("--taught-takes", flags.taught_takes,
                                      "real takes of STYLE and neutral takes of the same actors\n"
                                      "(e.g. bandai1/styles)")
                           ->type_name("DIR")
                           ->group("a taught style")
                           ->needs(taught);
  taught->needs(takes);
  app.add_option("--teaching-contents", flags.teaching_contents,
                 "contents of the teaching clips, comma-separated: no take of\n"
                 "them trains the judge")
      ->type_name("L")
      ->group("a taught style")
      ->needs(taught)
      ->capture_default_str();
  app.add_option("--taught-mix", flags.taught_mix,
                 "also mix STYLE with each of these built-in styles (comma-\n"
                 "separated), read by STYLE's judge and by the motion judges")
      ->type_name("L")
      ->group("a taught style")
      ->needs(taught);
  app.add_option("--taught-alphas", flags.taught_alphas,
                 "intensities to judge STYLE at, comma-separated, each in [0, 2]")
      ->type_name("L")
      ->group("a taught style")
      ->needs(taught)
      ->capture_default_str();
  app.add_option("--taught-mix-share", flags.taught_mix_share,
                 "the built-in style's share of the mix")
      ->type_name("S")
      ->group("a taught style")
      ->needs(taught)
      ->check(flags::number_in({0, 1}))
      ->capture_default_str();
  app.add_option("--input-contents", flags.input_contents,
                 "contents of the neutral inputs transferred, comma-separated\n"
                 "(empty: every content)")
      ->type_name("L")
      ->group("a taught style")
      ->needs(taught)
      ->capture_default_str();
}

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

// How the transfers are made: by default as `styleerd stylize` and the editor make them
// (StylizePipeline: the pace, the foot lock on the input's own skeleton with the floor and
// the settings of PipelineSettings), else (--stylizer-path) by the stylizer's own whole-clip
// path, whose foot lock runs on the model skeleton without a floor.
struct EvalStylizer {
  Stylizer* stylizer = nullptr;
  std::unique_ptr<StylizePipeline> pipeline;  // null: the stylizer's own path
  PipelineSettings settings;                  // all but the curve
  std::string prepared;                       // the input the stylizer (or pipeline) holds
};

// Whole-clip mode: prepare each input once, then stylize for every target and alpha.
// `run.prepared` names the input prepared last; the transfer functions of one EvalStylizer
// share it.
Result<Clip> stylize_input(EvalStylizer& run, const LabeledClip& input, const std::string& target,
                           const std::string& mix_with, float alpha, float mix) {
  Stylizer& stylizer = *run.stylizer;
  std::string& prepared = run.prepared;
  const int input_style = stylizer.find_style(input.style);
  const int content = stylizer.find_content(input.content);
  const int target_style = stylizer.find_style(target);
  const int style_b = mix_with.empty() ? -1 : stylizer.find_style(mix_with);
  if (input_style < 0 || content < 0 || target_style < 0 || (!mix_with.empty() && style_b < 0)) {
    return Error{"the model does not know style '" + input.style + "', '" + target +
                 (mix_with.empty() ? "" : "', '" + mix_with) + "' or content '" + input.content +
                 "'"};
  }
  if (prepared != input.path) {
    prepared.clear();
    if (run.pipeline) {
      LabelRequest labels;
      labels.style = input_style;
      labels.content = content;
      if (Status s = run.pipeline->prepare(input.model_clip, labels); !s) return Error{s.error()};
    } else if (Status s = stylizer.prepare(input.model_clip, input_style, content); !s) {
      return Error{s.error()};
    }
    prepared = input.path;
  }
  StyleControl control;
  control.style_a = target_style;
  control.alpha = alpha;
  control.style_b = style_b;
  control.mix = style_b < 0 ? 0.0f : mix;
  if (run.pipeline) {
    // The input is on the model skeleton, so the result is too, at the input's rate.
    PipelineSettings settings = run.settings;
    settings.curve = StyleCurve::constant(control);
    return run.pipeline->run(settings);
  }
  auto out = stylizer.stylize(control);
  if (!out) return Error{out.error()};
  return stylizer.last_model_clip();
}

TransferFn transfer_with(std::shared_ptr<EvalStylizer> run) {
  if (!run || run->stylizer == nullptr) return {};
  return [run](const LabeledClip& input, const std::string& target, float alpha) -> Result<Clip> {
    return stylize_input(*run, input, target, "", alpha, 0.0f);
  };
}

MixTransferFn mix_transfer_with(std::shared_ptr<EvalStylizer> run) {
  if (!run || run->stylizer == nullptr) return {};
  return [run](const LabeledClip& input, const std::string& a, const std::string& b,
               float mix) -> Result<Clip> { return stylize_input(*run, input, a, b, 1.0f, mix); };
}

// The transfers of `stylizer` as the flags ask (one preparation shared by the transfers and
// the mixes, which run per input in turn).
std::shared_ptr<EvalStylizer> eval_stylizer(Stylizer* stylizer, const EvalFlags& flags) {
  auto run = std::make_shared<EvalStylizer>();
  run->stylizer = stylizer;
  if (stylizer == nullptr || flags.stylizer_path) return run;
  run->pipeline = std::make_unique<StylizePipeline>(*stylizer);
  PipelineSettings& s = run->settings;
  s.foot_lock = flags.foot_lock;
  s.min_knee_bend_deg = flags.min_knee_bend_deg;
  s.follow_stride = flags.follow_stride;
  s.input_residual = flags.input_residual;
  s.via_neutral = flags.via_neutral;
  s.lock_own_stance = flags.lock_own_stance;
  s.feet_follow_input = flags.feet_follow_input;
  if (!flags.smooth.empty()) {
    s.smooth_output = true;
    s.smoothing.min_cutoff_hz = flags.smooth[0];
    s.smoothing.beta = flags.smooth[1];
  }
  return run;
}

// Prints the report's Markdown and, with --out, writes it there too (atomically).
int print_report(const std::string& markdown, const EvalFlags& flags,
                 const std::function<void(const std::string&)>& log) {
  std::fputs(markdown.c_str(), stdout);
  if (const std::string& out = flags.out_path; !out.empty()) {
    if (Status s = write_file_atomically(out, markdown); !s) {
      std::fprintf(stderr, "styleerd eval: %s\n", s.error().c_str());
      return 1;
    }
    log("wrote " + out);
  }
  return 0;
}

// `styleerd eval --taught STYLE`: taught_eval.h. The flags' declarations make sure --model and
// --taught-takes are given.
int run_taught_eval(const EvalFlags& flags, const Judges& judges, Stylizer& stylizer,
                    const std::string& data_dir, const std::function<void(const std::string&)>& log,
                    const std::string& command) {
  const std::string& style = flags.taught_style;
  if (stylizer.find_style(style) < 0) {
    std::fprintf(stderr, "styleerd eval: %s has no style '%s'\n", flags.model_path.c_str(),
                 style.c_str());
    return 1;
  }
  TaughtEvalOptions options;
  options.style = style;
  options.neutral_style = flags.eval_options.neutral_style;
  options.teaching_contents = split_list(flags.teaching_contents);
  options.input_contents = split_list(flags.input_contents);
  options.log = log;
  options.alphas.clear();
  for (const std::string& a : split_list(flags.taught_alphas)) {
    char* end = nullptr;
    const float alpha = std::strtof(a.c_str(), &end);
    if (end == a.c_str() || *end != '\0' || !(alpha >= 0.0f && alpha <= 2.0f)) {
      std::fprintf(stderr, "styleerd eval: --taught-alphas: '%s' is not a number in [0, 2]\n",
                   a.c_str());
      return 2;
    }
    options.alphas.push_back(alpha);
  }
  options.mix_with = split_list(flags.taught_mix);
  options.mix = flags.taught_mix_share;
  std::optional<MotionJudges> builtin;
  if (!options.mix_with.empty()) {
    Result<MotionJudges> loaded = MotionJudges::load(flags.motion_path);
    if (!loaded) {
      std::fprintf(stderr,
                   "styleerd eval: %s (the motion judges read the built-in styles of a mix)\n",
                   loaded.error().c_str());
      return 1;
    }
    builtin = std::move(loaded).value();
    log("motion judges: loaded " + flags.motion_path);
    options.builtin_judges = &*builtin;
  }
  const std::shared_ptr<EvalStylizer> run = eval_stylizer(&stylizer, flags);
  options.mix_transfer = mix_transfer_with(run);
  auto takes = load_labeled_clips(flags.taught_takes, flags.load_options);
  if (!takes) {
    std::fprintf(stderr, "styleerd eval: %s\n", takes.error().c_str());
    return 1;
  }
  // The takes on the model skeleton as stylize maps them (the transfers' skeleton), so the
  // judge does not tell the actors' proportions apart instead of the style.
  for (LabeledClip& take : *takes) {
    if (Status s = stylizer.prepare(take.model_clip, stylizer.neutral_style(), 0); !s) {
      std::fprintf(stderr, "styleerd eval: %s: %s\n", take.path.c_str(), s.error().c_str());
      return 1;
    }
    take.model_clip = stylizer.prepared_model_clip();
    Result<ClipFeatures> features = extract_features(take.model_clip);
    if (!features) {
      std::fprintf(stderr, "styleerd eval: %s: %s\n", take.path.c_str(), features.error().c_str());
      return 1;
    }
    take.features = std::move(features).value();
  }
  auto inputs = load_labeled_clips(data_dir, flags.load_options);
  if (!inputs) {
    std::fprintf(stderr, "styleerd eval: %s\n", inputs.error().c_str());
    return 1;
  }
  auto report = evaluate_taught_style(*takes, *inputs, judges, transfer_with(run), options);
  if (!report) {
    std::fprintf(stderr, "styleerd eval: %s\n", report.error().c_str());
    return 1;
  }
  std::ostringstream md;
  md << "Produced by `" << command << "` (model " << flags.model_path << ", inputs " << data_dir
     << ").\n\n"
     << format_taught_markdown(*report);
  return print_report(md.str(), flags, log);
}

int run_eval(EvalFlags& flags, const std::vector<std::string>& argv) {
  const std::string data_dir = flags.data_dir.empty() ? default_val_dir() : flags.data_dir;
  const std::filesystem::path data_parent =
      std::filesystem::path(data_dir).lexically_normal().parent_path();
  const std::string& judges_path = flags.judges_path;
  const std::string train_dir =
      flags.train_dir.empty() ? (data_parent / "train").string() : flags.train_dir;
  const std::string val_dir =
      flags.val_dir.empty() ? (data_parent / "val").string() : flags.val_dir;
  const std::string& motion_path = flags.motion_path;
  const MotionJudgeOptions& motion_options = flags.motion_options;
  JudgeOptions judge_options = flags.judge_options;
  judge_options.max_train_seconds = 60.0 * flags.judge_minutes;
  const LoadOptions& load_options = flags.load_options;
  const int threads = flags.threads;
  const bool quiet = flags.quiet;
  auto log = [quiet](const std::string& line) {
    if (!quiet) std::fprintf(stderr, "%s\n", line.c_str());
  };
  set_torch_threads(threads);

  std::unique_ptr<Stylizer> stylizer;
  if (!flags.model_path.empty()) {
    auto loaded = Stylizer::load(flags.model_path);
    if (!loaded) {
      std::fprintf(stderr, "styleerd eval: %s\n", loaded.error().c_str());
      return 1;
    }
    stylizer = std::move(*loaded);
    StylizeOptions options = stylizer->options();
    options.foot_lock = flags.foot_lock;
    options.min_knee_bend_deg = flags.min_knee_bend_deg;
    options.follow_stride = flags.follow_stride;
    options.via_neutral = flags.via_neutral;
    options.lock_own_stance = flags.lock_own_stance;
    options.input_residual = flags.input_residual;
    if (!flags.smooth.empty()) {
      options.smooth_output = true;
      options.smoothing.min_cutoff_hz = flags.smooth[0];
      options.smoothing.beta = flags.smooth[1];
    }
    stylizer->set_options(options);
  }

  std::unique_ptr<Judges> judges;
  if (!flags.train_judges && std::filesystem::exists(judges_path)) {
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

  if (!flags.taught_style.empty()) {
    return run_taught_eval(flags, *judges, *stylizer, data_dir, log, command_line(argv));
  }

  std::optional<MotionJudges> motion;
  if (!flags.train_motion && std::filesystem::exists(motion_path)) {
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

  // One preparation shared by the transfers and the mixes (both run per input in turn).
  const std::shared_ptr<EvalStylizer> run = eval_stylizer(stylizer.get(), flags);
  const TransferFn transfer = transfer_with(run);
  EvalOptions eval_options = flags.eval_options;
  eval_options.log = log;
  eval_options.motion_judges = &*motion;
  eval_options.mix_transfer = mix_transfer_with(run);
  auto report = evaluate(*judges, *test, transfer, eval_options);
  if (!report) {
    std::fprintf(stderr, "styleerd eval: %s\n", report.error().c_str());
    return 1;
  }
  std::ostringstream md;
  md << "Produced by `" << command_line(argv) << "`";
  if (!flags.model_path.empty()) {
    const std::string held =
        flags.stylizer_path ? "held where they land, on the model skeleton (the stylizer's path)"
        : flags.feet_follow_input
            ? "following the input's, on its skeleton"
            : "held where they land, on the input's skeleton (stylize's path)";
    md << " (model " << flags.model_path << ", foot lock "
       << (flags.foot_lock ? "on, feet " + held + ", knees bent at least " +
                                 std::to_string(std::lround(flags.min_knee_bend_deg)) +
                                 " degrees or their own bend" +
                                 (flags.lock_own_stance ? ", let go where the output's stance ends"
                                                        : ", held for the input's whole contact")
                           : std::string("off"))
       << ", pace " << (flags.follow_stride ? "from the stride" : "the input's")
       << ", input residual " << input_residual_name(flags.input_residual) << ", style to style "
       << (flags.via_neutral ? "through neutral" : "direct") << ")";
  } else {
    md << " (no model: judges and floors only)";
  }
  md << ".\n\n" << format_markdown(*report);
  return print_report(md.str(), flags, log);
}

}  // namespace

CommandRun eval_command(CLI::App& app) {
  auto flags = std::make_shared<EvalFlags>();
  declare_flags(app, *flags);
  return [flags](const std::vector<std::string>& args, const CliContext&) {
    return run_eval(*flags, args);
  };
}

}  // namespace styleerd::cli
