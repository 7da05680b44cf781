// styleerd stylize IN -o OUT --style S: the Style-ERD transfer of one motion file; with
// several inputs, a folder or -o a folder, the batch form (cmd_stylize_batch.cpp).
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include "app/cli/commands.h"
#include "app/cli/motion_options.h"
#include "app/cli/stylize_options.h"
#include "app/flags/flags.h"
#include "core/io/joint_map_file.h"
#include "core/io/motion_file.h"
#include "core/model/stylizer.h"
#include "core/pipeline/batch_plan.h"
#include "core/pipeline/label_detector.h"
#include "core/pipeline/stylize_pipeline.h"

namespace styleerd::cli {

namespace {

// The line of how far the input is from the training data as the model sees it, and a
// warning when it is far.
void print_feature_distance(const FeatureDistance& d, const Skeleton& model) {
  if (d.worst_joint < 0) return;
  std::printf(
      "on the model: %.2f standard deviations from the training data in rotations, %.2f in "
      "positions (its own takes: about 0.6); farthest joint %s (%.1f)\n",
      d.rotations, d.positions, model.names[d.worst_joint].c_str(), d.worst_joint_rotation);
  if (d.rotations > kFarFromTrainingData) {
    std::fprintf(stderr,
                 "styleerd stylize: warning: the input is far from the training data as the model "
                 "sees it (%s %.1f standard deviations): check the joint map (styleerd map IN; "
                 "--map) and the rig's rest pose (a standing T- or A-pose)\n",
                 model.names[d.worst_joint].c_str(), d.worst_joint_rotation);
  }
}

std::string vocabulary(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

// "S2:W" with W a number in [0, 1]; the name is checked against the model later.
std::string mix_problem(const std::string& mix) {
  const size_t colon = mix.rfind(':');
  if (colon == std::string::npos) return "expects STYLE:WEIGHT, got '" + mix + "'";
  const std::string weight = mix.substr(colon + 1);
  char* end = nullptr;
  const double w = std::strtod(weight.c_str(), &end);
  if (weight.empty() || *end != '\0') return "'" + weight + "' is not a number";
  if (!(w >= 0.0 && w <= 1.0)) return "the weight " + weight + " is not in [0, 1]";
  return "";
}

std::string extension_problem(const std::string& ext) {
  Result<std::string> parsed = parse_motion_extension(ext);
  return parsed ? std::string() : parsed.error();
}

}  // namespace

void declare_stylize_flags(CLI::App& app, StylizeFlags& flags) {
  app.footer(
      "Stylizes a motion file (BVH, glTF, GLB; any humanoid skeleton) with a Style-ERD model\n"
      "and writes the result on the input's skeleton, format by OUT's extension, at the\n"
      "input's frame rate. Joints the model does not know (fingers, extra spine joints) keep\n"
      "their input animation.\n"
      "\n"
      "Without --input-style and --content the input's labels come from the file name\n"
      "(dataset-2_walk_elderly_001.bvh: walk, elderly), else from the label detector's reading\n"
      "of the motion (motion_judges.txt beside the model; a reading it is uncertain of is only\n"
      "shown), else a neutral walk; the command prints which it used.\n"
      "\n"
      "With several inputs, a folder (its .bvh, .gltf and .glb files), or -o naming an existing\n"
      "folder, each input is written into OUT_DIR under its own name, on every core; one line\n"
      "per file and a summary (written, failed, seconds, takes per second). The exit status is\n"
      "1 when any file failed; a failed file leaves no output. Refused before any work: OUT_DIR\n"
      "an existing file, two inputs that would write the same name, an output that is an input.");
  app.add_option("IN", flags.inputs, "motion files or folders (several: the batch form)")
      ->required();
  app.add_option("-o,--output", flags.output, "the file to write (the folder, in the batch form)")
      ->type_name("OUT")
      ->required();
  app.add_option("--style", flags.style_name,
                 "target style (see the list the command prints on a bad name)")
      ->type_name("S")
      ->required();
  app.add_option("--alpha", flags.alpha, "intensity, 0 = the input as it is .. 1 = full style")
      ->type_name("A")
      ->check(flags::number_in({0, 1}))
      ->capture_default_str();
  app.add_option("--mix", flags.mix,
                 "mix a second style S2 with share W in [0, 1]; each style keeps\n"
                 "full strength until the other's share passes one half")
      ->option_text("S2:W")
      ->check(flags::checked_by(mix_problem));
  app.add_option("--alpha-curve", flags.curve_path,
                 "alpha over time: lines 'time_seconds alpha', linear between\n"
                 "keys (overrides --alpha)")
      ->type_name("F");
  add_map_flag(app, flags.map_path);
  app.add_option("--save-map", flags.save_map_path,
                 "write the joint map that was used (one input only)")
      ->type_name("M.json");
  app.add_option("--input-style", flags.input_style, "style of the input")->type_name("S");
  app.add_option("--content", flags.content,
                 "content label of the input (walk, run, wave-left-hand, ...)")
      ->type_name("C");
  app.add_flag("--online", flags.online,
               "run frame by frame (streaming) instead of the cached whole clip");
  CLI::Option* no_lock = app.add_flag_callback(
      "--no-foot-lock", [&flags] { flags.foot_lock = false; }, "do not hold planted feet in place");
  app.add_flag_callback(
      "--keep-pace", [&flags] { flags.follow_stride = false; },
      "keep the input's root speed (by default the root moves at the pace\n"
      "the stylized legs step at: an elderly walk is slower)");
  add_knee_option(app, flags.min_knee_bend_deg);
  add_direct_option(app, flags.via_neutral);
  add_stance_option(app, flags.lock_own_stance, no_lock);
  add_follow_option(app, flags.feet_follow_input)->excludes(no_lock);
  add_residual_option(app, flags.input_residual,
                      "what the output keeps of the input's own detail: fade (alpha 0 is\n"
                      "the input, alpha 1 the network's output), full (the style's change\n"
                      "applied to the input at every alpha: its steps kept, less style) or\n"
                      "off (the network's output at every alpha)");
  app.add_flag("--smooth", flags.smooth_output,
               "filter the stylized rotations (1-euro filter, no look-ahead): less\n"
               "jitter and fewer one-frame spikes, slightly softer fast motion");
  app.add_flag_callback(
      "--no-hinges", [&flags] { flags.hinges = false; },
      "retarget a foreign rig's knees and toes as they turn, not as hinges\n"
      "about the training data's axes");
  app.add_flag("--model-rest", flags.model_rest,
               "retarget a foreign skeleton onto the model's own rest pose instead\n"
               "of the pose its training data stands in (the build before\n"
               "2026-12-25: a skinned rig's legs come back twisted, see\n"
               "docs/RESULTS.md)");
  app.add_flag("--torch", flags.torch,
               "compute with LibTorch instead of the fast path (runs the\n"
               "LibTorch tools, styleerd-train)");
  add_read_flags(app, flags.read_options);
  add_model_flag(app, flags.model_path);
  const std::string batch = "batch form only";
  app.add_option("--ext", flags.ext,
                 "write every output as E (bvh, gltf or glb; default: the input's)")
      ->type_name("E")
      ->check(flags::checked_by(extension_problem))
      ->group(batch);
  app.add_flag("--recursive", flags.recursive,
               "read folders' subfolders too (outputs keep their subfolders)")
      ->group(batch);
  app.add_option("--jobs", flags.jobs,
                 "threads (default: every hardware thread); the summary's seconds\n"
                 "count from the first file to the last, not the model's loading")
      ->type_name("N")
      ->check(flags::whole_number_in({1, 1024}))
      ->group(batch);
}

int stylize_usage_error(const std::string& message) {
  std::fprintf(stderr, "styleerd stylize: %s\n'styleerd stylize --help' describes every flag.\n",
               message.c_str());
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

bool is_batch_request(const StylizeFlags& flags) {
  if (flags.inputs.size() > 1) return true;
  std::error_code ec;
  if (flags.inputs.size() == 1 && std::filesystem::is_directory(flags.inputs[0], ec)) return true;
  return std::filesystem::is_directory(flags.output, ec) || flags.output.ends_with('/');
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

int parse_model_flags(const Stylizer& stylizer, StylizeFlags& flags) {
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
  if (!flags.mix.empty() && error.empty()) {
    // The form and the weight were checked when parsing (mix_problem).
    const size_t colon = flags.mix.rfind(':');
    curve.target.style_b = style_index(flags.mix.substr(0, colon), "--mix");
    curve.target.mix = std::strtof(flags.mix.c_str() + colon + 1, nullptr);
  }
  // The input's labels: the flags, else the file name, else the detector (the pipeline).
  LabelRequest& labels = flags.labels;
  if (const std::string& s = flags.input_style; !s.empty() && error.empty()) {
    labels.style = style_index(s, "--input-style");
  }
  if (const std::string& c = flags.content; !c.empty() && error.empty()) {
    labels.content = stylizer.find_content(c);
    if (labels.content < 0) {
      error = "--content: unknown content '" + c + "' (the model knows " +
              vocabulary(stylizer.contents()) + ")";
    }
  }
  if (!error.empty()) return stylize_usage_error(error);
  curve.keys = {{0.0, static_cast<float>(flags.alpha)}};
  if (!flags.curve_path.empty()) {
    Result<std::vector<AlphaKey>> keys = StyleCurve::load_keys(flags.curve_path);
    if (!keys) {
      std::fprintf(stderr, "styleerd stylize: %s\n", keys.error().c_str());
      return 1;
    }
    curve.keys = *keys;
  }
  if (!flags.map_path.empty()) {
    Result<JointMap> loaded_map = read_joint_map(flags.map_path);
    if (!loaded_map) {
      std::fprintf(stderr, "styleerd stylize: %s\n", loaded_map.error().c_str());
      return 1;
    }
    flags.map = std::move(loaded_map).value();
  }
  return 0;
}

int run_stylize(StylizeFlags& flags, const CliContext& context) {
  if (is_batch_request(flags)) return run_stylize_batch(flags, context);
  const std::pair<bool, const char*> batch_only[] = {
      {!flags.ext.empty(), "--ext"}, {flags.jobs != 0, "--jobs"}, {flags.recursive, "--recursive"}};
  for (const auto& [given, name] : batch_only) {
    if (given) {
      return stylize_usage_error(std::string(name) +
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
  if (int code = parse_model_flags(stylizer, flags); code != 0) return code;
  const StyleCurve& curve = flags.curve;
  const double alpha = flags.alpha;
  const std::string& in_path = flags.inputs[0];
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
  options.hinges = flags.hinges;
  options.canonical_rest = !flags.model_rest;
  stylizer.set_options(options);
  std::shared_ptr<const Clip> shared_input = std::make_shared<const Clip>(std::move(*input));
  StylizePipeline pipeline(stylizer, detector_beside(flags.model_path));
  if (Status s = pipeline.prepare(shared_input, labels, map ? &*map : nullptr); !s) {
    std::fprintf(stderr, "styleerd stylize: %s\n", s.error().c_str());
    return 1;
  }
  const InputLabels& chosen = pipeline.labels();
  if (!chosen.detector_error.empty()) {
    std::fprintf(stderr, "styleerd stylize: label detector: %s (keeping the defaults)\n",
                 chosen.detector_error.c_str());
  }
  if (!flags.save_map_path.empty()) {
    if (Status s = write_joint_map(pipeline.retargeter().map(), flags.save_map_path); !s) {
      std::fprintf(stderr, "styleerd stylize: %s\n", s.error().c_str());
      return 1;
    }
  }
  // How far the mapped clip is from the training data, before the run frees the frame vectors.
  const FeatureDistance distance = [&] {
    const std::shared_ptr<const PreparedInput> prepared = pipeline.prepared_input();
    return feature_distance(*prepared->features, prepared->layout,
                            stylizer.model().file().normalizer);
  }();
  const bool online = flags.online;
  Result<Clip> result = pipeline.run({.curve = curve,
                                      .online = online,
                                      .foot_lock = flags.foot_lock,
                                      .min_knee_bend_deg = flags.min_knee_bend_deg,
                                      .follow_stride = flags.follow_stride,
                                      .input_residual = flags.input_residual,
                                      .via_neutral = flags.via_neutral,
                                      .lock_own_stance = flags.lock_own_stance,
                                      .feet_follow_input = flags.feet_follow_input,
                                      .smooth_output = flags.smooth_output,
                                      .last_run = true});
  if (!result) {
    std::fprintf(stderr, "styleerd stylize: %s\n", result.error().c_str());
    return 1;
  }
  // What is printed below, kept; then the caches of a long clip are freed before the output
  // is written (the writer holds the file's text beside the clip).
  const bool via_neutral = pipeline.went_via_neutral();
  const InputLabels chosen_labels = chosen;
  const FeetReport feet = pipeline.feet_report();
  pipeline.release();
  shared_input.reset();
  if (Status s = write_motion(*result, flags.output); !s) {
    std::fprintf(stderr, "styleerd stylize: %s\n", s.error().c_str());
    return 1;
  }

  const std::vector<std::string>& styles = stylizer.styles();
  std::printf(
      "%s -> %s: %s from %s (%s)%s, alpha %g%s%s, %d frames at %g fps, %s, %s\n", in_path.c_str(),
      flags.output.c_str(), flags.style_name.c_str(), styles[chosen_labels.style].c_str(),
      stylizer.contents()[chosen_labels.content].c_str(),
      via_neutral ? " through neutral (two passes; --direct-style-to-style: one)" : "", alpha,
      flags.curve_path.empty() ? "" : " (curve)",
      curve.target.style_b >= 0 ? (" mixed with " + styles[curve.target.style_b]).c_str() : "",
      result->num_frames(), result->fps, online ? "online" : "whole clip",
      flags.torch ? "LibTorch" : "fast path");
  std::printf("input labels: style %s (%s), content %s (%s)\n", styles[chosen_labels.style].c_str(),
              chosen_labels.style_source_text().c_str(),
              stylizer.contents()[chosen_labels.content].c_str(),
              chosen_labels.content_source_text().c_str());
  print_feature_distance(distance, stylizer.model_skeleton());
  if (feet.on_source_skeleton) {
    if (feet.held_frames > 0) {
      std::printf("foot slide while planted (cm/s, %d of %d frames): input %.2f, output %.2f%s\n",
                  feet.held_frames, result->num_frames(), feet.slide_input_cm_s,
                  feet.slide_output_cm_s, flags.foot_lock ? " (foot lock on)" : " (foot lock off)");
    } else if (flags.foot_lock && flags.lock_own_stance && !flags.feet_follow_input) {
      std::printf(
          "foot lock: no foot held (the stylized feet are never down with the input's; "
          "--lock-whole-contact holds them through the input's contacts)\n");
    } else {
      std::printf("foot slide while planted: the input has no planted frames\n");
    }
    std::printf(
        "feet (cm): lowest heel %.1f -> %.1f, lowest toe %.1f -> %.1f; frames with a joint more "
        "than 2 cm under the input's floor: %d -> %d; deepest knee bend (deg): %.0f -> %.0f\n",
        feet.lowest_heel_input_cm, feet.lowest_heel_output_cm, feet.lowest_toe_input_cm,
        feet.lowest_toe_output_cm, feet.frames_under_input, feet.frames_under_output,
        feet.deepest_knee_input_deg, feet.deepest_knee_output_deg);
    std::printf(
        "output vs input: mean joint distance %.1f cm, foot-height correlation %.2f, pace %.2f of "
        "the input's (%s)\n",
        feet.mean_joint_distance_cm, feet.foot_height_correlation, feet.pace,
        flags.follow_stride ? "the stylized legs' stride; --keep-pace keeps the input's"
                            : "--keep-pace");
  } else {
    std::printf(
        "foot slide: not measured (no hip-knee-ankle chain drives the model's legs; "
        "foot lock ran on the model skeleton)\n");
  }
  return 0;
}

CommandRun stylize_command(CLI::App& app) {
  auto flags = std::make_shared<StylizeFlags>();
  declare_stylize_flags(app, *flags);
  return [flags](const std::vector<std::string>&, const CliContext& context) {
    return run_stylize(*flags, context);
  };
}

}  // namespace styleerd::cli
