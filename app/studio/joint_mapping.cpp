#include "app/studio/joint_mapping.h"

#include <cstdint>
#include <cstdio>
#include <filesystem>

#include "core/io/joint_map_file.h"
#include "core/motion/retarget.h"

namespace styleerd::studio {

namespace fs = std::filesystem;

Result<HumanoidMatch> check_joint_map(const Clip& source, const Skeleton& model,
                                      const JointMap* overrides) {
  const JointMap* given = overrides && !overrides->model_to_source.empty() ? overrides : nullptr;
  Result<HumanoidMatch> match = match_humanoid(source.skeleton, model, given, &source);
  if (!match) return match;
  Result<Retargeter> retargeter = Retargeter::create(source.skeleton, model, match->map, &source);
  if (!retargeter) return Error{retargeter.error()};
  return match;
}

JointMap with_assignment(const JointMap& overrides, const std::string& model_joint,
                         const std::string& source_joint) {
  JointMap out = overrides;
  out.model_to_source[model_joint] = source_joint == kSynthesize ? std::string() : source_joint;
  return out;
}

bool model_joint_optional(const Skeleton& model, const std::string& model_joint) {
  Result<HumanoidRoles> roles = find_model_roles(model);
  if (!roles) return false;
  const int m = model.find(model_joint);
  for (int role = 0; role < kNumHumanoidRoles; ++role) {
    if (m >= 0 && roles->joint[role] == m) return humanoid_role_optional(role);
  }
  return false;
}

std::string rig_key(const Skeleton& skeleton) {
  std::uint64_t h = 14695981039346656037ull;
  auto add = [&h](unsigned char byte) {
    h ^= byte;
    h *= 1099511628211ull;
  };
  for (int j = 0; j < skeleton.num_joints(); ++j) {
    for (char c : skeleton.names[static_cast<size_t>(j)]) add(static_cast<unsigned char>(c));
    add(0);  // ends the name: "ab"+"c" differs from "a"+"bc"
    const std::uint32_t parent =
        static_cast<std::uint32_t>(skeleton.parents[static_cast<size_t>(j)]);
    for (int shift = 0; shift < 32; shift += 8) add(static_cast<unsigned char>(parent >> shift));
  }
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(h));
  return text;
}

std::string RigMapStore::path_for(const Skeleton& skeleton) const {
  return (fs::path(folder_) / (rig_key(skeleton) + ".json")).string();
}

bool RigMapStore::has(const Skeleton& skeleton) const {
  std::error_code ec;
  return enabled() && fs::is_regular_file(path_for(skeleton), ec);
}

Result<std::optional<JointMap>> RigMapStore::load(const Skeleton& skeleton) const {
  if (!has(skeleton)) return std::optional<JointMap>();
  Result<JointMap> map = read_joint_map(path_for(skeleton));
  if (!map) return Error{"remembered joint map: " + map.error()};
  return std::optional<JointMap>(std::move(map).value());
}

Status RigMapStore::save(const Skeleton& skeleton, const JointMap& map) const {
  if (!enabled()) return Error{"no settings folder to remember the joint map in"};
  std::error_code ec;
  fs::create_directories(folder_, ec);
  if (ec) return Error{folder_ + ": cannot create the folder (" + ec.message() + ")"};
  return write_joint_map(map, path_for(skeleton));
}

Status RigMapStore::forget(const Skeleton& skeleton) const {
  if (!enabled()) return Status::Ok();
  std::error_code ec;
  fs::remove(path_for(skeleton), ec);
  if (ec) return Error{path_for(skeleton) + ": cannot remove (" + ec.message() + ")"};
  return Status::Ok();
}

}  // namespace styleerd::studio
