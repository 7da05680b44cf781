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

// The body's axes at rest: up (hips to neck), and left twice, across the hips (from the right
// thigh to the left) and across the shoulders (from the right upper arm to the left). A
// standing rig has the two lefts together; the model skeleton at rest has them a quarter turn
// apart (bandai2's hips and chest frames differ by a turn its data's spine always makes), so
// the legs and hips twist by the hips' left and the upper body and arms by the shoulders'.
struct BodyFrame {
  glm::vec3 up, hips_left, shoulders_left;
};

using RolePositions = std::array<std::optional<glm::vec3>, kNumHumanoidRoles>;

BodyFrame body_frame(const RolePositions& p) {
  const int top = p[kRoleNeck] ? kRoleNeck : kRoleHead;
  BodyFrame b;
  b.up = glm::normalize(*p[top] - *p[kRoleHips]);
  auto across = [&](int left, int right) {
    glm::vec3 v = *p[left] - *p[right];
    v -= glm::dot(v, b.up) * b.up;
    return v;
  };
  const glm::vec3 hips = across(kRoleUpperLegL, kRoleUpperLegR);
  const glm::vec3 shoulders = across(kRoleUpperArmL, kRoleUpperArmR);
  // A degenerate side (both thighs or both arms at one place) takes the other's.
  const glm::vec3 both = hips + shoulders;
  b.hips_left = glm::normalize(glm::length(hips) > 1e-4f ? hips : both);
  b.shoulders_left = glm::normalize(glm::length(shoulders) > 1e-4f ? shoulders : both);
  return b;
}

