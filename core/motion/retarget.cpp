#include "core/motion/retarget.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <limits>
#include <optional>

#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include "core/io/atomic_file.h"
#include "core/motion/forward_kinematics.h"

namespace styleerd {

namespace {

// Roles of a humanoid, named as the model (bandai2) skeleton names them.
enum Role {
  kHips,
  kSpine,
  kChest,
  kNeck,
  kHead,
  kShoulderL,
  kUpperArmL,
  kLowerArmL,
  kHandL,
  kShoulderR,
  kUpperArmR,
  kLowerArmR,
  kHandR,
  kUpperLegL,
  kLowerLegL,
  kFootL,
  kToesL,
  kUpperLegR,
  kLowerLegR,
  kFootR,
  kToesR,
  kNumRoles
};

constexpr std::array<const char*, kNumRoles> kRoleNames = {
    "Hips",       "Spine",  "Chest",      "Neck",       "Head",       "Shoulder_L", "UpperArm_L",
    "LowerArm_L", "Hand_L", "Shoulder_R", "UpperArm_R", "LowerArm_R", "Hand_R",     "UpperLeg_L",
    "LowerLeg_L", "Foot_L", "Toes_L",     "UpperLeg_R", "LowerLeg_R", "Foot_R",     "Toes_R"};

// Spine, neck and the clavicles may be absent; everything else is needed.
bool role_required(int role) {
  return role != kSpine && role != kNeck && role != kShoulderL && role != kShoulderR;
}

enum class Side { kNone, kLeft, kRight };

// A joint name split into lower-case words: namespaces ("mixamorig:", "Armature|") dropped,
// split at non-alphanumerics, lower-to-upper case changes and a leading side letter
// ("LHipJoint" -> l hip joint).
std::vector<std::string> name_tokens(std::string_view name) {
  const size_t ns = name.find_last_of(":|");
  if (ns != std::string_view::npos) name = name.substr(ns + 1);
  std::vector<std::string> tokens;
  std::string cur;
  auto flush = [&] {
    if (!cur.empty()) tokens.push_back(cur);
    cur.clear();
  };
  for (size_t i = 0; i < name.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(name[i]);
    if (!std::isalnum(c)) {
      flush();
      continue;
    }
    if (std::isupper(c) && !cur.empty()) {
      const unsigned char prev = static_cast<unsigned char>(name[i - 1]);
      const bool next_lower =
          i + 1 < name.size() && std::islower(static_cast<unsigned char>(name[i + 1]));
      // "LeftArm" -> left arm; "LHip" -> l hip; "ABCdef" -> ab cdef.
      if (std::islower(prev) || std::isdigit(prev) || next_lower) flush();
    }
    if (std::isdigit(c) && !cur.empty() && !std::isdigit(static_cast<unsigned char>(cur.back()))) {
      flush();
    }
    cur.push_back(static_cast<char>(std::tolower(c)));
  }
  flush();
  return tokens;
}

bool has_token(const std::vector<std::string>& tokens, std::initializer_list<const char*> words) {
  for (const std::string& t : tokens) {
    for (const char* w : words) {
      if (t == w) return true;
    }
  }
  return false;
}

// Words may also start a token ("lhand", "lowerback" are single tokens).
bool has_prefix_token(const std::vector<std::string>& tokens,
                      std::initializer_list<const char*> words) {
  for (const std::string& t : tokens) {
    for (const char* w : words) {
      const std::string_view sw(w);
      if (t.size() >= sw.size() && t.compare(0, sw.size(), sw) == 0) return true;
      // side letter glued on: "lhand", "rfoot"
      if ((t[0] == 'l' || t[0] == 'r') && t.size() == sw.size() + 1 &&
          t.compare(1, sw.size(), sw) == 0) {
        return true;
      }
    }
  }
  return false;
}

Side side_of(const std::vector<std::string>& tokens) {
  for (const std::string& t : tokens) {
    if (t == "l" || t == "left") return Side::kLeft;
    if (t == "r" || t == "right") return Side::kRight;
  }
  return Side::kNone;
}

struct SkeletonView {
  const Skeleton& skeleton;
  std::vector<std::vector<std::string>> tokens;
  std::vector<Side> sides;
  std::vector<glm::vec3> rest_positions;
  std::vector<int> subtree_size;

