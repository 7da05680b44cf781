// styleerd stylize IN -o OUT --style S: the Style-ERD transfer of one motion file; with
// several inputs, a folder or -o a folder, the batch form (cmd_stylize_batch.cpp).
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>

#include "app/cli/cli_args.h"
#include "app/cli/commands.h"
#include "app/cli/motion_options.h"
#include "app/cli/stylize_options.h"
#include "core/io/joint_map_file.h"
#include "core/io/motion_file.h"
#include "core/model/stylizer.h"
#include "core/pipeline/label_detector.h"
#include "core/pipeline/stylize_pipeline.h"

namespace styleerd::cli {

const char* const kStylizeHelp =
    "usage: styleerd stylize IN -o OUT --style S [options]\n"
    "       styleerd stylize DIR_OR_FILES... -o OUT_DIR --style S [options]\n"
    "\n"
    "Stylizes a motion file (BVH, glTF, GLB; any humanoid skeleton) with a Style-ERD model\n"
    "and writes the result on the input's skeleton, format by OUT's extension, at the\n"
    "input's frame rate. Joints the model does not know (fingers, extra spine joints) keep\n"
    "their input animation.\n"
    "\n"
    "With several inputs, a folder (its .bvh, .gltf and .glb files), or -o naming an existing\n"
    "folder, each input is written into OUT_DIR under its own name, on every core; one line\n"
    "per file and a summary (written, failed, seconds, takes per second). The exit status is\n"
    "1 when any file failed; a failed file leaves no output. Refused before any work: OUT_DIR\n"
    "an existing file, two inputs that would write the same name, an output that is an input.\n"
    "\n"
    "  -o, --output OUT     the file to write (the folder, in the batch form)\n"
    "  --style S            target style (see the list the command prints on a bad name)\n"
    "  --alpha A            intensity, 0 = neutral .. 1 = full style (default 1)\n"
    "  --mix S2:W           mix a second style S2 with share W in [0, 1]\n"
    "  --alpha-curve F      alpha over time: lines 'time_seconds alpha', linear between\n"
    "                       keys (overrides --alpha)\n"
    "  --map M.json         joint map {\"joints\": {\"<model joint>\": \"<input joint>\"}}\n"
    "                       overriding the automatic matching\n"
    "  --save-map M.json    write the joint map that was used (one input only)\n"
    "  --input-style S      style of the input\n"
    "  --content C          content label of the input (walk, run, wave-left-hand, ...)\n"
    "                       Without these flags the labels come from the file name\n"
    "                       (dataset-2_walk_elderly_001.bvh: walk, elderly), else from the\n"
    "                       label detector's reading of the motion (motion_judges.txt\n"
    "                       beside the model; a reading it is uncertain of is only shown),\n"
    "                       else a neutral walk; the command prints which it used.\n"
    "  --online             run frame by frame (streaming) instead of the cached whole clip\n"
    "  --no-foot-lock       do not hold planted feet in place\n"
    "  --canonical-rest     retarget a foreign skeleton onto the model posed as the training\n"
    "                       data stands (experimental: better step timing on Xia and m21\n"
    "                       walks, see docs/RESULTS.md)\n"
    "  --torch              compute with LibTorch instead of the fast path (runs the\n"
    "                       LibTorch tools, styleerd-train)\n"
    "  --animation I        which glTF animation to read (default 0)\n"
    "  --unit U             the BVH input's length unit: cm, m, mm, inch or metres per unit\n"
    "                       (default: guessed from the character's height)\n"
    "  --model M            model file (default: $STYLEERD_MODEL or the built-in default)\n"
    "batch form only:\n"
    "  --ext E              write every output as E (bvh, gltf or glb; default: the input's)\n"
    "  --recursive          read folders' subfolders too (outputs keep their subfolders)\n"
    "  --jobs N             threads (default: every hardware thread); the summary's seconds\n"
    "                       count from the first file to the last, not the model's loading\n";

namespace {

std::string vocabulary(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

}  // namespace

Args stylize_args(const std::vector<std::string>& argv) {
  std::vector<std::string> expanded;
  for (const std::string& a : argv) expanded.push_back(a == "-o" ? "--output" : a);
  return Args(expanded,
              {"output", "style", "alpha", "mix", "alpha-curve", "map", "save-map", "input-style",
               "content", "animation", "unit", "model", "ext", "jobs"},
              {"online", "no-foot-lock", "torch", "canonical-rest", "recursive"});
}

int stylize_usage_error(const std::string& message) {
  std::fprintf(stderr, "styleerd stylize: %s\n\n%s", message.c_str(), kStylizeHelp);
  return 2;
}

LabelDetector detector_beside(const std::string& model_path) {
  const std::string path = label_detector_path(model_path);
  if (!std::filesystem::is_regular_file(path)) return {};
  Result<LabelDetector> detector = load_label_detector(path);
  if (!detector) {
    std::fprintf(stderr, "styleerd stylize: label detector off: %s\n", detector.error().c_str());
    return {};
  }
  return std::move(detector).value();
}

bool is_batch_request(const Args& args) {
  if (args.positional().size() > 1) return true;
  std::error_code ec;
  if (args.positional().size() == 1 && std::filesystem::is_directory(args.positional()[0], ec))
    return true;
  const std::optional<std::string> out = args.value("output");
  return out && (std::filesystem::is_directory(*out, ec) || out->ends_with('/'));
}

std::string parse_plain_flags(const Args& args, StylizeFlags& flags) {
  flags.style_name = args.value_or("style", "");
  std::string error;
  flags.alpha = args.number_or("alpha", 1.0, &error);
  flags.read_options.animation_index = static_cast<int>(args.number_or("animation", -1, &error));
  apply_unit_option(args, &flags.read_options, &error);
  flags.model_path = args.value_or("model", default_model_path());
  flags.online = args.has("online");
  flags.foot_lock = !args.has("no-foot-lock");
  flags.canonical_rest = args.has("canonical-rest");
  flags.torch = args.has("torch");
  return error;
}

std::string use_torch_if_asked(const StylizeFlags& flags, const CliContext& context,
                               Stylizer& stylizer) {
  if (!flags.torch) return "";
  if (context.torch_generator == nullptr) {
    return "--torch needs the LibTorch tools (styleerd-train)";
  }
  Result<std::unique_ptr<GeneratorBackend>> torch = context.torch_generator(stylizer.model());
  if (!torch) return torch.error();
  stylizer.set_generator(std::move(torch).value());
  return "";
}

int parse_model_flags(const Args& args, const Stylizer& stylizer, StylizeFlags& flags) {
  std::string error;
  auto style_index = [&](const std::string& name, const char* flag) {
    const int i = stylizer.find_style(name);
    if (i < 0) {
      error = std::string(flag) + ": unknown style '" + name + "' (the model knows " +
              vocabulary(stylizer.styles()) + ")";
    }
    return i;
  };
  StyleCurve& curve = flags.curve;
  curve.target.style_a = style_index(flags.style_name, "--style");
  if (std::optional<std::string> mix = args.value("mix"); mix && error.empty()) {
    const size_t colon = mix->rfind(':');
    if (colon == std::string::npos) {
      error = "--mix expects STYLE:WEIGHT, got '" + *mix + "'";
    } else {
      curve.target.style_b = style_index(mix->substr(0, colon), "--mix");
      try {
        size_t used = 0;
        curve.target.mix = std::stof(mix->substr(colon + 1), &used);
        if (used != mix->size() - colon - 1) throw std::invalid_argument("trailing");
      } catch (const std::exception&) {
        error = "--mix: '" + mix->substr(colon + 1) + "' is not a number";
      }
      if (error.empty() && !(curve.target.mix >= 0.0f && curve.target.mix <= 1.0f)) {
        error = "--mix: the weight must be in [0, 1]";
      }
    }
  }
  // The input's labels: the flags, else the file name, else the detector (the pipeline).
  LabelRequest& labels = flags.labels;
  if (std::optional<std::string> s = args.value("input-style"); s && error.empty()) {
    labels.style = style_index(*s, "--input-style");
  }
  if (std::optional<std::string> c = args.value("content"); c && error.empty()) {
    labels.content = stylizer.find_content(*c);
    if (labels.content < 0) {
      error = "--content: unknown content '" + *c + "' (the model knows " +
              vocabulary(stylizer.contents()) + ")";
    }
  }
  if (!error.empty()) return stylize_usage_error(error);
  curve.keys = {{0.0, static_cast<float>(flags.alpha)}};
  if (std::optional<std::string> f = args.value("alpha-curve")) {
    Result<std::vector<AlphaKey>> keys = StyleCurve::load_keys(*f);
    if (!keys) {
      std::fprintf(stderr, "styleerd stylize: %s\n", keys.error().c_str());
      return 1;
    }
    curve.keys = *keys;
  }
  if (std::optional<std::string> m = args.value("map")) {
    Result<JointMap> loaded_map = read_joint_map(*m);
    if (!loaded_map) {
      std::fprintf(stderr, "styleerd stylize: %s\n", loaded_map.error().c_str());
      return 1;
    }
    flags.map = std::move(loaded_map).value();
  }
  return 0;
}

int run_stylize(const std::vector<std::string>& argv, const CliContext& context) {
  Args args = stylize_args(argv);
  if (args.has("help")) {
    std::fputs(kStylizeHelp, stdout);
    return 0;
  }
  if (!args.ok()) return stylize_usage_error(args.error());
  if (args.positional().empty()) return stylize_usage_error("expected an input file or folder");
  const std::optional<std::string> out_path = args.value("output");
  if (!out_path) return stylize_usage_error("-o OUT is required");
  const std::optional<std::string> style_name = args.value("style");
  if (!style_name) return stylize_usage_error("--style is required");
  StylizeFlags flags;
  if (std::string error = parse_plain_flags(args, flags); !error.empty())
    return stylize_usage_error(error);
  if (is_batch_request(args)) return run_stylize_batch(args, std::move(flags), context);
  for (const char* batch_only : {"ext", "jobs", "recursive"}) {
    if (args.has(batch_only)) {
      return stylize_usage_error(std::string("--") + batch_only +
                                 " applies to a batch (several inputs, a folder, or -o a folder)");
    }
  }
  std::vector<std::string> warnings;
  flags.read_options.warnings = &warnings;

  Result<std::unique_ptr<Stylizer>> loaded = Stylizer::load(flags.model_path);
  if (!loaded) {
    std::fprintf(stderr, "styleerd stylize: %s\n", loaded.error().c_str());
    return 1;
  }
  Stylizer& stylizer = **loaded;
  if (std::string error = use_torch_if_asked(flags, context, stylizer); !error.empty()) {
    std::fprintf(stderr, "styleerd stylize: %s\n", error.c_str());
    return 1;
  }
  if (int code = parse_model_flags(args, stylizer, flags); code != 0) return code;
  const StyleCurve& curve = flags.curve;
  const double alpha = flags.alpha;
  const std::string& in_path = args.positional()[0];
  LabelRequest labels = flags.labels;
  labels.file_name = in_path;
  const std::optional<JointMap>& map = flags.map;
  const ReadOptions& read_options = flags.read_options;

  Result<Clip> input = read_motion(in_path, read_options);
  if (!input) {
    std::fprintf(stderr, "styleerd stylize: %s\n", input.error().c_str());
    return 1;
  }
  print_read_warnings(warnings, "stylize");
  if (const std::string none = missing_animation(*input, in_path); !none.empty()) {
    std::fprintf(stderr, "styleerd stylize: %s\n", none.c_str());
    return 1;
  }
  // One stylization: no branch cache (the same result in less memory, stylizer.h), and the
  // input handed over instead of copied.
  StylizeOptions options = stylizer.options();
  options.cache_branches = false;
  stylizer.set_options(options);
  std::shared_ptr<const Clip> shared_input = std::make_shared<const Clip>(std::move(*input));
  StylizePipeline pipeline(stylizer, detector_beside(flags.model_path));
  if (args.has("canonical-rest")) pipeline.set_canonical_pose(canonical_pose(flags.model_path));
  if (Status s = pipeline.prepare(shared_input, labels, map ? &*map : nullptr); !s) {
    std::fprintf(stderr, "styleerd stylize: %s\n", s.error().c_str());
    return 1;
  }
  const InputLabels& chosen = pipeline.labels();
  if (!chosen.detector_error.empty()) {
    std::fprintf(stderr, "styleerd stylize: label detector: %s (keeping the defaults)\n",
                 chosen.detector_error.c_str());
  }
  if (std::optional<std::string> save = args.value("save-map")) {
    if (Status s = write_joint_map(pipeline.retargeter().map(), *save); !s) {
      std::fprintf(stderr, "styleerd stylize: %s\n", s.error().c_str());
      return 1;
    }
  }
  const bool online = args.has("online");
  Result<Clip> result = pipeline.run(
      {.curve = curve, .online = online, .foot_lock = !args.has("no-foot-lock"), .last_run = true});
  if (!result) {
    std::fprintf(stderr, "styleerd stylize: %s\n", result.error().c_str());
    return 1;
  }
  // What is printed below, kept; then the caches of a long clip are freed before the output
  // is written (the writer holds the file's text beside the clip).
  const InputLabels chosen_labels = chosen;
  const FeetReport feet = pipeline.feet_report();
  pipeline.release();
  shared_input.reset();
  if (Status s = write_motion(*result, *out_path); !s) {
    std::fprintf(stderr, "styleerd stylize: %s\n", s.error().c_str());
    return 1;
  }

  const std::vector<std::string>& styles = stylizer.styles();
  std::printf(
      "%s -> %s: %s from %s (%s), alpha %g%s%s, %d frames at %g fps, %s, %s\n", in_path.c_str(),
      out_path->c_str(), style_name->c_str(), styles[chosen_labels.style].c_str(),
      stylizer.contents()[chosen_labels.content].c_str(), alpha,
      args.has("alpha-curve") ? " (curve)" : "",
      curve.target.style_b >= 0 ? (" mixed with " + styles[curve.target.style_b]).c_str() : "",
      result->num_frames(), result->fps, online ? "online" : "whole clip",
      args.has("torch") ? "LibTorch" : "fast path");
  std::printf("input labels: style %s (%s), content %s (%s)\n", styles[chosen_labels.style].c_str(),
              chosen_labels.style_source_text().c_str(),
              stylizer.contents()[chosen_labels.content].c_str(),
              chosen_labels.content_source_text().c_str());
  if (feet.on_source_skeleton) {
    std::printf("foot slide while planted (cm/s): input %.2f, output %.2f%s\n",
                feet.slide_input_cm_s, feet.slide_output_cm_s,
                args.has("no-foot-lock") ? " (foot lock off)" : " (foot lock on)");
    std::printf(
        "feet (cm): lowest heel %.1f -> %.1f, lowest toe %.1f -> %.1f; frames with a joint more "
        "than 2 cm under the input's floor: %d -> %d; deepest knee bend (deg): %.0f -> %.0f\n",
        feet.lowest_heel_input_cm, feet.lowest_heel_output_cm, feet.lowest_toe_input_cm,
        feet.lowest_toe_output_cm, feet.frames_under_input, feet.frames_under_output,
        feet.deepest_knee_input_deg, feet.deepest_knee_output_deg);
    std::printf("output vs input: mean joint distance %.1f cm, foot-height correlation %.2f\n",
                feet.mean_joint_distance_cm, feet.foot_height_correlation);
  } else {
    std::printf(
        "foot slide: not measured (the input's legs are no hip-knee-ankle-toe chain; "
        "foot lock ran on the model skeleton)\n");
  }
  return 0;
}

}  // namespace styleerd::cli
