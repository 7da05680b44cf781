#include "core/motion/humanoid_match.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/motion/forward_kinematics.h"
#include "core/motion/joint_names.h"

namespace styleerd {

namespace {

constexpr std::array<const char*, kNumHumanoidRoles> kRoleNames = {
    "Hips",       "Spine",  "Chest",      "Neck",       "Head",       "Shoulder_L", "UpperArm_L",
    "LowerArm_L", "Hand_L", "Shoulder_R", "UpperArm_R", "LowerArm_R", "Hand_R",     "UpperLeg_L",
    "LowerLeg_L", "Foot_L", "Toes_L",     "UpperLeg_R", "LowerLeg_R", "Foot_R",     "Toes_R"};

// A humanoid needs hips, a spine joint, a head, three joints per arm and three per leg.
constexpr int kMinJoints = 15;

constexpr float kSamePlaceM = 1e-4f;

// Words whose presence in a joint's name says it plays the role (for MatchMethod::kName).
bool name_says_role(const JointName& n, int role) {
  switch (role) {
    case kRoleHips:
      return n.says({"hips", "hip", "pelvis"}) && n.side == JointSide::kNone;
    case kRoleSpine:
      return n.says({"spine", "waist", "back", "lowerback", "abdomen", "torso", "chest"});
    case kRoleChest:
      return n.says({"chest", "spine", "upperchest", "thorax", "torso", "ribcage"});
    case kRoleNeck:
      return n.says({"neck", "lowerneck"});
    case kRoleHead:
      return n.says({"head"});
    case kRoleShoulderL:
    case kRoleShoulderR:
      return n.says({"clavicle", "collar", "shoulder"});
    case kRoleUpperArmL:
    case kRoleUpperArmR:
      return n.says({"upperarm", "arm", "uparm", "humerus"}) && !n.says({"forearm", "lowerarm"});
    case kRoleLowerArmL:
    case kRoleLowerArmR:
      return n.says({"forearm", "lowerarm", "elbow"});
    case kRoleHandL:
    case kRoleHandR:
      return n.says({"hand", "wrist"});
    case kRoleUpperLegL:
    case kRoleUpperLegR:
      return n.says({"upleg", "upperleg", "thigh", "hip", "femur"});
    case kRoleLowerLegL:
    case kRoleLowerLegR:
      return n.says({"leg", "lowerleg", "calf", "shin", "knee"}) && !n.says({"upleg", "upperleg"});
    case kRoleFootL:
    case kRoleFootR:
      return n.says({"foot", "ankle"});
    default:  // toes
      return n.says({"toe", "toes", "toebase", "ball"});
  }
}

// The skeleton with what the matcher asks of it: names, positions (at rest, or in the first
// frame of `pose`), subtree sizes.
class Body {
 public:
  Body(const Skeleton& s, const Clip* pose) : s_(s), n_(s.num_joints()) {
    names_.reserve(n_);
    for (const std::string& name : s.names) names_.push_back(parse_joint_name(name));
    rest_.resize(n_);
    std::vector<glm::quat> rotations(n_);
    if (pose) {
      forward_kinematics(*pose, 0, rest_, rotations);
    } else {
      rest_pose_kinematics(s, rest_, rotations);
    }
    subtree_.assign(n_, 1);
    for (int j = n_ - 1; j > 0; --j) subtree_[s.parents[j]] += subtree_[j];
  }

  int size() const { return n_; }
  int parent(int j) const { return s_.parents[j]; }
  const JointName& name(int j) const { return names_[j]; }
  glm::vec3 rest(int j) const { return rest_[j]; }
  const std::vector<glm::vec3>& rest_positions() const { return rest_; }
  int subtree(int j) const { return subtree_[j]; }
  std::vector<int> children(int j) const { return s_.children(j); }

  bool is_ancestor(int a, int j) const {  // a == j counts
    for (int p = j; p >= 0; p = s_.parents[p]) {
      if (p == a) return true;
    }
    return false;
  }
  bool same_place(int a, int b) const { return glm::length(rest_[a] - rest_[b]) < kSamePlaceM; }
  int lca(int a, int b) const {
    for (int p = a; p >= 0; p = s_.parents[p]) {
      if (is_ancestor(p, b)) return p;
    }
    return -1;
  }

