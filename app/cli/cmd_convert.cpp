// styleerd convert IN OUT: BVH <-> glTF/GLB, formats chosen by extension.
#include <cstdio>
#include <optional>

#include "app/cli/cli_args.h"
#include "app/cli/commands.h"
#include "app/cli/motion_options.h"
#include "core/io/input_limits.h"
#include "core/io/motion_file.h"
#include "core/motion/resample.h"

namespace styleerd::cli {

namespace {

constexpr const char* kHelp =
    "usage: styleerd convert IN OUT [--fps N] [--animation I] [--unit U]\n"
    "\n"
    "Converts a motion file between BVH, glTF (.gltf) and binary glTF (.glb); formats\n"
    "follow the extensions. OUT is written only when the whole conversion succeeds.\n"
    "\n"
    "  --fps N        output frame rate (default: the input's; glTF input at the rate a\n"
    "                 StyleERD export stored in it, otherwise 30)\n"
    "  --animation I  which glTF animation to convert (default 0)\n"
    "  --unit U       the BVH input's length unit: cm, m, mm, inch or a number of metres\n"
    "                 per unit (default: guessed from the character's height). A BVH\n"
    "                 output is written in the input's unit.\n";

}  // namespace

int run_convert(const std::vector<std::string>& argv, const CliContext& /*context*/) {
  Args args(argv, {"fps", "animation", "unit"}, {});
  if (args.has("help")) {
    std::fputs(kHelp, stdout);
    return 0;
  }
  if (!args.ok() || args.positional().size() != 2) {
    std::fprintf(stderr, "styleerd convert: %s\n\n%s",
                 args.ok() ? "expected IN and OUT" : args.error().c_str(), kHelp);
    return 2;
  }
  std::string error;
  const double fps = args.number_or("fps", 0.0, &error);
  ReadOptions options;
  std::vector<std::string> warnings;
  options.warnings = &warnings;
  options.sample_fps = fps;
  options.animation_index = static_cast<int>(args.number_or("animation", -1, &error));
  if (error.empty() && args.has("fps") && !(fps > 0.0 && fps <= 1000.0)) {
    error = "--fps must be between 0 and 1000";
  }
  apply_unit_option(args, &options, &error);
  if (!error.empty()) {
    std::fprintf(stderr, "styleerd convert: %s\n", error.c_str());
    return 2;
  }
  const std::string& in = args.positional()[0];
  const std::string& out = args.positional()[1];
  Result<Clip> clip = read_motion(in, options);
  if (!clip) {
    std::fprintf(stderr, "styleerd convert: %s\n", clip.error().c_str());
    return 1;
  }
  print_read_warnings(warnings, "convert");
  if (fps > 0.0 && fps != clip->fps) {
    if (clip->duration_seconds() * fps + 1.0 > static_cast<double>(kMaxFrames)) {
      std::fprintf(stderr, "styleerd convert: %s: %.0f s at %g fps is more than %lld frames\n",
                   in.c_str(), clip->duration_seconds(), fps, static_cast<long long>(kMaxFrames));
      return 1;
    }
    *clip = resample(*clip, fps);
  }
  if (Status status = write_motion(*clip, out); !status) {
    std::fprintf(stderr, "styleerd convert: %s\n", status.error().c_str());
    return 1;
  }
  std::printf("%s -> %s (%d joints, %d frames at %g fps)\n", in.c_str(), out.c_str(),
              clip->num_joints(), clip->num_frames(), clip->fps);
  return 0;
}

}  // namespace styleerd::cli