  explicit SkeletonView(const Skeleton& s) : skeleton(s) {
    const int n = s.num_joints();
    tokens.resize(n);
    sides.resize(n);
    for (int j = 0; j < n; ++j) {
      tokens[j] = name_tokens(s.names[j]);
      sides[j] = side_of(tokens[j]);
    }
    rest_positions.resize(n);
    std::vector<glm::quat> rotations(n);
    rest_pose_kinematics(s, rest_positions, rotations);
    subtree_size.assign(n, 1);
    for (int j = n - 1; j > 0; --j) {
      if (s.parents[j] >= 0) subtree_size[s.parents[j]] += subtree_size[j];
    }
  }

  bool is_ancestor(int a, int j) const {
    for (int p = j; p >= 0; p = skeleton.parents[p]) {
      if (p == a) return true;
    }
    return false;
  }
  bool same_place(int a, int b) const {
    return glm::length(rest_positions[a] - rest_positions[b]) < 1e-4f;
  }
  // The nearest proper ancestor of j (not above `stop`) at a different rest position: the
  // joint whose rotation moves the bone that ends at j.
  int moving_ancestor(int j, int stop) const {
    for (int p = skeleton.parents[j]; p >= 0; p = skeleton.parents[p]) {
      if (!same_place(p, j)) return p;
      if (p == stop) break;
    }
    return -1;
  }
  // Follows the largest child from j down to a leaf: the chain of a limb.
  std::vector<int> chain_from(int j) const {
    std::vector<int> chain{j};
    for (;;) {
      const std::vector<int> kids = skeleton.children(chain.back());
      if (kids.empty()) break;
      int best = kids[0];
      for (int k : kids) {
        if (subtree_size[k] > subtree_size[best]) best = k;
      }
      chain.push_back(best);
    }
    return chain;
  }
};

// Role joints of one skeleton, -1 where not found.
std::array<int, kNumRoles> find_roles(const SkeletonView& v) {
  std::array<int, kNumRoles> r;
  r.fill(-1);
  const Skeleton& s = v.skeleton;
  const int n = s.num_joints();
  if (n == 0) return r;

  for (int j = 0; j < n && r[kHips] < 0; ++j) {
    if (v.sides[j] == Side::kNone && has_token(v.tokens[j], {"hips", "hip", "pelvis"})) {
      r[kHips] = j;
    }
  }
  if (r[kHips] < 0) {
    for (int j = 0; j < n && r[kHips] < 0; ++j) {
      if (s.children(j).size() >= 3) r[kHips] = j;
    }
  }
  if (r[kHips] < 0) return r;
  const int hips = r[kHips];

  // Branches below the hips: the legs are sided, the spine is the largest unsided one.
  auto branch_side = [&](int root) {
    int left = 0, right = 0;
    for (int j = root; j < n; ++j) {
      if (!v.is_ancestor(root, j)) continue;
      left += v.sides[j] == Side::kLeft;
      right += v.sides[j] == Side::kRight;
    }
    if (left > 0 && right == 0) return Side::kLeft;
    if (right > 0 && left == 0) return Side::kRight;
    return Side::kNone;
  };
  int spine_root = -1;
  std::array<int, 2> leg_root = {-1, -1};
  for (int c : s.children(hips)) {
    const Side side = branch_side(c);
    if (side == Side::kLeft && leg_root[0] < 0) {
      leg_root[0] = c;
    } else if (side == Side::kRight && leg_root[1] < 0) {
      leg_root[1] = c;
    } else if (side == Side::kNone &&
               (spine_root < 0 || v.subtree_size[c] > v.subtree_size[spine_root])) {
      spine_root = c;
    }
  }

  // Legs: foot and toes by name along the chain, else the last two joints; knee and hip are
  // the moving ancestors.
  for (int side = 0; side < 2; ++side) {
    if (leg_root[side] < 0) continue;
    const std::vector<int> chain = v.chain_from(leg_root[side]);
    int foot = -1, toe = -1;
    for (int j : chain) {
      const auto& t = v.tokens[j];
      if (has_token(t, {"end", "site", "nub", "tip"})) continue;
      if (foot < 0 && has_prefix_token(t, {"foot", "ankle"})) foot = j;
      if (toe < 0 && has_prefix_token(t, {"toe", "toes", "toebase", "ball"})) toe = j;
    }
    if (foot < 0 && toe >= 0) foot = v.moving_ancestor(toe, hips);
    if (foot < 0 && chain.size() >= 4) {
      toe = chain.back();
      foot = v.moving_ancestor(toe, hips);
    }
    if (toe < 0 && foot >= 0) {
      for (int j : chain) {
        if (v.is_ancestor(foot, j) && j != foot && !v.same_place(j, foot) &&
            !has_token(v.tokens[j], {"end", "site", "nub", "tip"})) {
          toe = j;
          break;
        }
      }
    }
    if (foot < 0) continue;
    const int knee = v.moving_ancestor(foot, hips);
    const int upper = knee >= 0 ? v.moving_ancestor(knee, hips) : -1;
    const int base = side == 0 ? kUpperLegL : kUpperLegR;
    if (upper >= 0 && upper != hips) {
      r[base] = upper;
      r[base + 1] = knee;
    }
    r[base + 2] = foot;
    r[base + 3] = toe;
  }
  if (spine_root < 0) return r;

  // Arms: sided branches inside the spine subtree whose parent is unsided.
  std::array<int, 2> arm_root = {-1, -1};
  for (int j = spine_root; j < n; ++j) {
    if (!v.is_ancestor(spine_root, j) || v.sides[j] == Side::kNone) continue;
    const int p = s.parents[j];
    if (p >= 0 && v.sides[p] != Side::kNone) continue;
    const int side = v.sides[j] == Side::kLeft ? 0 : 1;
    if (arm_root[side] < 0) arm_root[side] = j;
  }
  if (arm_root[0] >= 0 && arm_root[1] >= 0) {
    // The chest is where the arms meet.
    int chest = s.parents[arm_root[0]];
    while (chest >= 0 && !v.is_ancestor(chest, arm_root[1])) chest = s.parents[chest];
    if (chest >= 0 && chest != hips) r[kChest] = chest;
  }
  const int chest = r[kChest];
  if (chest >= 0) {
    // Spine: a joint strictly between hips and chest, preferring one named spine, else the
    // first one away from the hips.
    std::vector<int> between;
    for (int p = s.parents[chest]; p >= 0 && p != hips; p = s.parents[p]) between.push_back(p);
    std::reverse(between.begin(), between.end());
    for (int j : between) {
      if (r[kSpine] < 0 && has_token(v.tokens[j], {"spine", "spine0", "spine01"}) &&
          !v.same_place(j, hips)) {
        r[kSpine] = j;
      }
    }
    for (int j : between) {
      if (r[kSpine] < 0 && !v.same_place(j, hips)) r[kSpine] = j;
    }
    // Head: named, else the end of the unsided chain above the chest.
    for (int j = chest + 1; j < n && r[kHead] < 0; ++j) {
      if (v.is_ancestor(chest, j) && v.sides[j] == Side::kNone &&
          has_token(v.tokens[j], {"head"})) {
        r[kHead] = j;
      }
    }
    if (r[kHead] < 0) {
      for (int c : s.children(chest)) {
        if (branch_side(c) != Side::kNone) continue;
        const std::vector<int> chain = v.chain_from(c);
        r[kHead] = chain.back();
        if (chain.size() >= 2 && v.same_place(chain.back(), chain[chain.size() - 2])) {
          r[kHead] = chain[chain.size() - 2];
        }
        break;
      }
    }
    if (r[kHead] >= 0) {
      const int neck = v.moving_ancestor(r[kHead], chest);
      if (neck >= 0 && neck != chest && v.is_ancestor(chest, neck)) r[kNeck] = neck;
    }
  }
  for (int side = 0; side < 2; ++side) {
    if (arm_root[side] < 0) continue;
    const std::vector<int> chain = v.chain_from(arm_root[side]);
    int hand = -1;
    for (int j : chain) {
      if (has_prefix_token(v.tokens[j], {"hand", "wrist"})) {
        hand = j;
        break;
      }
    }
    if (hand < 0) {
      // The first joint where the chain branches (fingers), else its end.
      for (int j : chain) {
        if (s.children(j).size() >= 2 || s.children(j).empty()) {
          hand = j;
          break;
        }
      }
    }
    if (hand < 0) continue;
    const int stop = chest >= 0 ? chest : s.parents[arm_root[side]];
    const int forearm = v.moving_ancestor(hand, stop);
    const int upper = forearm >= 0 ? v.moving_ancestor(forearm, stop) : -1;
    const int base = side == 0 ? kShoulderL : kShoulderR;
    if (forearm < 0 || upper < 0 || upper == stop || !v.is_ancestor(arm_root[side], upper)) {
      continue;
    }
    r[base + 1] = upper;
    r[base + 2] = forearm;
    r[base + 3] = hand;
    // A clavicle: any joint between the chest and the upper arm (the deepest at its place).
    const int clavicle = s.parents[upper];
    if (clavicle >= 0 && clavicle != stop && v.is_ancestor(arm_root[side], clavicle)) {
      r[base] = clavicle;
    }
  }
  return r;
}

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
    case kHips:
      return {{kSpine, kChest, kNeck}, -1, false};
    case kSpine:
      return {{kChest, kNeck, kHead}, kHips, false};
    case kChest:
      return {{kNeck, kHead, -1}, kSpine, false};
    case kNeck:
      return {{kHead, -1, -1}, kChest, false};
    case kHead:
      return {{-1, -1, -1}, kNeck, false};
    case kShoulderL:
      return {{kUpperArmL, kLowerArmL, -1}, kChest, true};
    case kUpperArmL:
      return {{kLowerArmL, kHandL, -1}, kShoulderL, true};
    case kLowerArmL:
      return {{kHandL, -1, -1}, kUpperArmL, true};
    case kHandL:
      return {{-1, -1, -1}, kLowerArmL, true};
    case kShoulderR:
      return {{kUpperArmR, kLowerArmR, -1}, kChest, true};
    case kUpperArmR:
      return {{kLowerArmR, kHandR, -1}, kShoulderR, true};
    case kLowerArmR:
      return {{kHandR, -1, -1}, kUpperArmR, true};
    case kHandR:
      return {{-1, -1, -1}, kLowerArmR, true};
    case kUpperLegL:
      return {{kLowerLegL, kFootL, -1}, kHips, false};
    case kLowerLegL:
      return {{kFootL, kToesL, -1}, kUpperLegL, false};
    case kFootL:
      return {{kToesL, -1, -1}, kLowerLegL, false};
    case kToesL:
      return {{-1, -1, -1}, kFootL, false};
    case kUpperLegR:
      return {{kLowerLegR, kFootR, -1}, kHips, false};
    case kLowerLegR:
      return {{kFootR, kToesR, -1}, kUpperLegR, false};
    case kFootR:
      return {{kToesR, -1, -1}, kLowerLegR, false};
    default:
      return {{kFootR, -1, -1}, kLowerLegR, false};  // kToesR
  }
}