  // Joints matching `pred` with no matching proper ancestor, helpers never included.
  template <typename Pred>
  std::vector<int> topmost(Pred pred) const {
    std::vector<int> out;
    std::vector<char> under(n_, 0);  // a proper ancestor matches
    for (int j = 0; j < n_; ++j) {
      const int p = s_.parents[j];
      const bool matches = !names_[j].helper && pred(j);
      if (p >= 0) under[j] = under[p] || (!names_[p].helper && pred(p));
      if (matches && !under[j]) out.push_back(j);
    }
    return out;
  }

  // The joint whose rotation moves the bone that ends at j: the nearest proper ancestor at
  // another place, helpers skipped, a ".001" segment folded into its first part. -1 when that
  // would reach `stop` or above.
  int mover_above(int j, int stop) const {
    int p = s_.parents[j];
    while (p >= 0 && p != stop && (same_place(p, j) || names_[p].helper)) p = s_.parents[p];
    if (p < 0 || p == stop || !is_ancestor(stop, p)) return -1;
    for (int q = s_.parents[p]; q >= 0 && q != stop && names_[p].is_segment_of(names_[q]);
         q = s_.parents[q]) {
      p = q;
    }
    return p;
  }

  // Follows the largest non-helper child from j down to a leaf.
  std::vector<int> chain_from(int j) const {
    std::vector<int> chain{j};
    for (;;) {
      int best = -1;
      for (int k : s_.children(chain.back())) {
        if (names_[k].helper) continue;
        if (best < 0 || subtree_[k] > subtree_[best]) best = k;
      }
      if (best < 0) break;
      chain.push_back(best);
    }
    return chain;
  }

