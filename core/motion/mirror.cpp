#include "core/motion/mirror.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>

#include "core/motion/joint_names.h"
#include "core/motion/lower_case.h"

namespace styleerd {

namespace {

// The rotation of the world reflected through the plane normal to `axis`: M R M with M the
// identity but -1 on that axis. The rotation's component about the axis is kept, the others
// turn the other way.
glm::quat reflected(const glm::quat& q, int axis) {
  return glm::quat(q.w, axis == 0 ? q.x : -q.x, axis == 1 ? q.y : -q.y, axis == 2 ? q.z : -q.z);
}

glm::vec3 reflected(glm::vec3 v, int axis) {
  v[axis] = -v[axis];
  return v;
}

// The 24 rotations that take the axes onto the axes (signed permutations of determinant 1).
std::vector<glm::quat> quarter_turn_rotations() {
  std::vector<glm::quat> out;
  const std::array<std::array<int, 3>, 6> perms = {
      {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}}};
  for (const auto& p : perms) {
    for (int signs = 0; signs < 8; ++signs) {
      glm::mat3 m(0.0f);
      for (int c = 0; c < 3; ++c) m[c][p[c]] = (signs >> c & 1) != 0 ? -1.0f : 1.0f;
      if (glm::determinant(m) > 0.0f) out.push_back(glm::normalize(glm::quat_cast(m)));
    }
  }
  return out;
}

glm::quat snapped(const glm::quat& q) {
  static const std::vector<glm::quat> candidates = quarter_turn_rotations();
  const glm::quat* best = &candidates.front();
  float best_dot = -1.0f;
  for (const glm::quat& c : candidates) {
    const float d = std::abs(glm::dot(q, c));
    if (d > best_dot) {
      best_dot = d;
      best = &c;
    }
  }
  const float angle = 2.0f * std::acos(std::min(1.0f, best_dot));
  constexpr float kSnapRad = 20.0f * 3.14159265f / 180.0f;
  return angle < kSnapRad ? *best : q;
}

bool is_word_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0; }

// `word` (lower case) written in the case of `like`: "LEFT" -> "RIGHT", "Left" -> "Right".
std::string in_case_of(std::string_view word, std::string_view like) {
  std::string out(word);
  const bool all_upper = std::all_of(like.begin(), like.end(), [](char c) {
    return std::isupper(static_cast<unsigned char>(c)) != 0;
  });
  if (all_upper) {
    for (char& c : out) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  } else if (!like.empty() && std::isupper(static_cast<unsigned char>(like[0])) != 0) {
    out[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(out[0])));
  }
  return out;
}

// Two words that differ only by the side they say: "l"/"r", "left"/"right", glued to the rest
// ("lhand"/"rhand") or as a prefix or suffix word ("leftarm"/"rightarm").
bool side_pair(const std::string& a, const std::string& b) {
  for (const auto& [x, y] : {std::pair<std::string_view, std::string_view>{"left", "right"},
                             {"right", "left"},
                             {"l", "r"},
                             {"r", "l"}}) {
    if (a.starts_with(x) && b.starts_with(y) && a.substr(x.size()) == b.substr(y.size())) {
      return true;
    }
    if (a.ends_with(x) && b.ends_with(y) &&
        a.substr(0, a.size() - x.size()) == b.substr(0, b.size() - y.size())) {
      return true;
    }
  }
  return false;
}

// The same words but for those that say the side, which say the other side.
bool other_side_of(const JointName& a, const JointName& b) {
  if (a.words.size() != b.words.size()) return false;
  bool differs = false;
  for (size_t i = 0; i < a.words.size(); ++i) {
    if (a.words[i] == b.words[i]) continue;
    if (!side_pair(a.words[i], b.words[i])) return false;
    differs = true;
  }
  return differs;
}

}  // namespace