struct BodyFrame {
  glm::vec3 up, left, forward;
};

BodyFrame body_frame(const std::vector<glm::vec3>& p, const std::array<int, kNumRoles>& r) {
  const int top = r[kNeck] >= 0 ? r[kNeck] : (r[kHead] >= 0 ? r[kHead] : r[kChest]);
  BodyFrame b;
  b.up = glm::normalize(p[top] - p[r[kHips]]);
  glm::vec3 left = (p[r[kUpperLegL]] - p[r[kUpperLegR]]) + (p[r[kUpperArmL]] - p[r[kUpperArmR]]);
  left -= glm::dot(left, b.up) * b.up;
  b.left = glm::normalize(left);
  b.forward = glm::cross(b.left, b.up);
  return b;
}

std::string role_list(const std::vector<int>& roles) {
  std::string out;
  for (int role : roles) {
    if (!out.empty()) out += ", ";
    out += kRoleNames[role];
  }
  return out;
}

}  // namespace

const std::vector<std::string>& required_model_joints() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (int role = 0; role < kNumRoles; ++role) {
      if (role_required(role)) out.push_back(kRoleNames[role]);
    }
    return out;
  }();
  return names;
}

Result<JointMap> JointMap::parse(const std::string& json_text, const std::string& name) {
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(json_text);
  } catch (const nlohmann::json::parse_error& e) {
    return Error{name + ": not valid JSON (" + e.what() + ")"};
  }
  if (!doc.is_object() || !doc.contains("joints") || !doc["joints"].is_object()) {
    return Error{name +
                 ": expected an object {\"joints\": {\"<model joint>\": \"<source joint>\"}}"};
  }
  JointMap map;
  for (const auto& [model_joint, source_joint] : doc["joints"].items()) {
    if (!source_joint.is_string()) {
      return Error{name + ": joint '" + model_joint +
                   "' must map to a string (a source joint name)"};
    }
    map.model_to_source[model_joint] = source_joint.get<std::string>();
  }
  return map;
}

