// styleerd stylize IN -o OUT --style S: the Style-ERD transfer of one motion file.
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>

#include "app/cli/cli_args.h"
#include "app/cli/commands.h"
#include "core/io/motion_file.h"
#include "core/model/clip_labels.h"
#include "core/model/features.h"
#include "core/model/stylizer.h"
#include "core/motion/foot_lock.h"
#include "core/motion/resample.h"
#include "core/train/detect_labels.h"
#include "core/train/judges.h"

namespace styleerd::cli {

namespace {

constexpr const char* kHelp =
    "usage: styleerd stylize IN -o OUT --style S [options]\n"
    "\n"
    "Stylizes a motion file (BVH, glTF, GLB; any humanoid skeleton) with a Style-ERD model\n"
    "and writes the result on the input's skeleton, format by OUT's extension, at the\n"
    "input's frame rate. Joints the model does not know (fingers, extra spine joints) keep\n"
    "their input animation.\n"
    "\n"
    "  -o, --output OUT     the file to write\n"
    "  --style S            target style (see the list the command prints on a bad name)\n"
    "  --alpha A            intensity, 0 = neutral .. 1 = full style (default 1)\n"
    "  --mix S2:W           mix a second style S2 with share W in [0, 1]\n"
    "  --alpha-curve F      alpha over time: lines 'time_seconds alpha', linear between\n"
    "                       keys (overrides --alpha)\n"
    "  --map M.json         joint map {\"joints\": {\"<model joint>\": \"<input joint>\"}}\n"
    "                       overriding the automatic matching\n"
    "  --save-map M.json    write the joint map that was used\n"
    "  --input-style S      style of the input\n"
    "  --content C          content label of the input (walk, run, wave-left-hand, ...)\n"
    "                       Without these flags the labels come from the file name\n"
    "                       (dataset-2_walk_elderly_001.bvh: walk, elderly), else from the\n"
    "                       judges' reading of the motion (judges.model beside the model),\n"
    "                       else a neutral walk; the command prints which it used.\n"
    "  --online             run frame by frame (streaming) instead of the cached whole clip\n"
    "  --no-foot-lock       do not hold planted feet in place\n"
    "  --torch              compute with LibTorch instead of the fast path\n"
    "  --animation I        which glTF animation to read (default 0)\n"
    "  --model M            model file (default: $STYLEERD_MODEL or the built-in default)\n";

int usage_error(const std::string& message) {
  std::fprintf(stderr, "styleerd stylize: %s\n\n%s", message.c_str(), kHelp);
  return 2;
}

std::string vocabulary(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

// Input contacts (4 per frame) from the prepared features.
std::vector<float> input_contacts(const Stylizer& s) {
  const FeatureLayout& layout = s.layout();
  const std::span<const float> frames = s.prepared_features();
  const int n = s.prepared_num_frames();
  std::vector<float> contacts(static_cast<size_t>(n) * FeatureLayout::kNumContacts);
  for (int f = 0; f < n; ++f) {
    for (int c = 0; c < FeatureLayout::kNumContacts; ++c) {
      contacts[static_cast<size_t>(f) * 4 + c] =
          frames[static_cast<size_t>(f) * layout.frame_dim() + layout.contact_offset() + c];
    }
  }
  return contacts;
}

LegJoints model_leg(const Skeleton& s, const char* side) {
  LegJoints leg;
  leg.hip = s.find(std::string("UpperLeg_") + side);
  leg.knee = s.find(std::string("LowerLeg_") + side);
  leg.ankle = s.find(std::string("Foot_") + side);
  leg.toe = s.find(std::string("Toes_") + side);
  return leg;
}

}  // namespace

int run_stylize(const std::vector<std::string>& argv) {
  std::vector<std::string> expanded;
  for (const std::string& a : argv) expanded.push_back(a == "-o" ? "--output" : a);
  Args args(expanded,
            {"output", "style", "alpha", "mix", "alpha-curve", "map", "save-map", "input-style",
             "content", "animation", "model"},
            {"online", "no-foot-lock", "torch"});
  if (args.has("help")) {
    std::fputs(kHelp, stdout);
    return 0;
  }
  if (!args.ok()) return usage_error(args.error());
  if (args.positional().size() != 1) return usage_error("expected one input file");
  const std::optional<std::string> out_path = args.value("output");
  if (!out_path) return usage_error("-o OUT is required");
  const std::optional<std::string> style_name = args.value("style");
  if (!style_name) return usage_error("--style is required");
  std::string error;
  const double alpha = args.number_or("alpha", 1.0, &error);
  const int animation = static_cast<int>(args.number_or("animation", -1, &error));
  if (!error.empty()) return usage_error(error);

  const std::string model_path = args.value_or("model", default_model_path());
  Result<std::unique_ptr<Stylizer>> loaded = Stylizer::load(model_path);
  if (!loaded) {
    std::fprintf(stderr, "styleerd stylize: %s\n", loaded.error().c_str());
    return 1;
  }
  Stylizer& stylizer = **loaded;
  stylizer.set_backend(args.has("torch") ? Backend::kTorch : Backend::kFast);
  stylizer.set_options({.foot_lock = !args.has("no-foot-lock")});

  auto style_index = [&](const std::string& name, const char* flag) {
    const int i = stylizer.find_style(name);
    if (i < 0) {
      error = std::string(flag) + ": unknown style '" + name + "' (the model knows " +
              vocabulary(stylizer.styles()) + ")";
    }
    return i;
  };
  StyleCurve curve;
  curve.control.style_a = style_index(*style_name, "--style");
  curve.control.alpha = static_cast<float>(alpha);
  if (std::optional<std::string> mix = args.value("mix"); mix && error.empty()) {
    const size_t colon = mix->rfind(':');
    if (colon == std::string::npos) {
      error = "--mix expects STYLE:WEIGHT, got '" + *mix + "'";
    } else {
      curve.control.style_b = style_index(mix->substr(0, colon), "--mix");
      try {
        size_t used = 0;
        curve.control.mix = std::stof(mix->substr(colon + 1), &used);
        if (used != mix->size() - colon - 1) throw std::invalid_argument("trailing");
      } catch (const std::exception&) {
        error = "--mix: '" + mix->substr(colon + 1) + "' is not a number";
      }
      if (error.empty() && !(curve.control.mix >= 0.0f && curve.control.mix <= 1.0f)) {
        error = "--mix: the weight must be in [0, 1]";
      }
    }
  }
  // The input's labels: the flags, else the file name, else the judges (below).
  const std::string& in_path = args.positional()[0];
  const GuessedLabels guessed = guess_labels(in_path, stylizer.styles(), stylizer.contents());
  const char* const kStyleDefault = "default; pass --input-style to set it";
  const char* const kContentDefault = "default; pass --content to set it";
  std::string style_source = "given", content_source = "given";
  int input_style = stylizer.neutral_style();
  if (std::optional<std::string> s = args.value("input-style"); s && error.empty()) {
    input_style = style_index(*s, "--input-style");
  } else if (guessed.style >= 0) {
    input_style = guessed.style;
    style_source = "file name";
  } else {
    style_source = kStyleDefault;
  }
  int content = stylizer.find_content("walk");
  if (content < 0) content = 0;
  content_source = guessed.content >= 0 ? "file name" : kContentDefault;
  if (guessed.content >= 0) content = guessed.content;
  if (std::optional<std::string> c = args.value("content"); c && error.empty()) {
    content_source = "given";
    content = stylizer.find_content(*c);
    if (content < 0) {
      error = "--content: unknown content '" + *c + "' (the model knows " +
              vocabulary(stylizer.contents()) + ")";
    }
  }
  if (!error.empty()) return usage_error(error);
  curve.keys = {{0.0, curve.control.alpha}};
  if (std::optional<std::string> f = args.value("alpha-curve")) {
    Result<std::vector<AlphaKey>> keys = StyleCurve::load_keys(*f);
    if (!keys) {
      std::fprintf(stderr, "styleerd stylize: %s\n", keys.error().c_str());
      return 1;
    }
    curve.keys = *keys;
  }
  std::optional<JointMap> map;
  if (std::optional<std::string> m = args.value("map")) {
    Result<JointMap> loaded_map = JointMap::load(*m);
    if (!loaded_map) {
      std::fprintf(stderr, "styleerd stylize: %s\n", loaded_map.error().c_str());
      return 1;
    }
    map = std::move(loaded_map).value();
  }

  ReadOptions read_options;
  read_options.animation_index = animation;
  Result<Clip> input = read_motion(in_path, read_options);
  if (!input) {
    std::fprintf(stderr, "styleerd stylize: %s\n", input.error().c_str());
    return 1;
  }
  if (Status s = stylizer.prepare(*input, input_style, content, map ? &*map : nullptr); !s) {
    std::fprintf(stderr, "styleerd stylize: %s\n", s.error().c_str());
    return 1;
  }
  // Labels neither given nor in the file name: the judges read them from the retargeted
  // motion, as the editor's label detector does, and the clip is prepared again with them.
  const std::filesystem::path judges_path =
      std::filesystem::path(model_path).parent_path() / "judges.model";
  const bool style_unknown = style_source == kStyleDefault;
  const bool content_unknown = content_source == kContentDefault;
  if ((style_unknown || content_unknown) && std::filesystem::is_regular_file(judges_path)) {
    Result<std::unique_ptr<Judges>> judges = Judges::load(judges_path.string());
    Result<ClipFeatures> features = extract_features(stylizer.prepared_model_clip());
    Result<DetectedLabels> detected = !judges     ? Result<DetectedLabels>(Error{judges.error()})
                                      : !features ? Result<DetectedLabels>(Error{features.error()})
                                                  : detect_labels(**judges, *features);
    if (!detected) {
      std::fprintf(stderr, "styleerd stylize: label detector: %s (keeping the defaults)\n",
                   detected.error().c_str());
    } else {
      char share[64];
      const int style = stylizer.find_style(detected->style);
      const int found = stylizer.find_content(detected->content);
      const int before_style = input_style, before_content = content;
      if (style_unknown && style >= 0) {
        input_style = style;
        std::snprintf(share, sizeof share, "detected, %.0f%% of %d windows",
                      100.0 * detected->style_share, detected->windows);
        style_source = share;
      }
      if (content_unknown && found >= 0) {
        content = found;
        std::snprintf(share, sizeof share, "detected, %.0f%% of %d windows",
                      100.0 * detected->content_share, detected->windows);
        content_source = share;
      }
      const bool changed = input_style != before_style || content != before_content;
      if (Status s = changed ? stylizer.prepare(*input, input_style, content, map ? &*map : nullptr)
                             : Status::Ok();
          !s) {
        std::fprintf(stderr, "styleerd stylize: %s\n", s.error().c_str());
        return 1;
      }
    }
  }
  if (std::optional<std::string> save = args.value("save-map")) {
    if (Status s = stylizer.prepared_retargeter().map().save(*save); !s) {
      std::fprintf(stderr, "styleerd stylize: %s\n", s.error().c_str());
      return 1;
    }
  }
  Result<Clip> result =
      args.has("online") ? stylizer.stylize_online(curve) : stylizer.stylize(curve);
  if (!result) {
    std::fprintf(stderr, "styleerd stylize: %s\n", result.error().c_str());
    return 1;
  }
  Clip out = std::move(result).value();
  if (std::abs(input->fps - out.fps) > 1e-6) out = resample(out, input->fps);
  out.name = input->name;
  if (Status s = write_motion(out, *out_path); !s) {
    std::fprintf(stderr, "styleerd stylize: %s\n", s.error().c_str());
    return 1;
  }

  const std::vector<float> contacts = input_contacts(stylizer);
  const Skeleton& ms = stylizer.model_skeleton();
  const LegJoints left = model_leg(ms, "L"), right = model_leg(ms, "R");
  const float slide_in =
      mean_contact_slide_m_s(stylizer.prepared_model_clip(), left, right, contacts);
  const float slide_out = mean_contact_slide_m_s(stylizer.last_model_clip(), left, right, contacts);
  std::printf("%s -> %s: %s from %s (%s), alpha %g%s%s, %d frames at %g fps, %s, %s\n",
              in_path.c_str(), out_path->c_str(), style_name->c_str(),
              stylizer.styles()[input_style].c_str(), stylizer.contents()[content].c_str(),
              curve.control.alpha, args.has("alpha-curve") ? " (curve)" : "",
              curve.control.style_b >= 0
                  ? (" mixed with " + stylizer.styles()[curve.control.style_b]).c_str()
                  : "",
              out.num_frames(), out.fps, args.has("online") ? "online" : "whole clip",
              args.has("torch") ? "LibTorch" : "fast path");
  std::printf("input labels: style %s (%s), content %s (%s)\n",
              stylizer.styles()[input_style].c_str(), style_source.c_str(),
              stylizer.contents()[content].c_str(), content_source.c_str());
  std::printf("foot slide while planted (model skeleton, cm/s): input %.2f, output %.2f%s\n",
              100.0f * slide_in, 100.0f * slide_out,
              args.has("no-foot-lock") ? " (foot lock off)" : " (foot lock on)");
  return 0;
}

}  // namespace styleerd::cli
