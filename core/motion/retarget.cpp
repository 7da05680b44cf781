#include "core/motion/retarget.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>

#include "core/motion/forward_kinematics.h"
#include "core/motion/humanoid_match.h"

namespace styleerd {

namespace {

glm::quat frame_rotation(glm::vec3 primary, glm::vec3 secondary) {
  const glm::vec3 x = glm::normalize(primary);
  glm::vec3 y = secondary - glm::dot(secondary, x) * x;
  if (glm::length(y) < 1e-6f) {
    // secondary parallel to primary: any perpendicular will do
    y = std::abs(x.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
    y -= glm::dot(y, x) * x;
  }
  y = glm::normalize(y);
  const glm::vec3 z = glm::cross(x, y);
  return glm::normalize(glm::quat_cast(glm::mat3(x, y, z)));
}

// Where a role's bone points: toward the first aim role found at a different place, else
// along the bone that ends at the joint.
struct AimRule {
  std::array<int, 3> aims;
  int from_parent_role;  // direction parent role -> this role when no aim is usable
  bool arm;              // arms twist about the body's forward axis, the rest about left
};

AimRule aim_rule(int role) {
  switch (role) {
    case kRoleHips:
      return {{kRoleSpine, kRoleChest, kRoleNeck}, -1, false};
    case kRoleSpine:
      return {{kRoleChest, kRoleNeck, kRoleHead}, kRoleHips, false};
    case kRoleChest:
      return {{kRoleNeck, kRoleHead, -1}, kRoleSpine, false};
    case kRoleNeck:
      return {{kRoleHead, -1, -1}, kRoleChest, false};
    case kRoleHead:
      return {{-1, -1, -1}, kRoleNeck, false};
    case kRoleShoulderL:
      return {{kRoleUpperArmL, kRoleLowerArmL, -1}, kRoleChest, true};
    case kRoleUpperArmL:
      return {{kRoleLowerArmL, kRoleHandL, -1}, kRoleShoulderL, true};
    case kRoleLowerArmL:
      return {{kRoleHandL, -1, -1}, kRoleUpperArmL, true};
    case kRoleHandL:
      return {{-1, -1, -1}, kRoleLowerArmL, true};
    case kRoleShoulderR:
      return {{kRoleUpperArmR, kRoleLowerArmR, -1}, kRoleChest, true};
    case kRoleUpperArmR:
      return {{kRoleLowerArmR, kRoleHandR, -1}, kRoleShoulderR, true};
    case kRoleLowerArmR:
      return {{kRoleHandR, -1, -1}, kRoleUpperArmR, true};
    case kRoleHandR:
      return {{-1, -1, -1}, kRoleLowerArmR, true};
    case kRoleUpperLegL:
      return {{kRoleLowerLegL, kRoleFootL, -1}, kRoleHips, false};
    case kRoleLowerLegL:
      return {{kRoleFootL, kRoleToesL, -1}, kRoleUpperLegL, false};
    case kRoleFootL:
      return {{kRoleToesL, -1, -1}, kRoleLowerLegL, false};
    case kRoleToesL:
      return {{-1, -1, -1}, kRoleFootL, false};
    case kRoleUpperLegR:
      return {{kRoleLowerLegR, kRoleFootR, -1}, kRoleHips, false};
    case kRoleLowerLegR:
      return {{kRoleFootR, kRoleToesR, -1}, kRoleUpperLegR, false};
    case kRoleFootR:
      return {{kRoleToesR, -1, -1}, kRoleLowerLegR, false};
    default:
      return {{kRoleFootR, -1, -1}, kRoleLowerLegR, false};  // kRoleToesR
  }
}

struct BodyFrame {
  glm::vec3 up, left;
};

using RolePositions = std::array<std::optional<glm::vec3>, kNumHumanoidRoles>;

BodyFrame body_frame(const RolePositions& p) {
  const int top = p[kRoleNeck] ? kRoleNeck : kRoleHead;
  BodyFrame b;
  b.up = glm::normalize(*p[top] - *p[kRoleHips]);
  glm::vec3 left =
      (*p[kRoleUpperLegL] - *p[kRoleUpperLegR]) + (*p[kRoleUpperArmL] - *p[kRoleUpperArmR]);
  left -= glm::dot(left, b.up) * b.up;
  b.left = glm::normalize(left);
  return b;
}

// The share of the way from a to b at which the model has joint m (by bone lengths).
float share_between(const std::vector<glm::vec3>& p, int a, int m, int b) {
  const float first = glm::length(p[m] - p[a]);
  const float total = first + glm::length(p[b] - p[m]);
  return total > 1e-6f ? first / total : 0.5f;
}

std::string role_list(const std::vector<int>& roles) {
  std::string out;
  for (int role : roles) out += (out.empty() ? "" : ", ") + std::string(humanoid_role_name(role));
  return out;
}

}  // namespace

const std::vector<std::string>& required_model_joints() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (int role = 0; role < kNumHumanoidRoles; ++role) {
      if (!humanoid_role_optional(role)) out.push_back(humanoid_role_name(role));
    }
    return out;
  }();
  return names;
}

