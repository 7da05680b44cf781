// The flags of `styleerd stylize`, shared by its one-file form (cmd_stylize.cpp) and its batch
// form (cmd_stylize_batch.cpp): declared and parsed once, the style names checked against the
// model.
#pragma once

#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "app/cli/commands.h"
#include "app/flags/flags.h"
#include "core/io/motion_file.h"
#include "core/model/stylizer.h"
#include "core/motion/retarget.h"
#include "core/pipeline/stylize_pipeline.h"

namespace styleerd::cli {

// What the flags ask for (declared once, in declare_stylize_flags); the fields after the
// flags' are filled by parse_model_flags.
struct StylizeFlags {
  std::vector<std::string> inputs;
  std::string output;
  std::string model_path = default_model_path();
  std::string style_name;
  double alpha = 1.0;
  std::string mix;         // "S2:W" ("" when absent), checked against the model later
  std::string curve_path;  // --alpha-curve
  std::string map_path, save_map_path;
  std::string input_style, content;
  ReadOptions read_options;  // --animation, --unit (warnings: set per file)
  bool online = false, foot_lock = true, follow_stride = true, smooth_output = false,
       model_rest = false, torch = false;
  InputResidual input_residual = StylizeOptions{}.input_residual;  // --residual
  float min_knee_bend_deg = StylizeOptions{}.min_knee_bend_deg;    // --min-knee-bend
  bool via_neutral = StylizeOptions{}.via_neutral;                 // --direct-style-to-style
  bool lock_own_stance = StylizeOptions{}.lock_own_stance;         // --lock-whole-contact
  bool feet_follow_input = PipelineSettings{}.feet_follow_input;   // --feet-follow-input
  bool hinges = StylizeOptions{}.hinges;                           // --no-hinges
  // Batch form only.
  std::string ext;  // normalized by parse_motion_extension ("" when absent)
  int jobs = 0;     // 0: every hardware thread
  bool recursive = false;

  StyleCurve curve;     // after parse_model_flags
  LabelRequest labels;  // --input-style, --content (file_name: set per file)
  std::optional<JointMap> map;
};

// --residual fade|full|off into `residual` (InputResidual); another value is refused with
// "--residual: 'V' is not fade, full or off". The help gets the default appended.
inline CLI::Option* add_residual_option(CLI::App& app, InputResidual& residual,
                                        const std::string& help) {
  return app
      .add_option_function<std::string>(
          "--residual",
          [&residual](const std::string& value) {
            const std::optional<InputResidual> r = parse_input_residual(value);
            if (!r)
              throw CLI::ValidationError("--residual", "'" + value + "' is not fade, full or off");
            residual = *r;
          },
          help + " (default " + input_residual_name(StylizeOptions{}.input_residual) + ")")
      ->type_name("fade|full|off");
}

// --min-knee-bend DEG into `degrees` (FootLockOptions::min_knee_bend_deg), in [0, 180].
inline CLI::Option* add_knee_option(CLI::App& app, float& degrees) {
  return app
      .add_option("--min-knee-bend", degrees,
                  "the foot lock's IK opens a knee no straighter than DEG degrees of\n"
                  "bend, or the stylized knee's own bend where that is straighter\n"
                  "(0: as straight as a held foot needs)")
      ->type_name("DEG")
      ->check(flags::number_in({0, 180}))
      ->capture_default_str();
}

// --direct-style-to-style: clears `via_neutral` (StylizeOptions::via_neutral).
inline CLI::Option* add_direct_option(CLI::App& app, bool& via_neutral) {
  return app.add_flag_callback(
      "--direct-style-to-style", [&via_neutral] { via_neutral = false; },
      "a styled input to another style in one pass of the model (by\n"
      "default it goes through the neutral style: to neutral, then from\n"
      "neutral to the target)");
}

// --lock-whole-contact clears `on` (StylizeOptions::lock_own_stance, on by default);
// --lock-own-stance, the default, sets it. Both are refused with `lock_off` (--no-foot-lock).
inline void add_stance_option(CLI::App& app, bool& on, CLI::Option* lock_off) {
  CLI::Option* own = app.add_flag_callback(
      "--lock-own-stance", [&on] { on = true; },
      "the foot lock lets a held foot go where the output's own foot lifts\n"
      "(the default; a walking step the output's foot never stops in is held\n"
      "where that foot is lowest)");
  CLI::Option* whole = app.add_flag_callback(
      "--lock-whole-contact", [&on] { on = false; },
      "the foot lock holds a planted foot for the input's whole contact");
  whole->excludes(own);
  own->excludes(lock_off);
  whole->excludes(lock_off);
}

// --feet-follow-input: sets `on` (PipelineSettings::feet_follow_input).
inline CLI::Option* add_follow_option(CLI::App& app, bool& on) {
  return app.add_flag("--feet-follow-input", on,
                      "planted feet follow the input's feet through each contact, so the\n"
                      "legs step exactly as the input's (its contacts and foot heights, not\n"
                      "the style's gait); by default a planted foot is held where the\n"
                      "stylized foot lands");
}

// Declares every flag of `stylize` on `app`, bound to `flags`.
void declare_stylize_flags(CLI::App& app, StylizeFlags& flags);

// Prints "styleerd stylize: MESSAGE" and the help to stderr; returns 2.
int stylize_usage_error(const std::string& message);

// The flags checked against the model (--style, --mix, --input-style, --content) and the files
// they name (--alpha-curve, --map). Returns 0, else the exit code after saying why (2 for a
// bad name, 1 for a file that cannot be read).
int parse_model_flags(const Stylizer& stylizer, StylizeFlags& flags);

// The label detector stored beside the model (motion_judges.txt); none when it is absent, a
// warning when it cannot be read.
LabelDetector detector_beside(const std::string& model_path);

// Sets the LibTorch generator on the stylizer when --torch asks for it; "" or why not.
std::string use_torch_if_asked(const StylizeFlags& flags, const CliContext& context,
                               Stylizer& stylizer);

// The batch form: several inputs, folders, or -o an existing folder (cmd_stylize_batch.cpp).
int run_stylize_batch(StylizeFlags flags, const CliContext& context);

// True when the command line asks for the batch form: more than one input, an input that is a
// folder, or -o naming an existing folder or ending in '/'.
bool is_batch_request(const StylizeFlags& flags);

}  // namespace styleerd::cli