// Whether a role twists with the upper body (the shoulders' left) rather than the hips'.
bool upper_body(int role) {
  switch (role) {
    case kRoleHips:
    case kRoleUpperLegL:
    case kRoleLowerLegL:
    case kRoleFootL:
    case kRoleToesL:
    case kRoleUpperLegR:
    case kRoleLowerLegR:
    case kRoleFootR:
    case kRoleToesR:
      return false;
    default:
      return true;
  }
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
  // Model leg axes -> source leg axes, for toe offsets the source rig does not have.
  const glm::quat model_to_source_body =
      frame_rotation(sb.up, sb.hips_left) * glm::conjugate(frame_rotation(mb.up, mb.hips_left));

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
  const glm::vec3 s_forward = glm::cross(sb.shoulders_left, sb.up),
                  m_forward = glm::cross(mb.shoulders_left, mb.up);
  rt.align_.assign(nm, glm::quat(1, 0, 0, 0));
  for (int role = 0; role < kNumHumanoidRoles; ++role) {
    const int m = mr[role];
    if (m < 0 || !sp[role]) continue;
    const AimRule rule = aim_rule(role);
    const std::optional<glm::vec3> ds = bone(sp, role, rule);
    const std::optional<glm::vec3> dm = bone(mp, role, rule);
    if (!ds || !dm) continue;  // no bone to compare: rest orientations taken as they are
    const bool upper = upper_body(role);
    const glm::vec3 s_side = rule.arm ? s_forward : upper ? sb.shoulders_left : sb.hips_left;
    const glm::vec3 m_side = rule.arm ? m_forward : upper ? mb.shoulders_left : mb.hips_left;
    const glm::quat fs = frame_rotation(*ds, s_side);
    const glm::quat fm = frame_rotation(*dm, m_side);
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

bool Retargeter::set_hinge_axes(std::vector<glm::vec3> axes) {
  const int nm = model_.num_joints();
  if (axes.empty()) {
    hinges_.clear();
    return true;
  }
  if (static_cast<int>(axes.size()) != nm) return false;
  std::vector<Hinge> hinges;
  for (int j = 0; j < nm; ++j) {
    if (glm::length(axes[j]) < 1e-6f) continue;
    if (model_.parents[j] < 0) return false;
    Hinge h;
    h.joint = j;
    h.parent = model_.parents[j];
    h.axis = glm::normalize(axes[j]);
    for (int c = j + 1; c < nm && h.child < 0; ++c) {
      if (model_.parents[c] == j && glm::length(model_.rest_offsets[c]) > 1e-4f) h.child = c;
    }
    hinges.push_back(h);
  }
  hinges_ = std::move(hinges);
  return true;
}

void Retargeter::straighten_hinges(glm::vec3 root, std::vector<glm::vec3>& pos,
                                   std::span<glm::quat> world, std::span<glm::quat> local) const {
  const int nm = model_.num_joints();
  const std::vector<int>& parents = model_.parents;
  auto positions = [&] {
    pos[0] = root;
    for (int j = 1; j < nm; ++j)
      pos[j] = pos[parents[j]] + world[parents[j]] * model_.rest_offsets[j];
  };
  // Children of a joint keep their world rotations when the joint turns.
  auto relocal_children = [&](int j) {
    for (int c = j + 1; c < nm; ++c) {
      if (parents[c] == j) local[c] = glm::normalize(glm::conjugate(world[j]) * world[c]);
    }
  };
  auto set_local_from_world = [&](int j) {
    local[j] =
        parents[j] >= 0 ? glm::normalize(glm::conjugate(world[parents[j]]) * world[j]) : world[j];
  };
  auto wrap = [](float x) { return std::remainder(x, 6.2831853f); };  // into [-pi, pi]
  // World positions, made before the first hinge with a child and again after each one moves
  // the joints below it (a hinge without a child moves none that another hinge reads).
  bool have_positions = false;
  for (const Hinge& h : hinges_) {
    const glm::vec3 a = h.axis;
    const glm::quat q = local[h.joint];
    // The turn about the axis the joint has now.
    const float twist = 2.0f * std::atan2(glm::dot(glm::vec3(q.x, q.y, q.z), a), q.w);
    if (h.child < 0) {
      local[h.joint] = glm::angleAxis(wrap(twist), a);
      world[h.joint] = glm::normalize(world[h.parent] * local[h.joint]);
      relocal_children(h.joint);
      continue;
    }
    if (!have_positions) positions();
    have_positions = true;
    const glm::vec3 hip = pos[h.parent], knee = pos[h.joint], ankle = pos[h.child];
    const glm::vec3 oh = model_.rest_offsets[h.joint], oc = model_.rest_offsets[h.child];
    // The bend that keeps the child's distance from the parent: oh . R(theta) oc = target.
    const glm::vec3 oc_along = glm::dot(oc, a) * a, oc_across = oc - oc_along;
    const float A = glm::dot(oh, oc_along), B = glm::dot(oh, oc_across),
                C = glm::dot(oh, glm::cross(a, oc));
    const float d2 = glm::dot(ankle - hip, ankle - hip);
    const float target = 0.5f * (d2 - glm::dot(oh, oh) - glm::dot(oc, oc));
    const float R = std::sqrt(B * B + C * C);
    float theta = wrap(twist);
    if (R > 1e-9f) {
      const float phi = std::atan2(C, B);
      const float spread = std::acos(std::clamp((target - A) / R, -1.0f, 1.0f));
      const float t1 = wrap(phi + spread), t2 = wrap(phi - spread);
      theta = std::abs(wrap(t1 - twist)) <= std::abs(wrap(t2 - twist)) ? t1 : t2;
    }
    const glm::quat bend = glm::angleAxis(theta, a);
    // The hinge axis in the world: the plane of parent, joint and child where the leg bends,
    // the axis as the turn put it where the leg is straight, eased between 5 and 15 degrees.
    const glm::vec3 axis_now = world[h.joint] * a;
    const glm::vec3 upper = knee - hip, lower = ankle - knee;
    const glm::vec3 normal = glm::cross(upper, lower);
    const float lengths = glm::length(upper) * glm::length(lower);
    const float sin_bend = lengths > 1e-12f ? glm::length(normal) / lengths : 0.0f;
    const float w = std::clamp((sin_bend - 0.0872f) / (0.2588f - 0.0872f), 0.0f, 1.0f);
    glm::vec3 plane = glm::length(normal) > 1e-12f ? glm::normalize(normal) : axis_now;
    if (theta < 0) plane = -plane;
    glm::vec3 s = w * plane + (1.0f - w) * axis_now;
    if (glm::length(s) < 1e-6f) s = axis_now;
    const glm::vec3 reach_model = oh + bend * oc, reach = ankle - hip;
    if (glm::length(reach) < 1e-6f || glm::length(reach_model) < 1e-6f) continue;
    world[h.parent] =
        glm::normalize(frame_rotation(reach, s) * glm::conjugate(frame_rotation(reach_model, a)));
    world[h.joint] = glm::normalize(world[h.parent] * bend);
    set_local_from_world(h.parent);
    relocal_children(h.parent);  // the hinge: its bend
    relocal_children(h.joint);
    positions();
  }
}

void Retargeter::model_pose(const Clip& source_clip, int f, std::vector<glm::vec3>& s_pos,
                            std::vector<glm::quat>& s_rot, std::vector<glm::vec3>& m_pos,
                            std::span<glm::quat> m_rot, std::span<glm::quat> local,
                            glm::vec3& root) const {
  const int nm = model_.num_joints();
  const glm::vec3 floor(0, source_floor_y_m_, 0);
  auto turn = [&](int s) { return up_ * s_rot[s] * glm::conjugate(source_rest_world_[s]); };
  forward_kinematics(source_clip, f, s_pos, s_rot);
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
  root = scale_ * (up_ * s_pos[source_hips_] - floor);
  if (!hinges_.empty()) straighten_hinges(root, m_pos, m_rot, local);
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
  std::vector<glm::vec3> s_pos(ns), m_pos(nm);
  std::vector<glm::quat> s_rot(ns), m_rot(nm);
  for (int f = 0; f < source_clip.num_frames(); ++f) {
    model_pose(source_clip, f, s_pos, s_rot, m_pos, m_rot, out.rotations(f),
               out.root_translations[f]);
  }
  return out;
}

Retargeter::InputPoses Retargeter::input_poses(const Clip& source_input) const {
  const int ns = source_.num_joints(), nm = model_.num_joints();
  InputPoses poses;
  if (source_input.num_joints() != ns || source_input.skeleton.names != source_.names) {
    return poses;
  }
  const size_t frames = static_cast<size_t>(source_input.num_frames());
  poses.num_frames = source_input.num_frames();
  poses.model_world.resize(frames * nm);
  poses.source_world.resize(frames * ns);
  std::vector<glm::vec3> s_pos(ns), m_pos(nm);
  std::vector<glm::quat> local(nm), source_world(ns);
  glm::vec3 root;
  for (size_t f = 0; f < frames; ++f) {
    const std::span<glm::quat> world(poses.model_world.data() + f * nm, nm);
    model_pose(source_input, static_cast<int>(f), s_pos, source_world, m_pos, world, local, root);
    for (int s = 0; s < ns; ++s) poses.source_world[f * ns + s] = up_ * source_world[s];
  }
  return poses;
}

Result<Clip> Retargeter::to_source(const Clip& model_clip, const Clip& source_input) const {
  return to_source_impl(model_clip, source_input, nullptr);
}

Result<Clip> Retargeter::to_source(const Clip& model_clip, const Clip& source_input,
                                   const InputPoses& poses) const {
  const size_t frames = static_cast<size_t>(source_input.num_frames());
  if (poses.num_frames != source_input.num_frames() ||
      poses.model_world.size() != frames * model_.num_joints() ||
      poses.source_world.size() != frames * source_.num_joints()) {
    return Error{"retarget: the input poses are not those of '" + source_input.name + "'"};
  }
  return to_source_impl(model_clip, source_input, &poses);
}

Result<Clip> Retargeter::to_source_impl(const Clip& model_clip, const Clip& source_input,
                                        const InputPoses* poses) const {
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
  // The input's own retarget: its model world rotations and the source's (Y-up frame).
  std::vector<glm::quat> in_world(nm), in_local(nm), in_source(ns);
  glm::vec3 in_root;
  const glm::vec3 floor(0, source_floor_y_m_, 0);
  const glm::quat down = glm::conjugate(up_);
  for (int f = 0; f < model_clip.num_frames(); ++f) {
    if (poses) {
      std::copy_n(&poses->model_world[static_cast<size_t>(f) * nm], nm, in_world.begin());
      std::copy_n(&poses->source_world[static_cast<size_t>(f) * ns], ns, in_source.begin());
    } else {
      model_pose(source_input, f, s_pos, in_source, m_pos, in_world, in_local, in_root);
      for (glm::quat& q : in_source) q = up_ * q;
    }
    forward_kinematics(model_clip, f, m_pos, m_rot);
    std::span<glm::quat> local = out.rotations(f);
    for (int s = 0; s < ns; ++s) {
      const int p = source_.parents[s];
      const int m = model_of_[s];
      if (m >= 0) {
        s_rot[s] = glm::normalize(m_rot[m] * glm::conjugate(in_world[m]) * in_source[s]);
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