Result<JointMap> match_joints(const Skeleton& source, const Skeleton& model,
                              const JointMap* overrides) {
  Result<HumanoidMatch> match = match_humanoid(source, model, overrides);
  if (!match) return Error{match.error()};
  return std::move(match->map);
}

glm::quat upright_rotation(const Skeleton& skeleton, int hips, int head, const Clip* clip) {
  const int n = skeleton.num_joints();
  if (hips < 0 || head < 0 || hips >= n || head >= n) return glm::quat(1, 0, 0, 0);
  glm::vec3 up(0.0f);
  std::vector<glm::vec3> pos(n);
  std::vector<glm::quat> rot(n);
  if (clip && clip->num_frames() > 0 && clip->num_joints() == n) {
    const int frames = clip->num_frames();
    const int step = std::max(1, frames / 32);
    for (int f = 0; f < frames; f += step) {
      forward_kinematics(*clip, f, pos, rot);
      const glm::vec3 d = pos[head] - pos[hips];
      if (glm::length(d) > 1e-6f) up += glm::normalize(d);
    }
  } else {
    rest_pose_kinematics(skeleton, pos, rot);
    up = pos[head] - pos[hips];
  }
  if (glm::length(up) > 1e-6f && std::abs(glm::normalize(up).z) > 0.8f) {
    return glm::angleAxis(up.z > 0 ? -1.5707964f : 1.5707964f, glm::vec3(1, 0, 0));
  }
  return glm::quat(1, 0, 0, 0);
}

glm::quat upright_rotation(const Clip& clip) {
  Result<HumanoidRoles> roles = find_humanoid_roles(clip.skeleton, &clip);
  if (!roles) return glm::quat(1, 0, 0, 0);
  return upright_rotation(clip.skeleton, roles->joint[kRoleHips], roles->joint[kRoleHead], &clip);
}

