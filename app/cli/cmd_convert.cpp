// styleerd convert IN OUT: BVH <-> glTF/GLB, formats chosen by extension; --mirror.
#include <cstdio>
#include <memory>

#include "app/cli/commands.h"
#include "app/cli/motion_options.h"
#include "core/io/input_limits.h"
#include "core/io/motion_file.h"
#include "core/model/stylizer.h"
#include "core/motion/resample.h"
#include "core/pipeline/mirror_take.h"

namespace styleerd::cli {

namespace {

struct ConvertFlags {
  std::string in, out;
  double fps = 0.0;  // 0: the input's
  bool mirror = false;
  std::string model_path = default_model_path();
  ReadOptions read_options;
};

void declare_flags(CLI::App& app, ConvertFlags& flags) {
  app.footer(
      "Converts a motion file between BVH, glTF (.gltf) and binary glTF (.glb); formats\n"
      "follow the extensions. OUT is written only when the whole conversion succeeds. A BVH\n"
      "output is written in the input's length unit.");
  app.add_option("IN", flags.in, "the motion file to read")->required();
  app.add_option("OUT", flags.out, "the file to write")->required();
  add_fps_flag(app, flags.fps,
               "output frame rate (default: the input's; glTF input at the rate a\n"
               "StyleERD export stored in it, otherwise 30)");
  app.add_flag("--mirror", flags.mirror,
               "mirror the motion left for right: each left joint plays its right partner's\n"
               "motion and the other way round (partners by name: _L/_R, Left/Right ..., else\n"
               "by where they hang), the world reflected across the character's left-right\n"
               "axis at rest");
  add_model_flag(app, flags.model_path);
  add_read_flags(app, flags.read_options);
}

int run_convert(ConvertFlags& flags) {
  const double fps = flags.fps;
  ReadOptions& options = flags.read_options;
  std::vector<std::string> warnings;
  options.warnings = &warnings;
  options.sample_fps = fps;
  const std::string& in = flags.in;
  const std::string& out = flags.out;
  Result<Clip> clip = read_motion(in, options);
  if (!clip) {
    std::fprintf(stderr, "styleerd convert: %s\n", clip.error().c_str());
    return 1;
  }
  print_read_warnings(warnings, "convert");
  std::string mirror_note;
  if (flags.mirror) {
    Result<MirroredClip> m = mirror_for_user(*clip, flags.model_path);
    if (!m) {
      std::fprintf(stderr, "styleerd convert: %s: %s\n", in.c_str(), m.error().c_str());
      return 1;
    }
    *clip = std::move(m->clip);
    mirror_note = ", " + m->how;
  }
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
  std::printf("%s -> %s (%d joints, %d frames at %g fps%s)\n", in.c_str(), out.c_str(),
              clip->num_joints(), clip->num_frames(), clip->fps, mirror_note.c_str());
  return 0;
}

}  // namespace

CommandRun convert_command(CLI::App& app) {
  auto flags = std::make_shared<ConvertFlags>();
  declare_flags(app, *flags);
  return
      [flags](const std::vector<std::string>&, const CliContext&) { return run_convert(*flags); };
}

}  // namespace styleerd::cli