Result<std::vector<int>> mirror_partners(const Skeleton& skeleton) {
  const int n = skeleton.num_joints();
  std::vector<JointName> parsed;
  parsed.reserve(static_cast<size_t>(n));
  for (const std::string& name : skeleton.names) parsed.push_back(parse_joint_name(name));
  std::vector<int> partners(static_cast<size_t>(n), -1);
  // Parents come before children, so a joint's parent is paired when the joint is.
  auto hangs_right = [&](int j, int k) {
    const int parent = skeleton.parents[j];
    return skeleton.parents[k] == (parent == kNoParent ? kNoParent : partners[parent]);
  };
  for (int j = 0; j < n; ++j) {
    if (partners[j] >= 0) continue;  // paired from its partner
    // By name; a side the parser does not read ("lhand" of CMU's "rhand") pairs by the words.
    const JointSide side = parsed[j].side;
    const JointSide other = side == JointSide::kLeft    ? JointSide::kRight
                            : side == JointSide::kRight ? JointSide::kLeft
                                                        : JointSide::kNone;
    int found = -1, named = -1;  // named: the name's partner, hanging elsewhere
    for (int k = 0; k < n && found < 0; ++k) {
      if (k != j && partners[k] < 0 && parsed[k].side == other &&
          other_side_of(parsed[j], parsed[k])) {
        (hangs_right(j, k) ? found : named) = k;
      }
    }
    // Else by where it hangs, for sides the names do not pair (CesiumMan's arm chains are
    // numbered up one side and down the other: "arm_joint_R", "arm_joint_R__2_" against
    // "arm_joint_L__4_", "arm_joint_L__3_"): the one unpaired joint of the other side that
    // hangs from the parent's partner.
    const int parent = skeleton.parents[j];
    if (found < 0 && side != JointSide::kNone && parent != kNoParent && partners[parent] >= 0) {
      int candidates = 0;
      for (int k = 0; k < n; ++k) {
        if (k != j && partners[k] < 0 && parsed[k].side == other &&
            skeleton.parents[k] == partners[parent]) {
          found = k;
          ++candidates;
        }
      }
      if (candidates != 1) found = -1;
    }
    if (found >= 0) {
      partners[j] = found;
      partners[found] = j;
    } else if (side == JointSide::kNone) {
      partners[j] = j;
    } else if (named >= 0) {
      const int from = skeleton.parents[named];
      return Error{"joint '" + skeleton.names[j] + "' has a side but no joint of the other side " +
                   "where its mirror would hang ('" + skeleton.names[named] + "' hangs from " +
                   (from == kNoParent ? std::string("nothing") : "'" + skeleton.names[from] + "'") +
                   ")"};
    } else {
      return Error{"joint '" + skeleton.names[j] + "' has a side but no joint of the other side"};
    }
  }
  for (int j = 0; j < n; ++j) {
    if (!hangs_right(j, partners[j])) {
      return Error{"joint '" + skeleton.names[j] + "' and its partner '" +
                   skeleton.names[partners[j]] + "' hang from joints that are not partners"};
    }
  }
  return partners;
}