Result<Retargeter> Retargeter::create(const Skeleton& source, const Skeleton& model,
                                      const JointMap& map, const Clip* reference) {
  if (std::string problem = source.validate(); !problem.empty()) {
    return Error{"source skeleton: " + problem};
  }
  if (std::string problem = model.validate(); !problem.empty()) {
    return Error{"model skeleton: " + problem};
  }
  Result<HumanoidRoles> model_roles = find_model_roles(model);
  if (!model_roles) return Error{"model skeleton: " + model_roles.error()};
  const RoleJoints& mr = model_roles->joint;
  if (mr[kRoleHips] != 0) return Error{"model skeleton: its root must be the hips"};

  Retargeter rt;
  rt.source_ = source;
  rt.model_ = model;
  rt.map_ = map;
  const int ns = source.num_joints(), nm = model.num_joints();
  rt.source_of_.assign(nm, -1);
  rt.model_of_.assign(ns, -1);
  rt.driver_.assign(nm, Driver{});
  for (const auto& [m_name, s_name] : map.model_to_source) {
    const int m = model.find(m_name), s = source.find(s_name);
    if (m < 0) return Error{"joint map: no model joint '" + m_name + "'"};
    if (s < 0) return Error{"joint map: no source joint '" + s_name + "'"};
    if (rt.model_of_[s] >= 0) {
      return Error{"joint map: source joint '" + s_name + "' drives two model joints"};
    }
    rt.source_of_[m] = s;
    rt.model_of_[s] = m;
    rt.driver_[m] = {s, s, 0.0f};
  }

  // Roles as the model skeleton defines them, with the source joints from the map.
  RoleJoints sr;
  std::vector<int> missing;
  for (int role = 0; role < kNumHumanoidRoles; ++role) {
    sr[role] = mr[role] >= 0 ? rt.source_of_[mr[role]] : -1;
    if (!humanoid_role_optional(role) && sr[role] < 0) missing.push_back(role);
  }
  if (!missing.empty()) {
    return Error{"cannot map the skeleton onto the model: no joint found for " +
                 role_list(missing)};
  }
  rt.source_hips_ = sr[kRoleHips];

  std::vector<glm::vec3> s_pos(ns), m_pos(nm);
  rt.source_rest_world_.resize(ns);
  rt.model_rest_world_.resize(nm);
  rest_pose_kinematics(source, s_pos, rt.source_rest_world_);
  rest_pose_kinematics(model, m_pos, rt.model_rest_world_);

  rt.up_ = upright_rotation(source, sr[kRoleHips], sr[kRoleHead], reference);
  for (int j = 0; j < ns; ++j) {
    s_pos[j] = rt.up_ * s_pos[j];
    rt.source_rest_world_[j] = glm::normalize(rt.up_ * rt.source_rest_world_[j]);
  }

  RolePositions sp, mp;
  for (int role = 0; role < kNumHumanoidRoles; ++role) {
    if (sr[role] >= 0) sp[role] = s_pos[sr[role]];
    if (mr[role] >= 0) mp[role] = m_pos[mr[role]];
  }

  auto leg_length = [](const RolePositions& p) {
    float total = 0;
    for (int base : {kRoleUpperLegL, kRoleUpperLegR}) {
      total += glm::length(*p[base + 1] - *p[base]) + glm::length(*p[base + 2] - *p[base + 1]);
    }
    return total / 2;
  };
  const float source_leg = leg_length(sp);
  const float model_leg = leg_length(mp);
  if (!(source_leg > 1e-4f)) return Error{"source skeleton: its legs have no length at rest"};
  rt.scale_ = model_leg / source_leg;

  const BodyFrame sb = body_frame(sp);
  const BodyFrame mb = body_frame(mp);
  // Model body axes -> source body axes, for offsets the source rig does not have.
  const glm::quat model_to_source_body =
      frame_rotation(sb.up, sb.left) * glm::conjugate(frame_rotation(mb.up, mb.left));

  // Synthesized joints for the optional roles the map leaves out.
  auto synthesize_between = [&](int role, int from_role, int to_role, float turn) {
    const int m = mr[role];
    if (m < 0 || sr[role] >= 0 || mr[from_role] < 0 || mr[to_role] < 0) return;
    const float f = share_between(m_pos, mr[from_role], m, mr[to_role]);
    sp[role] = glm::mix(*sp[from_role], *sp[to_role], f);
    rt.driver_[m] = {sr[from_role], turn > 0 ? sr[to_role] : sr[from_role], turn};
  };
  synthesize_between(kRoleSpine, kRoleHips, kRoleChest, 0.5f);
  synthesize_between(kRoleNeck, kRoleChest, kRoleHead, 0.5f);
  synthesize_between(kRoleShoulderL, kRoleChest, kRoleUpperArmL, 0.0f);
  synthesize_between(kRoleShoulderR, kRoleChest, kRoleUpperArmR, 0.0f);
  for (int toes : {kRoleToesL, kRoleToesR}) {
    const int m = mr[toes], foot = sr[toes - 1];
    if (m < 0 || sr[toes] >= 0 || mr[toes - 1] < 0) continue;
    glm::vec3 offset = model_to_source_body * (m_pos[m] - m_pos[mr[toes - 1]]) / rt.scale_;
    // A BVH End Site below the foot points at the tip of the foot: its direction, unless it
    // points mostly down.
    if (const std::optional<glm::vec3>& end = source.end_sites[foot];
        end && glm::length(*end) > 0.01f) {
      const glm::vec3 dir = glm::normalize(rt.source_rest_world_[foot] * *end);
      if (std::abs(glm::dot(dir, sb.up)) < 0.7f) offset = dir * glm::length(offset);
    }
    sp[toes] = *sp[toes - 1] + offset;
    rt.driver_[m] = {foot, foot, 0.0f};
    rt.synthesized_toes_.push_back({foot, offset});
  }

  auto bone = [](const RolePositions& p, int role,
                 const AimRule& rule) -> std::optional<glm::vec3> {
    for (int aim : rule.aims) {
      if (aim < 0 || !p[aim]) continue;
      const glm::vec3 d = *p[aim] - *p[role];
      if (glm::length(d) > 1e-4f) return d;
    }
    int parent_role = rule.from_parent_role;
    while (parent_role >= 0 && !p[parent_role])
      parent_role = aim_rule(parent_role).from_parent_role;
    if (parent_role >= 0) {
      const glm::vec3 d = *p[role] - *p[parent_role];
      if (glm::length(d) > 1e-4f) return d;
    }
    return std::nullopt;
  };
  const glm::vec3 s_forward = glm::cross(sb.left, sb.up), m_forward = glm::cross(mb.left, mb.up);
  rt.align_.assign(nm, glm::quat(1, 0, 0, 0));
  for (int role = 0; role < kNumHumanoidRoles; ++role) {
    const int m = mr[role];
    if (m < 0 || !sp[role]) continue;
    const AimRule rule = aim_rule(role);
    const std::optional<glm::vec3> ds = bone(sp, role, rule);
    const std::optional<glm::vec3> dm = bone(mp, role, rule);
    if (!ds || !dm) continue;  // no bone to compare: rest orientations taken as they are
    const glm::quat fs = frame_rotation(*ds, rule.arm ? s_forward : sb.left);
    const glm::quat fm = frame_rotation(*dm, rule.arm ? m_forward : mb.left);
    rt.align_[m] = glm::normalize(fs * glm::conjugate(fm));
  }
  // Model joints driven by source joints outside the roles (from a map file) align like
  // their nearest driven ancestor.
  for (int m = 1; m < nm; ++m) {
    bool is_role = false;
    for (int role = 0; role < kNumHumanoidRoles; ++role) is_role |= mr[role] == m;
    if (!is_role && rt.source_of_[m] >= 0) rt.align_[m] = rt.align_[model.parents[m]];
  }

  if (reference) {
    if (reference->num_joints() != ns) {
      return Error{"retarget: the reference clip is not on the source skeleton"};
    }
    float floor_y = std::numeric_limits<float>::max();
    std::vector<glm::vec3> pos(ns);
    std::vector<glm::quat> rot(ns);
    for (int f = 0; f < reference->num_frames(); ++f) {
      forward_kinematics(*reference, f, pos, rot);
      for (int role : {kRoleFootL, kRoleToesL, kRoleFootR, kRoleToesR}) {
        if (sr[role] >= 0) floor_y = std::min(floor_y, (rt.up_ * pos[sr[role]]).y);
      }
      for (const SynthesizedToe& toe : rt.synthesized_toes_) {
        const glm::quat turn =
            rt.up_ * rot[toe.foot] * glm::conjugate(rt.source_rest_world_[toe.foot]);
        floor_y = std::min(floor_y, (rt.up_ * pos[toe.foot] + turn * toe.offset_m).y);
      }
    }
    if (reference->num_frames() > 0) rt.source_floor_y_m_ = floor_y;
  }
  return rt;
}

