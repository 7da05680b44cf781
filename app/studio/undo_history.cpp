#include "app/studio/undo_history.h"

#include <cstdio>
#include <filesystem>

namespace styleerd::studio {

namespace {

std::string name_of(const std::vector<std::string>& names, int index, const char* none) {
  return index >= 0 && index < static_cast<int>(names.size()) ? names[static_cast<size_t>(index)]
                                                              : std::string(none);
}

std::string number(float value) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.2f", value);
  return buf;
}

bool same_keys(const std::vector<AlphaKey>& a, const std::vector<AlphaKey>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i].time_seconds != b[i].time_seconds || a[i].alpha != b[i].alpha) return false;
  }
  return true;
}

// "map Hand_L to LeftWrist" or "synthesize Spine" when one joint changed, "automatic joint map"
// when the overrides went, else "joint map".
std::string describe_map_change(const EditSnapshot& before, const EditSnapshot& after) {
  if (after.joint_map.empty()) return "automatic joint map";
  std::vector<std::string> changed;
  for (const auto& [model, source] : after.joint_map) {
    const auto it = before.joint_map.find(model);
    if (it == before.joint_map.end() || it->second != source) changed.push_back(model);
  }
  for (const auto& [model, source] : before.joint_map)
    if (!after.joint_map.count(model)) changed.push_back(model);
  if (changed.size() != 1 || !after.joint_map.count(changed[0])) return "joint map";
  const std::string& source = after.joint_map.at(changed[0]);
  return source.empty() ? "synthesize " + changed[0] : "map " + changed[0] + " to " + source;
}

}  // namespace

bool EditSnapshot::operator==(const EditSnapshot& o) const {
  return same_clip(o) && input_style == o.input_style && content == o.content &&
         style_a == o.style_a && style_b == o.style_b && alpha == o.alpha && mix == o.mix &&
         use_curve == o.use_curve && same_keys(curve_keys, o.curve_keys) &&
         foot_lock == o.foot_lock && follow_stride == o.follow_stride &&
         smooth_output == o.smooth_output && input_residual == o.input_residual &&
         via_neutral == o.via_neutral && lock_own_stance == o.lock_own_stance &&
         feet_follow_input == o.feet_follow_input && joint_map == o.joint_map;
}

std::string describe_change(const EditSnapshot& before, const EditSnapshot& after,
                            const std::vector<std::string>& styles,
                            const std::vector<std::string>& contents) {
  if (!before.same_clip(after)) {
    if (after.clip_path.empty()) return "open " + after.clip_name;
    return "open " + std::filesystem::path(after.clip_path).filename().string();
  }
  std::vector<std::string> changes;
  if (before.input_style != after.input_style)
    changes.push_back("input style " + name_of(styles, after.input_style, "?"));
  if (before.content != after.content)
    changes.push_back("content " + name_of(contents, after.content, "?"));
  if (before.style_a != after.style_a)
    changes.push_back("style A " + name_of(styles, after.style_a, "?"));
  if (before.style_b != after.style_b)
    changes.push_back("style B " + name_of(styles, after.style_b, "none"));
  if (before.alpha != after.alpha) changes.push_back("alpha " + number(after.alpha));
  if (before.mix != after.mix) changes.push_back("mix " + number(after.mix));
  if (!same_keys(before.curve_keys, after.curve_keys)) {
    const size_t a = before.curve_keys.size(), b = after.curve_keys.size();
    changes.push_back(b > a ? "add alpha key" : b < a ? "delete alpha key" : "move alpha key");
  }
  if (before.use_curve != after.use_curve)
    changes.push_back(after.use_curve ? "alpha curve on" : "alpha curve off");
  if (before.foot_lock != after.foot_lock)
    changes.push_back(after.foot_lock ? "foot lock on" : "foot lock off");
  if (before.follow_stride != after.follow_stride)
    changes.push_back(after.follow_stride ? "pace from the stride" : "input's pace");
  if (before.smooth_output != after.smooth_output)
    changes.push_back(after.smooth_output ? "smoothing on" : "smoothing off");
  if (before.input_residual != after.input_residual)
    changes.push_back(std::string("input detail ") + input_residual_name(after.input_residual));
  if (before.via_neutral != after.via_neutral)
    changes.push_back(after.via_neutral ? "style to style through neutral"
                                        : "style to style direct");
  if (before.lock_own_stance != after.lock_own_stance)
    changes.push_back(after.lock_own_stance ? "lock to the stylized stance"
                                            : "lock to the input's contacts");
  if (before.feet_follow_input != after.feet_follow_input)
    changes.push_back(after.feet_follow_input ? "feet follow the input's"
                                              : "feet held where they land");
  if (before.joint_map != after.joint_map) changes.push_back(describe_map_change(before, after));
  if (changes.empty()) return "edit";
  // Adding the first key also turns the curve on: one edit, named by the key.
  if (changes.size() == 2 && changes[1].starts_with("alpha curve")) return changes[0];
  if (changes.size() == 1) return changes[0];
  return std::to_string(changes.size()) + " settings";
}

void UndoHistory::reset(const EditSnapshot& current) {
  baseline_ = current;
  undo_.clear();
  redo_.clear();
}

bool UndoHistory::observe(const EditSnapshot& current, bool interacting,
                          const std::vector<std::string>& styles,
                          const std::vector<std::string>& contents) {
  if (interacting || current == baseline_) return false;
  undo_.push_back({describe_change(baseline_, current, styles, contents), baseline_});
  if (undo_.size() > kMaxSteps) undo_.erase(undo_.begin());
  redo_.clear();
  baseline_ = current;
  return true;
}

std::optional<EditSnapshot> UndoHistory::undo(const EditSnapshot& current) {
  if (undo_.empty()) return std::nullopt;
  Step step = std::move(undo_.back());
  undo_.pop_back();
  redo_.push_back({step.label, current});
  baseline_ = step.state;
  return step.state;
}

std::optional<EditSnapshot> UndoHistory::redo(const EditSnapshot& current) {
  if (redo_.empty()) return std::nullopt;
  Step step = std::move(redo_.back());
  redo_.pop_back();
  undo_.push_back({step.label, current});
  baseline_ = step.state;
  return step.state;
}

}  // namespace styleerd::studio
