// styleerd map IN: how a motion file's skeleton maps onto the model skeleton.
#include <algorithm>
#include <cstdio>
#include <optional>

#include "app/cli/cli_args.h"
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

constexpr const char* kHelp =
    "usage: styleerd map IN [--save-map M.json] [--map M.json] [options]\n"
    "\n"
    "Shows how the skeleton of a motion file (BVH, glTF, GLB) maps onto the model skeleton:\n"
    "for each model joint, the input joint that drives it and how it was chosen (by its\n"
    "name, by the hierarchy and rest pose, from a map file, or synthesized from the rig's\n"
    "geometry when the rig has no such joint; synthesized joints are never written back).\n"
    "A skeleton that is not a humanoid biped is refused, with the reason.\n"
    "\n"
    "  --save-map M.json  write the mapping as a joint map file (for stylize --map)\n"
    "  --map M.json       joint map {\"joints\": {\"<model joint>\": \"<input joint>\"}}\n"
    "                     overriding the automatic matching\n"
    "  --animation I      which glTF animation to read (default 0)\n"
    "  --unit U           the BVH input's length unit: cm, m, mm, inch or metres per unit\n"
    "  --model M          model file (default: $STYLEERD_MODEL or the built-in default)\n";

}  // namespace

int run_map(const std::vector<std::string>& argv, const CliContext& /*context*/) {
  Args args(argv, {"save-map", "map", "animation", "unit", "model"}, {});
  if (args.has("help")) {
    std::fputs(kHelp, stdout);
    return 0;
  }
  if (!args.ok() || args.positional().size() != 1) {
    std::fprintf(stderr, "styleerd map: %s\n\n%s",
                 args.ok() ? "expected one input file" : args.error().c_str(), kHelp);
    return 2;
  }
  std::string error;
  ReadOptions options;
  std::vector<std::string> warnings;
  options.warnings = &warnings;
  options.animation_index = static_cast<int>(args.number_or("animation", -1, &error));
  apply_unit_option(args, &options, &error);
  if (!error.empty()) {
    std::fprintf(stderr, "styleerd map: %s\n", error.c_str());
    return 2;
  }
  auto fail = [](const std::string& message) {
    std::fprintf(stderr, "styleerd map: %s\n", message.c_str());
    return 1;
  };
  std::optional<JointMap> overrides;
  if (std::optional<std::string> m = args.value("map")) {
    Result<JointMap> loaded = read_joint_map(*m);
    if (!loaded) return fail(loaded.error());
    overrides = std::move(loaded).value();
  }
  const std::string model_path = args.value_or("model", default_model_path());
  Result<ModelFile> model = read_model_file(model_path);
  if (!model) return fail(model.error());
  const std::string& in = args.positional()[0];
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
  if (retargeter->source_up_rotation() != glm::quat(1, 0, 0, 0)) {
    std::printf("the input stands along Z: it is turned to stand along Y on the model\n");
  }
  if (std::optional<std::string> save = args.value("save-map")) {
    if (Status s = write_joint_map(match->map, *save); !s) return fail(s.error());
    std::printf("joint map written to %s\n", save->c_str());
  }
  return 0;
}

}  // namespace styleerd::cli
