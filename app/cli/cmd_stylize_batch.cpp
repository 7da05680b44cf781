// styleerd stylize DIR_OR_FILES... -o OUT_DIR --style S: many takes at once, one thread per
// core, every thread a Stylizer and a StylizePipeline on one shared StylizerModel.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "app/cli/motion_options.h"
#include "app/cli/stylize_options.h"
#include "core/model/stylizer_model.h"
#include "core/pipeline/batch_plan.h"
#include "core/pipeline/batch_runner.h"

namespace styleerd::cli {

namespace {

namespace fs = std::filesystem;

// One input stylized into its output; `line` is what the command prints for it.
Status stylize_item(const BatchItem& item, const StylizeFlags& flags, Stylizer& stylizer,
                    StylizePipeline& pipeline, std::string& line) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::string> warnings;
  ReadOptions read_options = flags.read_options;
  read_options.warnings = &warnings;
  Result<Clip> input = read_motion(item.input, read_options);
  for (const std::string& w : warnings) line += "warning: " + w + "\n";
  if (!input) return Error{input.error()};
  if (const std::string none = missing_animation(*input, item.input); !none.empty())
    return Error{none};
  LabelRequest labels = flags.labels;
  labels.file_name = item.input;
  if (Status s = pipeline.prepare(*input, labels, flags.map ? &*flags.map : nullptr); !s) return s;
  const InputLabels chosen = pipeline.labels();
  Result<Clip> result = pipeline.run({.curve = flags.curve,
                                      .online = flags.online,
                                      .foot_lock = flags.foot_lock,
                                      .min_knee_bend_deg = flags.min_knee_bend_deg,
                                      .follow_stride = flags.follow_stride,
                                      .input_residual = flags.input_residual,
                                      .via_neutral = flags.via_neutral,
                                      .lock_own_stance = flags.lock_own_stance,
                                      .feet_follow_input = flags.feet_follow_input,
                                      .smooth_output = flags.smooth_output});
  pipeline.release();
  *input = Clip{};
  if (!result) return Error{result.error()};
  std::error_code ec;
  const fs::path folder = fs::path(item.output).parent_path();
  if (!folder.empty() && !fs::is_directory(folder, ec) && !fs::create_directories(folder, ec)) {
    return Error{folder.string() + ": cannot create the folder: " + ec.message()};
  }
  if (Status s = write_motion(*result, item.output); !s) return s;
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  char text[160];
  std::snprintf(text, sizeof text, ": from %s %s, %d frames at %g fps, %.2f s",
                stylizer.styles()[chosen.style].c_str(),
                stylizer.contents()[chosen.content].c_str(), result->num_frames(), result->fps,
                seconds);
  line += "ok     " + item.input + " -> " + item.output + text;
  return Status::Ok();
}

}  // namespace

int run_stylize_batch(StylizeFlags flags, const CliContext& context) {
  if (!flags.save_map_path.empty()) {
    return stylize_usage_error("--save-map writes the map of one input; give one input file");
  }
  // --ext and --jobs were checked when parsing.
  const std::string ext = flags.ext.empty() ? "" : *parse_motion_extension(flags.ext);
  const int threads = flags.jobs > 0 ? flags.jobs : default_batch_threads();
  const std::string& out_dir = flags.output;
  Result<std::vector<BatchSource>> sources = expand_batch_inputs(flags.inputs, flags.recursive);
  if (!sources) {
    std::fprintf(stderr, "styleerd stylize: %s\n", sources.error().c_str());
    return 1;
  }
  Result<std::vector<BatchItem>> items = plan_batch_outputs(*sources, out_dir, ext);
  if (!items) {
    std::fprintf(stderr, "styleerd stylize: %s\n", items.error().c_str());
    return 1;
  }

  Result<std::shared_ptr<const StylizerModel>> model = StylizerModel::load(flags.model_path);
  if (!model) {
    std::fprintf(stderr, "styleerd stylize: %s\n", model.error().c_str());
    return 1;
  }
  {
    // The names the flags give are checked once, before any thread starts.
    Stylizer probe(*model);
    if (int code = parse_model_flags(probe, flags); code != 0) return code;
  }
  std::error_code ec;
  if (!fs::is_directory(out_dir, ec) && !fs::create_directories(out_dir, ec)) {
    std::fprintf(stderr, "styleerd stylize: %s: cannot create the folder: %s\n", out_dir.c_str(),
                 ec.message().c_str());
    return 1;
  }
  const LabelDetector detector = detector_beside(flags.model_path);
  std::vector<std::string> lines(items->size());

  const auto start = std::chrono::steady_clock::now();
  auto make_work = [&]() -> BatchWork {
    // Each thread's stream on the shared model; what they share is read-only.
    auto stylizer = std::make_shared<Stylizer>(*model);
    std::string error = use_torch_if_asked(flags, context, *stylizer);
    if (!error.empty()) {
      return [error](size_t) -> Status { return Error{error}; };
    }
    StylizeOptions options = stylizer->options();
    options.hinges = flags.hinges;
    options.canonical_rest = !flags.model_rest;
    stylizer->set_options(options);
    auto pipeline = std::make_shared<StylizePipeline>(*stylizer, detector);
    return [&, stylizer, pipeline](size_t i) -> Status {
      return stylize_item((*items)[i], flags, *stylizer, *pipeline, lines[i]);
    };
  };
  auto done = [&](size_t i, const Status& status) {
    const BatchItem& item = (*items)[i];
    if (status) {
      std::printf("%s\n", lines[i].c_str());
      std::fflush(stdout);
    } else {
      // The message names the file; the line starts with it too, for grep.
      std::fprintf(stderr, "%sfailed %s: %s\n", lines[i].c_str(), item.input.c_str(),
                   status.error().c_str());
      std::fflush(stderr);
    }
  };
  const BatchCounts counts = run_batch(items->size(), threads, make_work, done);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const int used = static_cast<int>(std::min<size_t>(static_cast<size_t>(threads), items->size()));
  std::printf("%zu written, %zu failed, %.2f s, %.2f takes/s (%d thread%s, %s, %s)\n",
              counts.done - counts.failed, counts.failed, seconds,
              seconds > 0 ? static_cast<double>(counts.done) / seconds : 0.0, used,
              used == 1 ? "" : "s", flags.online ? "online" : "whole clip",
              flags.torch ? "LibTorch" : "fast path");
  return counts.failed > 0 ? 1 : 0;
}

}  // namespace styleerd::cli