Result<JointMap> JointMap::load(const std::string& path) {
  Result<std::string> bytes = read_file_bytes(path);
  if (!bytes) return Error{bytes.error()};
  return parse(*bytes, path);
}

std::string JointMap::to_json() const {
  nlohmann::json doc;
  doc["joints"] = nlohmann::json::object();
  for (const auto& [m, s] : model_to_source) doc["joints"][m] = s;
  return doc.dump(2) + "\n";
}

Status JointMap::save(const std::string& path) const {
  return write_file_atomically(path, to_json());
}

Result<JointMap> match_joints(const Skeleton& source, const Skeleton& model,
                              const JointMap* overrides) {
  if (std::string problem = source.validate(); !problem.empty()) {
    return Error{"source skeleton: " + problem};
  }
  const SkeletonView sv(source), mv(model);
  const std::array<int, kNumRoles> sr = find_roles(sv), mr = find_roles(mv);
  JointMap map;
  for (int role = 0; role < kNumRoles; ++role) {
    if (sr[role] >= 0 && mr[role] >= 0) {
      map.model_to_source[model.names[mr[role]]] = source.names[sr[role]];
    }
  }
  if (overrides) {
    std::string bad;
    for (const auto& [m, s] : overrides->model_to_source) {
      if (model.find(m) < 0) bad += (bad.empty() ? "" : "; ") + ("no model joint '" + m + "'");
      if (!s.empty() && source.find(s) < 0) {
        bad += (bad.empty() ? "" : "; ") + ("no source joint '" + s + "'");
      }
    }
    if (!bad.empty()) return Error{"joint map: " + bad};
    for (const auto& [m, s] : overrides->model_to_source) {
      if (s.empty()) {
        map.model_to_source.erase(m);
      } else {
        map.model_to_source[m] = s;
      }
    }
  }
  std::vector<int> missing;
  for (int role = 0; role < kNumRoles; ++role) {
    if (!role_required(role)) continue;
    const int m = mr[role];
    if (m < 0 || !map.model_to_source.count(model.names[m])) missing.push_back(role);
  }
  if (!missing.empty()) {
    return Error{"cannot map the skeleton onto the model: no joint found for " +
                 role_list(missing) + " (give them in a joint map file)"};
  }
  return map;
}