Result<Clip> Retargeter::to_model(const Clip& source_clip) const {
  const int ns = source_.num_joints(), nm = model_.num_joints();
  if (source_clip.num_joints() != ns || source_clip.skeleton.names != source_.names) {
    return Error{"retarget: the clip '" + source_clip.name + "' is not on the source skeleton"};
  }
  Clip out;
  out.name = source_clip.name;
  out.skeleton = model_;
  out.fps = source_clip.fps;
  out.resize(source_clip.num_frames());
  std::vector<glm::vec3> s_pos(ns);
  std::vector<glm::quat> s_rot(ns), m_rot(nm);
  const glm::vec3 floor(0, source_floor_y_m_, 0);
  auto turn = [&](int s) { return up_ * s_rot[s] * glm::conjugate(source_rest_world_[s]); };
  for (int f = 0; f < source_clip.num_frames(); ++f) {
    forward_kinematics(source_clip, f, s_pos, s_rot);
    std::span<glm::quat> local = out.rotations(f);
    for (int m = 0; m < nm; ++m) {
      const Driver& d = driver_[m];
      const int p = model_.parents[m];
      if (d.a >= 0) {
        const glm::quat delta = d.a == d.b ? turn(d.a) : glm::slerp(turn(d.a), turn(d.b), d.t);
        m_rot[m] = glm::normalize(delta * align_[m] * model_rest_world_[m]);
      } else {
        const glm::quat parent = p >= 0 ? m_rot[p] : glm::quat(1, 0, 0, 0);
        m_rot[m] = glm::normalize(parent * model_.rest_rotations[m]);
      }
      local[m] = p >= 0 ? glm::normalize(glm::conjugate(m_rot[p]) * m_rot[m]) : m_rot[m];
    }
    out.root_translations[f] = scale_ * (up_ * s_pos[source_hips_] - floor);
  }
  return out;
}

