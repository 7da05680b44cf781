// The Editor's joint mapping (joint_mapping.h, the Mapping panel): the view of how the current
// take maps onto the model, reassigning a joint (re-prepared and re-stylized through the same
// pipeline call as any other edit, one undo step), loading and saving map files, and the maps
// remembered per rig.
#include <cstdio>
#include <filesystem>

#include "app/studio/editor.h"
#include "core/io/joint_map_file.h"

namespace styleerd::studio {

namespace fs = std::filesystem;

void Editor::update_mapping_view() {
  const bool model = state_.model.loaded && model_skeleton_.num_joints() > 0;
  const bool new_clip = mapping_generation_ != input_generation_;
  if (!new_clip && mapping_model_ == model &&
      mapping_map_.model_to_source == state_.style.joint_map.model_to_source)
    return;
  mapping_generation_ = input_generation_;
  mapping_model_ = model;
  mapping_map_ = state_.style.joint_map;
  MappingView& v = state_.mapping;
  v.available = false;
  v.rows.clear();
  v.optional.clear();
  v.warnings.clear();
  v.error.clear();
  if (new_clip) v.refused.clear();
  const Skeleton& source = state_.input.clip.skeleton;
  v.source_joints = source.names;
  v.source_joint_count = source.num_joints();
  v.model_joint_count = model_skeleton_.num_joints();
  v.rig_key = source.num_joints() > 0 ? rig_key(source) : "";
  v.remembered = source.num_joints() > 0 && rig_maps_.has(source);
  if (new_clip) {
    // Save and Load start beside the clip, named after it.
    const fs::path dir = state_.input.path.empty() ? fs::path(state_.browser.folder)
                                                   : fs::path(state_.input.path).parent_path();
    const std::string path = (dir / (state_.input_name + ".map.json")).string();
    std::snprintf(v.path, sizeof v.path, "%s", path.c_str());
  }
  if (state_.input.empty()) return;
  if (!model) {
    v.error = "No model loaded: the mapping is made onto the model's skeleton";
    return;
  }
  Result<HumanoidMatch> match =
      check_joint_map(state_.input.clip, model_skeleton_, &state_.style.joint_map);
  if (!match) {
    v.error = match.error();
    return;
  }
  v.available = true;
  v.rows = match->joints;
  v.warnings = anatomy_warnings(model_skeleton_, source, v.rows);
  for (const JointMatch& row : v.rows)
    v.optional.push_back(model_joint_optional(model_skeleton_, row.model_joint));
}

bool Editor::refuse_mapping(const std::string& message) {
  state_.mapping.refused = message;
  state_.warn("Mapping: " + message + " (the mapping is unchanged)");
  ++script_failures_;  // counts only when a script runs
  return false;
}

bool Editor::change_joint_map(JointMap next, const std::string& what) {
  if (state_.input.empty()) return refuse_mapping(what + ": no clip is open");
  if (!state_.model.loaded) return refuse_mapping(what + ": no model is loaded");
  Result<HumanoidMatch> match = check_joint_map(state_.input.clip, model_skeleton_, &next);
  if (!match) return refuse_mapping(what + ": " + match.error());
  state_.mapping.refused.clear();
  state_.style.joint_map = std::move(next);
  remember_map();
  state_.info("Mapping: " + what);
  return true;
}

bool Editor::assign_joint(const std::string& model_joint, const std::string& source_joint) {
  const bool synthesize = source_joint == kSynthesize || source_joint.empty();
  const std::string what =
      synthesize ? "synthesize " + model_joint : "map " + model_joint + " to " + source_joint;
  if (model_skeleton_.num_joints() > 0 && model_skeleton_.find(model_joint) < 0)
    return refuse_mapping(what + ": the model has no joint '" + model_joint + "'");
  if (synthesize && model_skeleton_.num_joints() > 0 &&
      !model_joint_optional(model_skeleton_, model_joint)) {
    return refuse_mapping(what + ": " + model_joint +
                          " cannot be synthesized (only the spine, neck, shoulders and toes can)");
  }
  if (!synthesize && state_.input.clip.skeleton.find(source_joint) < 0)
    return refuse_mapping(what + ": the clip has no joint '" + source_joint + "'");
  return change_joint_map(with_assignment(state_.style.joint_map, model_joint, source_joint), what);
}

bool Editor::load_joint_map_file(const std::string& path) {
  Result<JointMap> map = read_joint_map(path);
  if (!map) return refuse_mapping("load " + path + ": " + map.error());
  return change_joint_map(std::move(map).value(), "load " + path);
}

void Editor::save_joint_map_file(const std::string& path) {
  auto fail = [&](const std::string& why) {
    state_.error("Cannot save the joint map: " + why);
    ++script_failures_;
  };
  if (state_.input.empty() || !state_.model.loaded) return fail("no clip or no model");
  Result<HumanoidMatch> match =
      check_joint_map(state_.input.clip, model_skeleton_, &state_.style.joint_map);
  if (!match) return fail(match.error());
  // The real source joints of the whole mapping (synthesized joints are never written), as
  // `styleerd map --save-map` writes them.
  if (Status s = write_joint_map(match->map, path); !s) return fail(s.error());
  state_.info("Joint map written to " + path);
}

void Editor::reset_joint_map() {
  state_.mapping.refused.clear();
  if (state_.style.joint_map.model_to_source.empty() && !state_.mapping.remembered) return;
  state_.style.joint_map = JointMap{};
  remember_map();  // automatic from now on for this rig too
  state_.info("Mapping: automatic");
}

void Editor::forget_rig_map() {
  const Skeleton& source = state_.input.clip.skeleton;
  if (Status s = rig_maps_.forget(source); !s) {
    state_.error("Cannot forget the joint map: " + s.error());
    return;
  }
  state_.mapping.remembered = false;
  state_.mapping.remembered_problem.clear();
  state_.info("Mapping: the map remembered for this rig is forgotten (this take keeps its own)");
}

void Editor::remember_map() {
  const Skeleton& source = state_.input.clip.skeleton;
  if (source.num_joints() == 0 || !rig_maps_.enabled()) return;
  const Status s = state_.style.joint_map.model_to_source.empty()
                       ? rig_maps_.forget(source)
                       : rig_maps_.save(source, state_.style.joint_map);
  if (!s) state_.warn("Cannot remember the joint map for this rig: " + s.error());
  state_.mapping.remembered = rig_maps_.has(source);
  if (s) state_.mapping.remembered_problem.clear();
}

void Editor::apply_remembered_map() {
  state_.style.joint_map = JointMap{};
  state_.mapping.remembered_problem.clear();
  const Skeleton& source = state_.input.clip.skeleton;
  Result<std::optional<JointMap>> stored = rig_maps_.load(source);
  if (!stored) {
    state_.mapping.remembered_problem = stored.error();
    state_.warn(stored.error() + "; using the automatic mapping");
    return;
  }
  if (!*stored) return;
  if (state_.model.loaded) {
    // A map that does not fit this clip (it names joints this rig does not have, or leaves a
    // required one out) is not used.
    Result<HumanoidMatch> match = check_joint_map(state_.input.clip, model_skeleton_, &**stored);
    if (!match) {
      state_.mapping.remembered_problem =
          "it does not fit " + state_.input_name + ": " + match.error();
      state_.warn("The joint map remembered for this rig (" + rig_maps_.path_for(source) +
                  ") does not fit " + state_.input_name + ": " + match.error() +
                  "; using the automatic mapping");
      return;
    }
  }
  state_.style.joint_map = std::move(**stored);
  state_.info("Mapping: the map remembered for this rig (" + rig_maps_.path_for(source) + ")");
}

}  // namespace styleerd::studio
