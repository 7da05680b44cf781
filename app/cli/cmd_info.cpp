// styleerd info FILE: joints, frames, rate, duration, height and animations of a motion file;
// for a Style-ERD model file, its format version, vocabularies, skeleton and sizes.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>

#include "app/cli/commands.h"
#include "app/cli/motion_options.h"
#include "core/io/motion_file.h"
#include "core/model/model_file.h"
#include "core/motion/forward_kinematics.h"
#include "core/motion/printable_text.h"
#include "core/motion/retarget.h"

namespace styleerd::cli {

namespace {

struct InfoFlags {
  std::string path;
  ReadOptions read_options;
  bool joints = false;
};

void declare_flags(CLI::App& app, InfoFlags& flags) {
  app.footer(
      "Shows what a motion file (.bvh, .gltf, .glb) holds: joints, frames, frame rate,\n"
      "duration, character height and, for glTF, every animation by name. For a Style-ERD\n"
      "model file (any name; it starts with STYLEERD): its format version, styles (taught ones\n"
      "too), contents, skeleton, frame rate, network sizes and how it was made.");
  app.add_option("FILE", flags.path, "the motion file or Style-ERD model file")->required();
  add_fps_flag(app, flags.read_options.sample_fps,
               "rate to sample glTF animations at (default 30)");
  add_read_flags(app, flags.read_options);
  app.add_flag("--joints", flags.joints, "list every joint with its parent");
}

// The extent of the joints along `up` at one frame: the rest pose of some files (bandai2) lies
// along X, so it says little about the character's size.
float frame_height_m(const Clip& clip, int frame, glm::vec3 up) {
  std::vector<glm::vec3> positions(clip.num_joints());
  std::vector<glm::quat> rotations(clip.num_joints());
  forward_kinematics(clip, frame, positions, rotations);
  float lo = glm::dot(positions[0], up), hi = lo;
  for (const glm::vec3& p : positions) {
    lo = std::min(lo, glm::dot(p, up));
    hi = std::max(hi, glm::dot(p, up));
  }
  return hi - lo;
}

// Only a regular file is opened (a FIFO would block; read_motion_info refuses the rest).
bool is_model_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return false;
  std::ifstream in(path, std::ios::binary);
  char magic[sizeof(kModelMagic)] = {};
  in.read(magic, sizeof(magic));
  return in && std::memcmp(magic, kModelMagic, sizeof(magic)) == 0;
}

std::string joined(const std::vector<std::string>& words) {
  std::string out;
  for (const std::string& w : words) out += (out.empty() ? "" : ", ") + printable_text(w);
  return out;
}

int print_model_info(const std::string& path, bool joints) {
  Result<ModelFile> model = read_model_file(path);
  if (!model) {
    std::fprintf(stderr, "styleerd info: %s\n", model.error().c_str());
    return 1;
  }
  const ModelFile& m = *model;
  std::printf("file:       %s\n", path.c_str());
  std::printf("model:      Style-ERD, format version %u\n", m.format_version);
  std::printf("styles:     %zu: %s (neutral: %s)\n", m.styles.size(), joined(m.styles).c_str(),
              printable_text(m.neutral_style).c_str());
  std::printf("contents:   %zu: %s\n", m.contents.size(), joined(m.contents).c_str());
  std::printf("joints:     %d\n", m.skeleton.num_joints());
  std::printf("fps:        %g\n", m.fps);
  std::printf(
      "network:    latent %d, encoder %d, neutral branch %d layers, style branches %d "
      "layers\n",
      m.network.latent_dim, m.network.encoder_hidden, m.network.neutral_layers,
      m.network.style_layers);
  std::printf("weights:    %zu bytes\n", m.weights.size());
  const std::string notes = m.notes.substr(0, m.notes.find('\n'));
  std::printf("made by:    %s\n", printable_text(notes).c_str());
  // Later lines of the notes (a taught style's command follows its model's).
  for (size_t at = m.notes.find('\n'); at != std::string::npos;) {
    const size_t next = m.notes.find('\n', at + 1);
    const std::string line =
        m.notes.substr(at + 1, next == std::string::npos ? next : next - at - 1);
    if (line.rfind("styleerd teach", 0) == 0)
      std::printf("            %s\n", printable_text(line).c_str());
    at = next;
  }
  if (joints) {
    for (int j = 0; j < m.skeleton.num_joints(); ++j) {
      std::printf("  %3d %-32s parent %s\n", j, printable_text(m.skeleton.names[j]).c_str(),
                  m.skeleton.parents[j] < 0
                      ? "-"
                      : printable_text(m.skeleton.names[m.skeleton.parents[j]]).c_str());
    }
  }
  return 0;
}

int run_info(InfoFlags& flags) {
  std::vector<std::string> warnings;
  ReadOptions& options = flags.read_options;
  options.warnings = &warnings;
  const std::string& path = flags.path;
  if (is_model_file(path)) return print_model_info(path, flags.joints);
  Result<MotionFileInfo> info = read_motion_info(path);
  if (!info) {
    std::fprintf(stderr, "styleerd info: %s\n", info.error().c_str());
    return 1;
  }
  Result<Clip> clip = read_motion(path, options);
  if (!clip) {
    std::fprintf(stderr, "styleerd info: %s\n", clip.error().c_str());
    return 1;
  }
  print_read_warnings(warnings, "info");
  std::printf("file:       %s\n", path.c_str());
  std::printf("joints:     %d\n", clip->num_joints());
  std::printf("frames:     %d\n", clip->num_frames());
  std::printf("fps:        %g\n", clip->fps);
  std::printf("duration:   %.3f s\n", clip->duration_seconds());
  // Heights along the body's up axis: Z for a Z-up file (a humanoid whose head is along Z).
  const glm::quat upright = upright_rotation(*clip);
  const glm::vec3 up = glm::conjugate(upright) * glm::vec3(0.0f, 1.0f, 0.0f);
  const char* axis = std::abs(up.z) > 0.5f ? ", Z up" : "";
  if (clip->num_frames() > 0) {
    std::printf("height:     %.3f m (frame 0), %.3f m (rest pose)%s\n",
                frame_height_m(*clip, 0, up), rest_height_m(clip->skeleton, up), axis);
  } else {
    std::printf("height:     %.3f m (rest pose)%s\n", rest_height_m(clip->skeleton, up), axis);
  }
  std::printf("unit:       %s (%g m per file unit)\n",
              length_unit_name(clip->source.metres_per_unit).c_str(), clip->source.metres_per_unit);
  std::printf("animations: %zu\n", info->animation_names.size());
  for (size_t i = 0; i < info->animation_names.size(); ++i) {
    std::printf("  [%zu] %s\n", i, printable_text(info->animation_names[i]).c_str());
  }
  if (flags.joints) {
    const Skeleton& s = clip->skeleton;
    for (int j = 0; j < s.num_joints(); ++j) {
      // Names come from the file: escaped, so none can drive the terminal.
      std::printf("  %3d %-32s parent %s\n", j, printable_text(s.names[j]).c_str(),
                  s.parents[j] < 0 ? "-" : printable_text(s.names[s.parents[j]]).c_str());
    }
  }
  return 0;
}

}  // namespace

CommandRun info_command(CLI::App& app) {
  auto flags = std::make_shared<InfoFlags>();
  declare_flags(app, *flags);
  return [flags](const std::vector<std::string>&, const CliContext&) { return run_info(*flags); };
}

}  // namespace styleerd::cli