Result<MirrorMap> mirror_map(const Skeleton& skeleton, std::span<const glm::quat> reference_pose) {
  const int n = skeleton.num_joints();
  if (static_cast<int>(reference_pose.size()) != n) {
    return Error{"the reference pose has " + std::to_string(reference_pose.size()) +
                 " rotations for " + std::to_string(n) + " joints"};
  }
  Result<std::vector<int>> partners = mirror_partners(skeleton);
  if (!partners) return Error{"cannot mirror: " + partners.error()};
  MirrorMap map;
  map.partners = std::move(partners).value();
  for (int j = 0; j < n; ++j) map.pairs += map.partners[j] > j ? 1 : 0;
  if (map.pairs == 0) return Error{"cannot mirror: no joint has a left or right partner"};

  std::vector<glm::quat> world(static_cast<size_t>(n));
  for (int j = 0; j < n; ++j) {
    const int parent = skeleton.parents[j];
    const glm::quat local = glm::normalize(reference_pose[j]);
    world[j] = parent == kNoParent ? local : glm::normalize(world[parent] * local);
  }
  // The body's left-right axis: the world axis along which the partners stand apart most.
  std::vector<glm::vec3> positions(static_cast<size_t>(n));
  for (int j = 0; j < n; ++j) {
    const int parent = skeleton.parents[j];
    positions[j] = parent == kNoParent
                       ? glm::vec3(0.0f)
                       : positions[parent] + world[parent] * skeleton.rest_offsets[j];
  }
  glm::vec3 apart(0.0f);
  for (int j = 0; j < n; ++j) apart += glm::abs(positions[j] - positions[map.partners[j]]);
  map.axis = apart.x >= apart.y && apart.x >= apart.z ? 0 : (apart.y >= apart.z ? 1 : 2);
  map.corrections.resize(static_cast<size_t>(n));
  for (int j = 0; j < n; ++j) {
    map.corrections[j] = snapped(
        glm::normalize(glm::conjugate(reflected(world[map.partners[j]], map.axis)) * world[j]));
  }
  // The offsets must mirror: r_parent * o_j = M * o_partner(j).
  for (int j = 0; j < n; ++j) {
    const int parent = skeleton.parents[j];
    if (parent == kNoParent) continue;
    const glm::vec3 own = map.corrections[parent] * skeleton.rest_offsets[j];
    const glm::vec3 other = reflected(skeleton.rest_offsets[map.partners[j]], map.axis);
    const float bone = std::max(glm::length(own), glm::length(other));
    if (glm::length(own - other) > 0.01f + 0.15f * bone) {
      return Error{"cannot mirror: the offset of '" + skeleton.names[j] +
                   "' is not the mirror of '" + skeleton.names[map.partners[j]] +
                   "''s in the reference pose"};
    }
  }
  return map;
}

Clip mirror_clip(const Clip& clip, const MirrorMap& map) {
  Clip out = clip;
  const int n = clip.num_joints();
  const Skeleton& skeleton = clip.skeleton;
  for (int f = 0; f < clip.num_frames(); ++f) {
    const std::span<const glm::quat> in = clip.rotations(f);
    const std::span<glm::quat> q = out.rotations(f);
    for (int j = 0; j < n; ++j) {
      const int parent = skeleton.parents[j];
      const glm::quat played = reflected(in[map.partners[j]], map.axis) * map.corrections[j];
      q[j] = glm::normalize(parent == kNoParent ? played
                                                : glm::conjugate(map.corrections[parent]) * played);
    }
    out.root_translations[f] = reflected(clip.root_translations[f], map.axis);
    const size_t first = static_cast<size_t>(f) * static_cast<size_t>(n);
    for (int j = 0; j < n; ++j) {
      const int parent = skeleton.parents[j];
      const size_t from = first + static_cast<size_t>(map.partners[j]);
      if (clip.has_local_translations()) {
        const glm::vec3 t = reflected(clip.local_translations[from], map.axis);
        out.local_translations[first + j] =
            parent == kNoParent ? t : glm::conjugate(map.corrections[parent]) * t;
      }
      if (clip.has_local_scales()) out.local_scales[first + j] = clip.local_scales[from];
    }
  }
  return out;
}

std::string mirrored_label(const std::string& label) {
  std::string out;
  out.reserve(label.size() + 1);
  size_t i = 0;
  while (i < label.size()) {
    const bool word_start = i == 0 || !is_word_char(label[i - 1]);
    bool swapped = false;
    if (word_start) {
      for (const auto& [from, to] :
           {std::pair<std::string_view, std::string_view>{"left", "right"}, {"right", "left"}}) {
        const size_t end = i + from.size();
        if (lower_case(std::string_view(label).substr(i, from.size())) == from &&
            (end == label.size() || !is_word_char(label[end]))) {
          out += in_case_of(to, std::string_view(label).substr(i, from.size()));
          i = end;
          swapped = true;
          break;
        }
      }
    }
    if (!swapped) out += label[i++];
  }
  return out;
}

}  // namespace styleerd
