// styleerd map IN: how a motion file's skeleton maps onto the model skeleton.
#include <algorithm>
#include <cstdio>
#include <memory>
#include <optional>

#include "app/cli/commands.h"
#include "app/cli/motion_options.h"
#include "core/io/joint_map_file.h"
#include "core/io/motion_file.h"
#include "core/model/model_file.h"
#include "core/model/stylizer.h"
#include "core/motion/humanoid_match.h"
#include "core/motion/retarget.h"

namespace styleerd::cli {

namespace {

struct MapFlags {
  std::string in, map_path, save_map_path, model_path = default_model_path();
  ReadOptions read_options;
};

void declare_flags(CLI::App& app, MapFlags& flags) {
  app.footer(
      "Shows how the skeleton of a motion file (BVH, glTF, GLB) maps onto the model skeleton:\n"
      "for each model joint, the input joint that drives it and how it was chosen (by its\n"
      "name, by the hierarchy and rest pose, from a map file, or synthesized from the rig's\n"
      "geometry when the rig has no such joint; synthesized joints are never written back).\n"
      "A skeleton that is not a humanoid biped is refused, with the reason. A mapping that is\n"
      "accepted but that no body has (a joint not below the one driving its parent, one input\n"
      "joint for two model joints) is used, with a warning that names the joints.");
  app.add_option("IN", flags.in, "the motion file")->required();
  app.add_option("--save-map", flags.save_map_path,
                 "write the mapping as a joint map file (for stylize --map)")
      ->type_name("M.json");
  add_map_flag(app, flags.map_path);
  add_read_flags(app, flags.read_options);
  add_model_flag(app, flags.model_path);
}

int run_map(MapFlags& flags) {
  ReadOptions& options = flags.read_options;
  std::vector<std::string> warnings;
  options.warnings = &warnings;
  auto fail = [](const std::string& message) {
    std::fprintf(stderr, "styleerd map: %s\n", message.c_str());
    return 1;
  };
  std::optional<JointMap> overrides;
  if (!flags.map_path.empty()) {
    Result<JointMap> loaded = read_joint_map(flags.map_path);
    if (!loaded) return fail(loaded.error());
    overrides = std::move(loaded).value();
  }
  Result<ModelFile> model = read_model_file(flags.model_path);
  if (!model) return fail(model.error());
  const std::string& in = flags.in;
  Result<Clip> clip = read_motion(in, options);
  if (!clip) return fail(clip.error());
  print_read_warnings(warnings, "map");
  Result<HumanoidMatch> match =
      match_humanoid(clip->skeleton, model->skeleton, overrides ? &*overrides : nullptr, &*clip);
  if (!match) return fail(in + ": " + match.error());
  // The same checks stylize makes before it works on the clip.
  Result<Retargeter> retargeter =
      Retargeter::create(clip->skeleton, model->skeleton, match->map, &*clip);
  if (!retargeter) return fail(in + ": " + retargeter.error());

  std::printf("%s: %d joints onto the model's %d\n", in.c_str(), clip->num_joints(),
              model->skeleton.num_joints());
  size_t width = 0;
  for (const JointMatch& j : match->joints) width = std::max(width, j.model_joint.size());
  for (const JointMatch& j : match->joints) {
    const std::string source = j.method == MatchMethod::kSynthesized ? "(" + j.detail + ")"
                               : j.method == MatchMethod::kUndriven  ? std::string("-")
                                                                     : j.source_joint;
    std::printf("  %-*s  %-32s %s\n", static_cast<int>(width), j.model_joint.c_str(),
                source.c_str(), match_method_name(j.method));
  }
  // Accepted, but no body is built so (a map that puts the chest on a shoulder): said, not
  // refused, as the editor's Mapping panel says it.
  for (const std::string& w : anatomy_warnings(model->skeleton, clip->skeleton, match->joints))
    std::fprintf(stderr, "styleerd map: warning: %s\n", w.c_str());
  if (retargeter->source_up_rotation() != glm::quat(1, 0, 0, 0)) {
    std::printf("the input stands along Z: it is turned to stand along Y on the model\n");
  }
  if (const std::string& save = flags.save_map_path; !save.empty()) {
    if (Status s = write_joint_map(match->map, save); !s) return fail(s.error());
    std::printf("joint map written to %s\n", save.c_str());
  }
  return 0;
}

}  // namespace

CommandRun map_command(CLI::App& app) {
  auto flags = std::make_shared<MapFlags>();
  declare_flags(app, *flags);
  return [flags](const std::vector<std::string>&, const CliContext&) { return run_map(*flags); };
}

}  // namespace styleerd::cli