Result<Retargeter> Retargeter::create(const Skeleton& source, const Skeleton& model,
                                      const JointMap& map, const Clip* reference) {
  if (std::string problem = source.validate(); !problem.empty()) {
    return Error{"source skeleton: " + problem};
  }
  if (std::string problem = model.validate(); !problem.empty()) {
    return Error{"model skeleton: " + problem};
  }
  Retargeter rt;
  rt.source_ = source;
  rt.model_ = model;
  rt.map_ = map;
  const int ns = source.num_joints(), nm = model.num_joints();
  rt.source_of_.assign(nm, -1);
  rt.model_of_.assign(ns, -1);
  for (const auto& [m_name, s_name] : map.model_to_source) {
    const int m = model.find(m_name), s = source.find(s_name);
    if (m < 0) return Error{"joint map: no model joint '" + m_name + "'"};
    if (s < 0) return Error{"joint map: no source joint '" + s_name + "'"};
    if (rt.model_of_[s] >= 0) {
      return Error{"joint map: source joint '" + s_name + "' drives two model joints"};
    }
    rt.source_of_[m] = s;
    rt.model_of_[s] = m;
  }

  // Roles as the model skeleton defines them, with the source joints from the map.
  const SkeletonView sv(source), mv(model);
  const std::array<int, kNumRoles> mr = find_roles(mv);
  std::array<int, kNumRoles> sr;
  std::vector<int> missing;
  for (int role = 0; role < kNumRoles; ++role) {
    sr[role] = mr[role] >= 0 ? rt.source_of_[mr[role]] : -1;
    if (role_required(role) && sr[role] < 0) missing.push_back(role);
  }
  if (!missing.empty()) {
    return Error{"cannot map the skeleton onto the model: no joint found for " +
                 role_list(missing)};
  }
  if (mr[kHips] != 0) return Error{"model skeleton: its root must be the hips"};
  rt.source_hips_ = sr[kHips];

  std::vector<glm::vec3> s_pos(ns), m_pos(nm);
  rt.source_rest_world_.resize(ns);
  rt.model_rest_world_.resize(nm);
  rest_pose_kinematics(source, s_pos, rt.source_rest_world_);
  rest_pose_kinematics(model, m_pos, rt.model_rest_world_);

  const BodyFrame sb = body_frame(sv.rest_positions, sr);
  const BodyFrame mb = body_frame(mv.rest_positions, mr);
  auto bone = [](const std::vector<glm::vec3>& p, const std::array<int, kNumRoles>& roles, int role,
                 const AimRule& rule) -> std::optional<glm::vec3> {
    for (int aim : rule.aims) {
      if (aim < 0 || roles[aim] < 0) continue;
      const glm::vec3 d = p[roles[aim]] - p[roles[role]];
      if (glm::length(d) > 1e-4f) return d;
    }
    int parent_role = rule.from_parent_role;
    while (parent_role >= 0 && roles[parent_role] < 0)
      parent_role = aim_rule(parent_role).from_parent_role;
    if (parent_role >= 0) {
      const glm::vec3 d = p[roles[role]] - p[roles[parent_role]];
      if (glm::length(d) > 1e-4f) return d;
    }
    return std::nullopt;
  };

  rt.align_.assign(nm, glm::quat(1, 0, 0, 0));
  for (int role = 0; role < kNumRoles; ++role) {
    const int m = mr[role];
    if (m < 0 || sr[role] < 0) continue;
    const AimRule rule = aim_rule(role);
    const std::optional<glm::vec3> ds = bone(sv.rest_positions, sr, role, rule);
    const std::optional<glm::vec3> dm = bone(mv.rest_positions, mr, role, rule);
    if (!ds || !dm) continue;  // no bone to compare: rest orientations taken as they are
    const glm::quat fs = frame_rotation(*ds, rule.arm ? sb.forward : sb.left);
    const glm::quat fm = frame_rotation(*dm, rule.arm ? mb.forward : mb.left);
    rt.align_[m] = glm::normalize(fs * glm::conjugate(fm));
  }
  // Model joints driven by source joints outside the roles (from a map file) align like
  // their nearest driven ancestor.
  for (int m = 1; m < nm; ++m) {
    bool is_role = false;
    for (int role = 0; role < kNumRoles; ++role) is_role |= mr[role] == m;
    if (!is_role && rt.source_of_[m] >= 0) rt.align_[m] = rt.align_[model.parents[m]];
  }

  auto leg_length = [](const std::vector<glm::vec3>& p, const std::array<int, kNumRoles>& roles) {
    float total = 0;
    for (int base : {kUpperLegL, kUpperLegR}) {
      total += glm::length(p[roles[base + 1]] - p[roles[base]]) +
               glm::length(p[roles[base + 2]] - p[roles[base + 1]]);
    }
    return total / 2;
  };
  const float source_leg = leg_length(sv.rest_positions, sr);
  const float model_leg = leg_length(mv.rest_positions, mr);
  if (!(source_leg > 1e-4f)) return Error{"source skeleton: its legs have no length at rest"};
  rt.scale_ = model_leg / source_leg;

  if (reference) {
    if (reference->num_joints() != ns) {
      return Error{"retarget: the reference clip is not on the source skeleton"};
    }
    float floor_y = std::numeric_limits<float>::max();
    std::vector<glm::vec3> pos(ns);
    std::vector<glm::quat> rot(ns);
    for (int f = 0; f < reference->num_frames(); ++f) {
      forward_kinematics(*reference, f, pos, rot);
      for (int role : {kFootL, kToesL, kFootR, kToesR})
        floor_y = std::min(floor_y, pos[sr[role]].y);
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
  for (int f = 0; f < source_clip.num_frames(); ++f) {
    forward_kinematics(source_clip, f, s_pos, s_rot);
    std::span<glm::quat> local = out.rotations(f);
    for (int m = 0; m < nm; ++m) {
      const int s = source_of_[m];
      const int p = model_.parents[m];
      if (s >= 0) {
        m_rot[m] = glm::normalize(s_rot[s] * glm::conjugate(source_rest_world_[s]) * align_[m] *
                                  model_rest_world_[m]);
      } else {
        const glm::quat parent = p >= 0 ? m_rot[p] : glm::quat(1, 0, 0, 0);
        m_rot[m] = glm::normalize(parent * model_.rest_rotations[m]);
      }
      local[m] = p >= 0 ? glm::normalize(glm::conjugate(m_rot[p]) * m_rot[m]) : m_rot[m];
    }
    out.root_translations[f] = scale_ * (s_pos[source_hips_] - floor);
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
  std::vector<glm::quat> m_rot(nm), s_rot(ns);
  const glm::vec3 floor(0, source_floor_y_m_, 0);
  for (int f = 0; f < model_clip.num_frames(); ++f) {
    forward_kinematics(model_clip, f, m_pos, m_rot);
    std::span<glm::quat> local = out.rotations(f);
    for (int s = 0; s < ns; ++s) {
      const int p = source_.parents[s];
      const int m = model_of_[s];
      if (m >= 0) {
        s_rot[s] = glm::normalize(m_rot[m] * glm::conjugate(align_[m] * model_rest_world_[m]) *
                                  source_rest_world_[s]);
        local[s] = p >= 0 ? glm::normalize(glm::conjugate(s_rot[p]) * s_rot[s]) : s_rot[s];
      } else {
        s_rot[s] = p >= 0 ? glm::normalize(s_rot[p] * local[s]) : local[s];
      }
    }
    // Move the root so that the hips land where the model's root is.
    forward_kinematics(out, f, s_pos, s_rot);
    const glm::vec3 target = model_clip.root_translations[f] / scale_ + floor;
    const glm::vec3 delta = target - s_pos[source_hips_];
    out.root_translations[f] += delta;
    if (out.has_local_translations()) out.local_translations[static_cast<size_t>(f) * ns] += delta;
  }
  return out;
}

}  // namespace styleerd