 private:
  const Skeleton& s_;
  int n_;
  std::vector<JointName> names_;
  std::vector<glm::vec3> rest_;
  std::vector<int> subtree_;
};

std::string role_list(const std::vector<int>& roles) {
  std::string out;
  for (int role : roles) out += (out.empty() ? "" : ", ") + std::string(kRoleNames[role]);
  return out;
}

Error not_biped(const std::string& why) { return Error{"not a humanoid biped: " + why}; }

int degrees(float cosine) {
  return static_cast<int>(std::lround(std::acos(std::clamp(cosine, -1.0f, 1.0f)) * 57.29578f));
}

// One leg or arm chain, before sides are known.
struct Limb {
  int root = -1, mid = -1, end = -1, extra = -1;  // upper, lower, hand|foot, clavicle|toe
  JointSide side = JointSide::kNone;
};

JointSide named_side(const Body& b, int j) {
  for (int p = j; p >= 0; p = b.parent(p)) {
    if (b.name(p).side != JointSide::kNone) return b.name(p).side;
  }
  return JointSide::kNone;
}

// Two joints named by `terms`, one per side when the names give sides, else the first two
// (sides decided later). Joints outside `within` (when >= 0) are ignored.
std::vector<int> named_pair(const Body& b, std::initializer_list<std::string_view> terms,
                            int within) {
  std::vector<int> found = b.topmost([&](int j) { return b.name(j).says(terms); });
  if (within >= 0) {
    std::erase_if(found, [&](int j) { return !b.is_ancestor(within, j) || j == within; });
  }
  int left = -1, right = -1;
  for (int j : found) {
    const JointSide side = named_side(b, j);
    if (side == JointSide::kLeft && left < 0) left = j;
    if (side == JointSide::kRight && right < 0) right = j;
  }
  if (left >= 0 && right >= 0) return {left, right};
  if (found.size() == 2 && b.lca(found[0], found[1]) != found[0] &&
      b.lca(found[0], found[1]) != found[1]) {
    return found;
  }
  return {};
}

// The structural hips when names give no feet: the first joint with three branches of at
// least two joints (two legs and the spine), else the first with two or more children.
int structural_hips(const Body& b) {
  for (int j = 0; j < b.size(); ++j) {
    int branches = 0;
    for (int c : b.children(j)) branches += !b.name(c).helper && b.subtree(c) >= 2;
    if (branches >= 3) return j;
  }
  return -1;
}

// The leg chains below the hips when names give no feet: the two non-spine branches whose
// chain goes down furthest (a tail goes back, not down as far).
std::vector<int> structural_leg_roots(const Body& b, int hips, int spine_child, glm::vec3 up) {
  std::vector<int> roots;
  for (int c : b.children(hips)) {
    if (c == spine_child || b.name(c).helper) continue;
    roots.push_back(c);
  }
  // Legs under one pelvis joint (CC3 Hip -> Pelvis -> thighs).
  if (roots.size() == 1) {
    std::vector<int> below;
    for (int c : b.children(roots[0])) {
      if (!b.name(c).helper && b.subtree(c) >= 2) below.push_back(c);
    }
    if (below.size() >= 2) roots = below;
  }
  auto reach = [&](int root) {
    float lowest = 0;
    for (int j : b.chain_from(root))
      lowest = std::min(lowest, glm::dot(b.rest(j) - b.rest(hips), up));
    return lowest;
  };
  std::sort(roots.begin(), roots.end(), [&](int a, int c) { return reach(a) < reach(c); });
  if (roots.size() > 2) roots.resize(2);
  return roots;
}

// Along a leg chain: the ankle is the end of the last bone going down (steeper than 30
// degrees below level) and the toe the next joint, when there is one. A chain of four or more
// joints from the first bone going down whose last bone goes down too ends in a toe pointing
// down (CesiumMan's bind pose): the ankle is the joint before it.
void structural_foot(const Body& b, int root, glm::vec3 up, int* foot, int* toe) {
  std::vector<int> movers;
  const std::vector<int> chain = b.chain_from(root);
  for (size_t i = 0; i < chain.size(); ++i) {
    if (i + 1 < chain.size() && b.same_place(chain[i], chain[i + 1])) continue;
    movers.push_back(chain[i]);
  }
  *foot = -1;
  *toe = -1;
  int first_down = -1;
  bool last_down = false;
  for (size_t i = 1; i < movers.size(); ++i) {
    const glm::vec3 bone = b.rest(movers[i]) - b.rest(movers[i - 1]);
    last_down = glm::length(bone) > kSamePlaceM && glm::dot(glm::normalize(bone), -up) > 0.5f;
    if (last_down) {
      if (first_down < 0) first_down = static_cast<int>(i) - 1;
      *foot = movers[i];
      *toe = i + 1 < movers.size() ? movers[i + 1] : -1;
    }
  }
  if (first_down >= 0 && last_down && movers.size() - first_down >= 4) {
    *foot = movers[movers.size() - 2];
    *toe = movers.back();
  }
}

// The first joint along the chain from j that branches or ends: a hand (fingers) or a head.
int first_branch_or_end(const Body& b, int j) {
  for (int k : b.chain_from(j)) {
    int kids = 0;
    for (int c : b.children(k)) kids += !b.name(c).helper;
    if (kids != 1) return k;
  }
  return -1;
}

}  // namespace

const char* humanoid_role_name(int role) { return kRoleNames[role]; }

bool humanoid_role_optional(int role) {
  return role == kRoleSpine || role == kRoleNeck || role == kRoleShoulderL ||
         role == kRoleShoulderR || role == kRoleToesL || role == kRoleToesR;
}

const char* match_method_name(MatchMethod method) {
  switch (method) {
    case MatchMethod::kName:
      return "name";
    case MatchMethod::kStructure:
      return "structure";
    case MatchMethod::kGiven:
      return "map file";
    case MatchMethod::kSynthesized:
      return "synthesized";
    default:
      return "undriven";
  }
}

namespace {

Result<HumanoidRoles> find_roles(const Skeleton& skeleton, const Clip* pose, bool check_shape) {
  const Body b(skeleton, pose);
  RoleJoints r;
  r.fill(-1);

  // Extremities by name.
  std::vector<int> feet = named_pair(b, {"foot", "ankle"}, -1);
  std::vector<int> hands = named_pair(b, {"hand", "wrist"}, -1);
  std::vector<int> heads = b.topmost(
      [&](int j) { return b.name(j).says({"head"}) && b.name(j).side == JointSide::kNone; });

  // Hips: where both feet and the head part; else by name; else by structure.
  int hips = -1;
  if (feet.size() == 2 && !heads.empty()) {
    hips = b.lca(b.lca(feet[0], feet[1]), heads[0]);
    if (hips == heads[0] || hips == feet[0] || hips == feet[1]) hips = -1;
  }
  if (hips < 0) {
    const std::vector<int> named =
        b.topmost([&](int j) { return name_says_role(b.name(j), kRoleHips); });
    if (!named.empty()) hips = named[0];
  }
  if (hips < 0) hips = structural_hips(b);
  if (hips < 0) return not_biped("no hips: no joint where two legs and a spine part");
  r[kRoleHips] = hips;
  std::erase_if(feet, [&](int j) { return !b.is_ancestor(hips, j); });
  std::erase_if(hands, [&](int j) { return !b.is_ancestor(hips, j); });
  std::erase_if(heads, [&](int j) { return !b.is_ancestor(hips, j) || j == hips; });

  // The spine branch: the child of the hips holding the head or the hands, else the largest.
  int spine_child = -1;
  for (int c : b.children(hips)) {
    const int probe = !heads.empty() ? heads[0] : (hands.size() == 2 ? hands[0] : -1);
    if (probe >= 0 && b.is_ancestor(c, probe)) spine_child = c;
  }
  if (spine_child < 0) {
    for (int c : b.children(hips)) {
      if (b.name(c).helper) continue;
      bool holds_foot = false;
      for (int f : feet) holds_foot |= b.is_ancestor(c, f);
      if (holds_foot) continue;
      if (spine_child < 0 || b.subtree(c) > b.subtree(spine_child)) spine_child = c;
    }
  }
  if (spine_child < 0) return not_biped("nothing above the hips (no spine)");
  // The hands must be on the upper body.
  if (hands.size() == 2 &&
      (!b.is_ancestor(spine_child, hands[0]) || !b.is_ancestor(spine_child, hands[1]))) {
    hands.clear();
  }

  // Chest: where the arms meet; else the first joint of the spine that splits into two arms
  // (branches of three or more joints).
  int chest = -1;
  if (hands.size() == 2) {
    chest = b.lca(hands[0], hands[1]);
  } else {
    for (int j : b.chain_from(spine_child)) {
      int arms = 0;
      for (int c : b.children(j)) arms += !b.name(c).helper && b.subtree(c) >= 3;
      if (arms >= 2) {
        chest = j;
        break;
      }
    }
  }
  if (chest < 0 || chest == hips || !b.is_ancestor(spine_child, chest)) {
    return not_biped("no chest: no spine joint above the hips where two arms meet");
  }
  r[kRoleChest] = chest;
  const glm::vec3 up_guess = b.rest(chest) - b.rest(hips);
  if (glm::length(up_guess) < kSamePlaceM) return not_biped("its chest is at its hips at rest");
  const glm::vec3 up = glm::normalize(up_guess);

  // Arms, when names gave no hands: the two branches of the chest that mirror each other
  // best (equal lengths, ends placed symmetrically about the spine's line); the head is on
  // the largest remaining branch.
  std::vector<int> head_branches;
  if (hands.size() != 2) {
    std::vector<int> kids;
    for (int c : b.children(chest)) {
      if (!b.name(c).helper) kids.push_back(c);
    }
    auto reach = [&](int c, glm::vec3* end) {
      float length = 0;
      int prev = chest;
      for (int j : b.chain_from(c)) {
        length += glm::length(b.rest(j) - b.rest(prev));
        prev = j;
      }
      *end = b.rest(prev);
      return length;
    };
    float best = 1e9f;
    int arm_a = -1, arm_c = -1;
    for (size_t i = 0; i < kids.size(); ++i) {
      for (size_t k = i + 1; k < kids.size(); ++k) {
        if (b.subtree(kids[i]) < 3 || b.subtree(kids[k]) < 3) continue;
        glm::vec3 end_i, end_k;
        const float li = reach(kids[i], &end_i), lk = reach(kids[k], &end_k);
        glm::vec3 mid = 0.5f * (end_i + end_k) - b.rest(chest);
        mid -= glm::dot(mid, up) * up;
        const float score = std::abs(li - lk) + glm::length(mid);
        if (score < best) {
          best = score;
          arm_a = kids[i];
          arm_c = kids[k];
        }
      }
    }
    if (arm_a < 0) return not_biped("no two arms on its upper body");
    for (int c : kids) {
      if (c == arm_a || c == arm_c) continue;
      if (head_branches.empty() || b.subtree(c) > b.subtree(head_branches[0])) head_branches = {c};
    }
    hands.clear();
    for (int root : {arm_a, arm_c}) {
      const int hand = first_branch_or_end(b, root);
      if (hand >= 0) hands.push_back(hand);
    }
  }
  if (hands.size() != 2) return not_biped("no two arms on its upper body");

  std::array<Limb, 2> arms, legs;
  for (int k = 0; k < 2; ++k) {
    Limb& a = arms[k];
    a.end = hands[k];
    a.mid = b.mover_above(a.end, chest);
    a.root = a.mid >= 0 ? b.mover_above(a.mid, chest) : -1;
    if (a.root < 0) return not_biped("an arm with fewer than three joints below the chest");
    a.extra = b.mover_above(a.root, chest);
    a.side = named_side(b, a.end);
  }

  // Head: named and above the chest outside the arms, else the end of the chain above the
  // chest that is not an arm.
  std::erase_if(heads, [&](int j) {
    return !b.is_ancestor(chest, j) || j == chest || b.is_ancestor(arms[0].root, j) ||
           b.is_ancestor(arms[1].root, j);
  });
  if (heads.empty()) {
    if (head_branches.empty()) {
      for (int c : b.children(chest)) {
        if (!b.name(c).helper && !b.is_ancestor(c, arms[0].end) && !b.is_ancestor(c, arms[1].end)) {
          if (head_branches.empty() || b.subtree(c) > b.subtree(head_branches[0]))
            head_branches = {c};
        }
      }
    }
    if (!head_branches.empty()) {
      int head = first_branch_or_end(b, head_branches[0]);
      if (head >= 0 && b.parent(head) != chest && b.same_place(head, b.parent(head)))
        head = b.parent(head);
      if (head >= 0) heads = {head};
    }
  }
  if (heads.empty()) return not_biped("no head above the chest");
  const int head = heads[0];
  r[kRoleHead] = head;

  // Neck: the lowest joint between chest and head away from the chest (CC3's NeckTwist01
  // counts: it is the neck).
  std::vector<int> between;
  for (int p = b.parent(head); p >= 0 && p != chest; p = b.parent(p)) between.push_back(p);
  for (auto it = between.rbegin(); it != between.rend(); ++it) {
    if ((!b.name(*it).helper || b.name(*it).says({"neck"})) && !b.same_place(*it, chest)) {
      r[kRoleNeck] = *it;
      break;
    }
  }
  // Spine: between hips and chest, the first named as spine, else the first away from the
  // hips.
  between.clear();
  for (int p = b.parent(chest); p >= 0 && p != hips; p = b.parent(p)) between.push_back(p);
  std::reverse(between.begin(), between.end());
  for (int j : between) {
    if (r[kRoleSpine] < 0 && !b.name(j).helper && b.name(j).says({"spine"}) &&
        !b.same_place(j, hips)) {
      r[kRoleSpine] = j;
    }
  }
  for (int j : between) {
    if (r[kRoleSpine] < 0 && !b.name(j).helper && !b.same_place(j, hips)) r[kRoleSpine] = j;
  }

  // Legs.
  if (feet.size() != 2) {
    feet.clear();
    for (int root : structural_leg_roots(b, hips, spine_child, up)) {
      int foot = -1, toe = -1;
      structural_foot(b, root, up, &foot, &toe);
      if (foot >= 0) {
        feet.push_back(foot);
        legs[feet.size() - 1].extra = toe;
      }
    }
  } else {
    for (int k = 0; k < 2; ++k) {
      const std::vector<int> toes = b.topmost([&](int j) {
        return j != feet[k] && b.is_ancestor(feet[k], j) && name_says_role(b.name(j), kRoleToesL);
      });
      legs[k].extra = toes.empty() ? -1 : toes[0];
      if (legs[k].extra < 0) {
        // The first joint past the foot at another place (a generic toe), not a helper.
        for (int j : b.chain_from(feet[k])) {
          if (j != feet[k] && !b.same_place(j, feet[k])) {
            legs[k].extra = j;
            break;
          }
        }
      }
    }
  }
  if (feet.size() != 2) return not_biped("no two legs below the hips");
  for (int k = 0; k < 2; ++k) {
    Limb& l = legs[k];
    l.end = feet[k];
    l.mid = b.mover_above(l.end, hips);
    l.root = l.mid >= 0 ? b.mover_above(l.mid, hips) : -1;
    if (l.root < 0) return not_biped("a leg with fewer than three joints below the hips");
    if (b.is_ancestor(spine_child, l.end)) return not_biped("its legs hang from its spine");
    l.side = named_side(b, l.end);
  }

  // The shape of a biped: legs below the spine, arms not reaching the feet.
  glm::vec3 leg_dir(0);
  float leg_length = 0;
  for (const Limb& l : legs) {
    const glm::vec3 d = b.rest(l.end) - b.rest(l.root);
    leg_length += 0.5f * glm::length(d);
    if (glm::length(d) > kSamePlaceM) leg_dir += glm::normalize(d);
  }
  if (!(leg_length > kSamePlaceM)) return not_biped("its legs have no length at rest");
  leg_dir = glm::normalize(leg_dir);
  const float spine_leg_cos = glm::dot(up, leg_dir);
  if (check_shape && spine_leg_cos > std::cos(2.356f)) {  // less than 135 degrees apart
    return not_biped("its legs are at " + std::to_string(degrees(spine_leg_cos)) +
                     " degrees to its spine, where a biped's hang straight below it (an "
                     "animal on four legs?)");
  }
  const float foot_depth = -glm::dot(b.rest(legs[0].end) - b.rest(hips), up);
  for (const Limb& a : arms) {
    const float hand_depth = -glm::dot(b.rest(a.end) - b.rest(hips), up);
    if (check_shape && hand_depth > 0.7f * foot_depth) {
      return not_biped("its arms reach down to its feet (an animal on four legs?)");
    }
  }
  if (glm::dot(b.rest(head) - b.rest(chest), up) <= 0)
    return not_biped("its head is below its chest");

  // Sides: the names, else the facing direction (toes forward).
  auto swap_needed = [&](const std::array<Limb, 2>& limbs, glm::vec3 left) {
    if (limbs[0].side == JointSide::kLeft && limbs[1].side == JointSide::kRight) return false;
    if (limbs[0].side == JointSide::kRight && limbs[1].side == JointSide::kLeft) return true;
    return glm::dot(b.rest(limbs[0].root) - b.rest(limbs[1].root), left) < 0;
  };
  glm::vec3 forward(0);
  for (const Limb& l : legs) {
    if (l.extra >= 0) forward += b.rest(l.extra) - b.rest(l.end);
  }
  forward -= glm::dot(forward, up) * up;
  if (glm::length(forward) < 1e-3f) {
    forward = std::abs(up.z) > std::abs(up.y) ? glm::vec3(0, -1, 0) : glm::vec3(0, 0, 1);
    forward -= glm::dot(forward, up) * up;
  }
  const glm::vec3 left = glm::cross(up, glm::normalize(forward));
  if (swap_needed(arms, left)) std::swap(arms[0], arms[1]);
  if (swap_needed(legs, left)) std::swap(legs[0], legs[1]);
  for (int k = 0; k < 2; ++k) {
    const int arm = k == 0 ? kRoleShoulderL : kRoleShoulderR;
    r[arm] = arms[k].extra;
    r[arm + 1] = arms[k].root;
    r[arm + 2] = arms[k].mid;
    r[arm + 3] = arms[k].end;
    const int leg = k == 0 ? kRoleUpperLegL : kRoleUpperLegR;
    r[leg] = legs[k].root;
    r[leg + 1] = legs[k].mid;
    r[leg + 2] = legs[k].end;
    r[leg + 3] = legs[k].extra;
  }

  HumanoidRoles out;
  out.joint = r;
  for (int role = 0; role < kNumHumanoidRoles; ++role) {
    out.method[role] = r[role] < 0                             ? MatchMethod::kSynthesized
                       : name_says_role(b.name(r[role]), role) ? MatchMethod::kName
                                                               : MatchMethod::kStructure;
  }
  return out;
}

}  // namespace

Result<HumanoidRoles> find_humanoid_roles(const Skeleton& skeleton, const Clip* pose) {
  if (std::string problem = skeleton.validate(); !problem.empty()) {
    return Error{"skeleton: " + problem};
  }
  const int n = skeleton.num_joints();
  if (n < kMinJoints) {
    return not_biped("it has " + std::to_string(n) + (n == 1 ? " joint" : " joints") +
                     "; a humanoid skeleton has at least " + std::to_string(kMinJoints) +
                     " (hips, spine, head, three per arm and per leg)");
  }
  Result<HumanoidRoles> at_rest = find_roles(skeleton, nullptr, true);
  if (at_rest || !pose || pose->num_frames() == 0 || pose->skeleton.names != skeleton.names) {
    return at_rest;
  }
  // Some rest poses say nothing of the body (bandai2's bones all lie along X): the first
  // frame of the motion decides then.
  Result<HumanoidRoles> posed = find_roles(skeleton, pose, true);
  return posed ? posed : at_rest;
}

Result<HumanoidRoles> find_model_roles(const Skeleton& model) {
  if (std::string problem = model.validate(); !problem.empty()) {
    return Error{"skeleton: " + problem};
  }
  if (model.num_joints() < kMinJoints) return not_biped("too few joints");
  return find_roles(model, nullptr, false);
}

Result<HumanoidMatch> match_humanoid(const Skeleton& source, const Skeleton& model,
                                     const JointMap* overrides, const Clip* pose) {
  Result<HumanoidRoles> model_roles = find_model_roles(model);
  if (!model_roles) return Error{"model skeleton: " + model_roles.error()};
  Result<HumanoidRoles> found = find_humanoid_roles(source, pose);
  if (!found && found.error().rfind("skeleton: ", 0) == 0) {
    return Error{"source " + found.error()};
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
  }
  HumanoidMatch out;
  std::vector<MatchMethod> method(model.num_joints(), MatchMethod::kUndriven);
  if (found) {
    for (int role = 0; role < kNumHumanoidRoles; ++role) {
      const int m = model_roles->joint[role];
      if (m < 0) continue;
      method[m] = found->method[role];
      if (found->joint[role] >= 0)
        out.map.model_to_source[model.names[m]] = source.names[found->joint[role]];
    }
  }
  if (overrides) {
    // A source joint given to one model joint no longer drives the one it was matched to.
    for (const auto& [m, s] : overrides->model_to_source) {
      for (auto it = out.map.model_to_source.begin(); it != out.map.model_to_source.end();) {
        const bool taken = !s.empty() && it->second == s && it->first != m &&
                           !overrides->model_to_source.count(it->first);
        if (taken) method[model.find(it->first)] = MatchMethod::kSynthesized;
        it = taken ? out.map.model_to_source.erase(it) : std::next(it);
      }
    }
    for (const auto& [m, s] : overrides->model_to_source) {
      if (s.empty()) {
        out.map.model_to_source.erase(m);
      } else {
        out.map.model_to_source[m] = s;
      }
      method[model.find(m)] = s.empty() ? MatchMethod::kUndriven : MatchMethod::kGiven;
    }
  }
  std::vector<int> missing;
  for (int role = 0; role < kNumHumanoidRoles; ++role) {
    const int m = model_roles->joint[role];
    if (m < 0 || humanoid_role_optional(role)) continue;
    if (!out.map.model_to_source.count(model.names[m])) missing.push_back(role);
  }
  if (!found && !missing.empty()) return Error{found.error()};
  if (!missing.empty()) {
    return Error{"cannot map the skeleton onto the model: no joint for " + role_list(missing) +
                 " (give them in a joint map file)"};
  }
  // The synthesized ones say from what (the retargeter's rules, retarget.cpp).
  auto source_of = [&](int role) -> std::string {
    const int m = model_roles->joint[role];
    const auto it =
        m >= 0 ? out.map.model_to_source.find(model.names[m]) : out.map.model_to_source.end();
    return it == out.map.model_to_source.end() ? std::string("?") : it->second;
  };
  for (int m = 0; m < model.num_joints(); ++m) {
    JointMatch line;
    line.model_joint = model.names[m];
    const auto it = out.map.model_to_source.find(model.names[m]);
    if (it != out.map.model_to_source.end()) {
      line.source_joint = it->second;
      line.method = method[m] == MatchMethod::kSynthesized || method[m] == MatchMethod::kUndriven
                        ? MatchMethod::kGiven
                        : method[m];
    } else {
      int role = -1;
      for (int k = 0; k < kNumHumanoidRoles; ++k) {
        if (model_roles->joint[k] == m) role = k;
      }
      // An optional role without a source joint is synthesized by the retargeter, whether the
      // rig has none or a map gave it none.
      if (role >= 0 && humanoid_role_optional(role)) {
        line.method = MatchMethod::kSynthesized;
        switch (role) {
          case kRoleSpine:
            line.detail = "between " + source_of(kRoleHips) + " and " + source_of(kRoleChest);
            break;
          case kRoleNeck:
            line.detail = "between " + source_of(kRoleChest) + " and " + source_of(kRoleHead);
            break;
          case kRoleShoulderL:
          case kRoleShoulderR:
            line.detail = "on " + source_of(kRoleChest);
            break;
          default:
            line.detail = "ahead of " + source_of(role - 1);  // the foot
        }
      } else {
        line.method = MatchMethod::kUndriven;
      }
    }
    out.joints.push_back(line);
  }
  return out;
}

std::vector<std::string> anatomy_warnings(const Skeleton& model, const Skeleton& source,
                                          const std::vector<JointMatch>& joints) {
  // The source joint driving each model joint, -1 where none does.
  std::vector<int> driver(static_cast<size_t>(model.num_joints()), -1);
  for (const JointMatch& line : joints) {
    const int m = model.find(line.model_joint);
    if (m < 0 || line.source_joint.empty() || line.method == MatchMethod::kSynthesized ||
        line.method == MatchMethod::kUndriven)
      continue;
    driver[static_cast<size_t>(m)] = source.find(line.source_joint);
  }
  auto below = [&](int joint, int ancestor) {
    for (int j = source.parents[static_cast<size_t>(joint)]; j >= 0;
         j = source.parents[static_cast<size_t>(j)])
      if (j == ancestor) return true;
    return false;
  };
  std::vector<std::string> warnings;
  std::map<int, int> first_model_of;  // source joint -> the first model joint it drives
  for (int m = 0; m < model.num_joints(); ++m) {
    const int s = driver[static_cast<size_t>(m)];
    if (s < 0) continue;
    const auto [it, fresh] = first_model_of.emplace(s, m);
    if (!fresh) {
      warnings.push_back(source.names[static_cast<size_t>(s)] + " drives both " +
                         model.names[static_cast<size_t>(it->second)] + " and " +
                         model.names[static_cast<size_t>(m)]);
      continue;
    }
    int a = model.parents[static_cast<size_t>(m)];
    while (a >= 0 && driver[static_cast<size_t>(a)] < 0) a = model.parents[static_cast<size_t>(a)];
    if (a < 0) continue;
    const int sa = driver[static_cast<size_t>(a)];
    if (below(s, sa)) continue;
    warnings.push_back(model.names[static_cast<size_t>(m)] + " (" +
                       source.names[static_cast<size_t>(s)] + ") is not below " +
                       model.names[static_cast<size_t>(a)] + " (" +
                       source.names[static_cast<size_t>(sa)] + ") in the clip's hierarchy");
  }
  return warnings;
}

}  // namespace styleerd