Result<Clip> Retargeter::to_source(const Clip& model_clip, const Clip& source_input) const {
  const int ns = source_.num_joints(), nm = model_.num_joints();
  if (model_clip.num_joints() != nm || model_clip.skeleton.names != model_.names) {
    return Error{"retarget: the clip '" + model_clip.name + "' is not on the model skeleton"};
  }
  if (source_input.num_joints() != ns || source_input.skeleton.names != source_.names) {
    return Error{"retarget: the clip '" + source_input.name + "' is not on the source skeleton"};
  }
  if (source_input.num_frames() != model_clip.num_frames()) {
    return Error{"retarget: " + std::to_string(model_clip.num_frames()) +
                 " model frames but the source clip has " +
                 std::to_string(source_input.num_frames())};
  }
  Clip out = source_input;
  std::vector<glm::vec3> m_pos(nm), s_pos(ns);
  std::vector<glm::quat> m_rot(nm), s_rot(ns);  // s_rot in the Y-up frame
  const glm::vec3 floor(0, source_floor_y_m_, 0);
  const glm::quat down = glm::conjugate(up_);
  for (int f = 0; f < model_clip.num_frames(); ++f) {
    forward_kinematics(model_clip, f, m_pos, m_rot);
    std::span<glm::quat> local = out.rotations(f);
    for (int s = 0; s < ns; ++s) {
      const int p = source_.parents[s];
      const int m = model_of_[s];
      if (m >= 0) {
        s_rot[s] = glm::normalize(m_rot[m] * glm::conjugate(align_[m] * model_rest_world_[m]) *
                                  source_rest_world_[s]);
        local[s] = p >= 0 ? glm::normalize(glm::conjugate(s_rot[p]) * s_rot[s])
                          : glm::normalize(down * s_rot[s]);
      } else {
        s_rot[s] = p >= 0 ? glm::normalize(s_rot[p] * local[s]) : glm::normalize(up_ * local[s]);
      }
    }
    // Move the root so that the hips land where the model's root is.
    forward_kinematics(out, f, s_pos, s_rot);
    const glm::vec3 target = down * (model_clip.root_translations[f] / scale_ + floor);
    const glm::vec3 delta = target - s_pos[source_hips_];
    out.root_translations[f] += delta;
    if (out.has_local_translations()) out.local_translations[static_cast<size_t>(f) * ns] += delta;
  }
  return out;
}

}  // namespace styleerd
