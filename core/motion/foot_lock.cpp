#include "core/motion/foot_lock.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <glm/gtx/quaternion.hpp>

#include "core/motion/forward_kinematics.h"

namespace styleerd {

namespace {

constexpr int kNumContacts = 4;

bool is_chain(const Skeleton& s, const LegJoints& leg) {
  const int n = s.num_joints();
  if (!leg.valid() || leg.hip >= n || leg.knee >= n || leg.ankle >= n || leg.toe >= n) {
    return false;
  }
  return s.parents[leg.knee] == leg.hip && s.parents[leg.ankle] == leg.knee &&
         s.parents[leg.toe] == leg.ankle && leg.hip > 0;
}

// Lock weight and target per frame for one contact point: runs of planted frames, ramps of
// `ramp` frames around them. Where two ramps overlap the nearer run wins.
struct Lock {
  std::vector<float> weight;
  std::vector<glm::vec3> target;
  std::vector<int> frame;  // the run frame whose target a locked frame takes
};

// `positions`: the point's own path (held from a run's first frame); `follow`, when not
// empty, the path a run follows frame by frame instead.
Lock plan_lock(std::span<const float> contacts, int channel, int frames, int ramp,
               const std::vector<glm::vec3>& positions, const std::vector<glm::vec3>& follow) {
  Lock lock;
  lock.weight.assign(frames, 0.0f);
  lock.target.assign(frames, glm::vec3(0));
  lock.frame.assign(frames, 0);
  std::vector<int> distance(frames, 1 << 30);
  int f = 0;
  while (f < frames) {
    if (contacts[static_cast<size_t>(f) * kNumContacts + channel] <= 0.5f) {
      ++f;
      continue;
    }
    const int start = f;
    while (f < frames && contacts[static_cast<size_t>(f) * kNumContacts + channel] > 0.5f) ++f;
    const int end = f;  // exclusive
    for (int k = std::max(0, start - ramp); k < std::min(frames, end + ramp); ++k) {
      const int d = k < start ? start - k : (k >= end ? k - end + 1 : 0);
      if (d >= distance[k]) continue;
      distance[k] = d;
      // Smoothstep from 0 at `ramp + 1` frames away to 1 on the run.
      const float x = 1.0f - static_cast<float>(d) / static_cast<float>(ramp + 1);
      lock.weight[k] = x * x * (3.0f - 2.0f * x);
      lock.frame[k] = follow.empty() ? start : std::clamp(k, start, end - 1);
      lock.target[k] = follow.empty() ? positions[start] : follow[lock.frame[k]];
    }
  }
  return lock;
}

// Two-bone IK in world space: rotates the hip and knee so that the ankle reaches `target`
// (or gets as near as the leg allows). `bend_axis` carries the last good knee axis.
// Returns where the ankle ends up.
glm::vec3 solve_leg(glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 target, glm::quat& hip_world,
                    glm::quat& knee_world, glm::vec3& bend_axis) {
  const float lab = glm::length(b - a), lcb = glm::length(c - b);
  if (lab < 1e-6f || lcb < 1e-6f) return c;
  const float lat =
      std::clamp(glm::length(target - a), std::abs(lab - lcb) + 1e-5f, (lab + lcb) * 0.9999f);
  glm::vec3 n = glm::cross(a - b, c - b);
  if (glm::length(n) > 1e-6f) {
    n = glm::normalize(n);
    bend_axis = n;
  } else {
    n = bend_axis;
  }
  auto angle = [](glm::vec3 u, glm::vec3 v) {
    return std::acos(std::clamp(glm::dot(glm::normalize(u), glm::normalize(v)), -1.0f, 1.0f));
  };
  const float knee_now = angle(a - b, c - b);
  const float knee_want =
      std::acos(std::clamp((lab * lab + lcb * lcb - lat * lat) / (2 * lab * lcb), -1.0f, 1.0f));
  const glm::quat bend = glm::angleAxis(knee_want - knee_now, n);
  knee_world = glm::normalize(bend * knee_world);
  const glm::vec3 c_bent = b + bend * (c - b);
  const glm::vec3 from = c_bent - a, to = target - a;
  if (glm::length(from) < 1e-6f || glm::length(to) < 1e-6f) return c_bent;
  const glm::quat swing = glm::rotation(glm::normalize(from), glm::normalize(to));
  hip_world = glm::normalize(swing * hip_world);
  knee_world = glm::normalize(swing * knee_world);
  return a + swing * from;
}

}  // namespace

Status apply_foot_lock(Clip& clip, const LegJoints& left, const LegJoints& right,
                       std::span<const float> contacts, const FootLockOptions& options) {
  const int frames = clip.num_frames();
  const int n = clip.num_joints();
  if (!is_chain(clip.skeleton, left) || !is_chain(clip.skeleton, right)) {
    return Error{"foot lock: the leg joints are not hip -> knee -> ankle -> toe chains of '" +
                 clip.name + "'"};
  }
  if (contacts.size() != static_cast<size_t>(frames) * kNumContacts) {
    return Error{"foot lock: " + std::to_string(contacts.size()) + " contact values for " +
                 std::to_string(frames) + " frames (expected 4 per frame)"};
  }
  const Clip* ref = options.reference;
  if (ref && (ref->skeleton.parents != clip.skeleton.parents || ref->num_frames() != frames)) {
    return Error{"foot lock: the reference clip '" + ref->name + "' is not on the skeleton of '" +
                 clip.name + "' with " + std::to_string(frames) + " frames"};
  }
  if (frames == 0) return Status::Ok();
  const int ramp = std::max(0, static_cast<int>(std::lround(options.blend_seconds * clip.fps)));

  std::vector<glm::quat> rot(n);
  std::vector<glm::vec3> pos(n);
  const LegJoints legs[2] = {left, right};
  Lock heel[2], toe[2];
  // The reference's floor per side: the lowest ankle and toe heights over the clip.
  const bool keep_floor = ref && options.keep_above_reference_floor;
  float floor_ankle[2] = {-1e30f, -1e30f}, floor_toe[2] = {-1e30f, -1e30f};
  // The contact points' paths (forward kinematics a frame at a time: memory per frame for
  // four points, not for every joint) and, with a reference, the reference's points and
  // foot orientation per frame: a followed foot takes it, so its heel and toe both land
  // where the reference's are, whichever of them is planted.
  std::vector<glm::vec3> ankle_path[2], toe_path[2], ref_ankle[2], ref_toe[2];
  std::vector<glm::quat> ref_foot[2];
  glm::vec3 to_right(0.0f);
  for (int side = 0; side < 2; ++side) {
    ankle_path[side].resize(frames);
    toe_path[side].resize(frames);
    if (ref) {
      ref_ankle[side].resize(frames);
      ref_toe[side].resize(frames);
      ref_foot[side].resize(frames);
      floor_ankle[side] = floor_toe[side] = 1e30f;
    }
  }
  for (int f = 0; f < frames; ++f) {
    forward_kinematics(clip, f, pos, rot);
    // Until a bent knee shows its axis: the pelvis' left-to-right direction at the first
    // frame, about which a knee bends the shin backwards.
    if (f == 0) to_right = pos[right.hip] - pos[left.hip];
    for (int side = 0; side < 2; ++side) {
      ankle_path[side][f] = pos[legs[side].ankle];
      toe_path[side][f] = pos[legs[side].toe];
    }
    if (!ref) continue;
    forward_kinematics(*ref, f, pos, rot);
    for (int side = 0; side < 2; ++side) {
      ref_ankle[side][f] = pos[legs[side].ankle];
      ref_toe[side][f] = pos[legs[side].toe];
      ref_foot[side][f] = rot[legs[side].ankle];
      floor_ankle[side] = std::min(floor_ankle[side], ref_ankle[side][f].y);
      floor_toe[side] = std::min(floor_toe[side], ref_toe[side][f].y);
    }
  }
  if (!keep_floor) {
    for (int side = 0; side < 2; ++side) floor_ankle[side] = floor_toe[side] = -1e30f;
  }
  for (int side = 0; side < 2; ++side) {
    heel[side] = plan_lock(contacts, 2 * side, frames, ramp, ankle_path[side], ref_ankle[side]);
    // A toe run that starts while the heel is held takes its target where the held foot
    // puts the toe, so the two locks agree (a followed reference agrees with itself).
    if (!ref) {
      for (int f = 0; f < frames; ++f) {
        toe_path[side][f] += heel[side].weight[f] * (heel[side].target[f] - ankle_path[side][f]);
      }
    }
    // Following a reference, a planted toe puts the ankle where the reference's is.
    toe[side] = plan_lock(contacts, 2 * side + 1, frames, ramp, toe_path[side],
                          ref ? ref_ankle[side] : ref_toe[side]);
    // Freed as soon as planned (a long clip's paths are four points a frame each).
    std::vector<glm::vec3>().swap(ankle_path[side]);
    std::vector<glm::vec3>().swap(toe_path[side]);
    std::vector<glm::vec3>().swap(ref_ankle[side]);
    std::vector<glm::vec3>().swap(ref_toe[side]);
  }

  const glm::vec3 default_axis =
      glm::length(to_right) > 1e-6f ? glm::normalize(to_right) : glm::vec3(-1, 0, 0);
  glm::vec3 bend_axis[2] = {default_axis, default_axis};
  for (int f = 0; f < frames; ++f) {
    forward_kinematics(clip, f, pos, rot);
    std::span<glm::quat> local = clip.rotations(f);
    for (int side = 0; side < 2; ++side) {
      const LegJoints& leg = legs[side];
      const float wh = heel[side].weight[f], wt = toe[side].weight[f];
      const glm::vec3 ankle = pos[leg.ankle], toe_pos = pos[leg.toe];
      const glm::vec3 toe_point = ref ? ankle : toe_pos;  // what the toe lock's target is for
      glm::vec3 shift = wh * (heel[side].target[f] - ankle) +
                        (1.0f - wh) * wt * (toe[side].target[f] - toe_point);
      const bool under = ankle.y + shift.y < floor_ankle[side] || toe_pos.y < floor_toe[side];
      if (wh <= 0.0f && wt <= 0.0f && !under) continue;
      shift.y = std::max(shift.y, floor_ankle[side] - ankle.y);
      const glm::quat parent_world = rot[clip.skeleton.parents[leg.hip]];
      glm::quat hip_world = rot[leg.hip], knee_world = rot[leg.knee];
      glm::quat ankle_world = rot[leg.ankle];
      const glm::vec3 reached = solve_leg(pos[leg.hip], pos[leg.knee], ankle, ankle + shift,
                                          hip_world, knee_world, bend_axis[side]);
      // Heel and toe both planted: also turn the foot so the toe points at its target.
      const glm::vec3 toe_dir = toe_pos - ankle, toe_want = toe[side].target[f] - reached;
      if (ref && (wh > 0.0f || wt > 0.0f)) {
        const int at = wh >= wt ? heel[side].frame[f] : toe[side].frame[f];
        ankle_world = glm::normalize(glm::slerp(ankle_world, ref_foot[side][at], std::max(wh, wt)));
      } else if (wh > 0.0f && wt > 0.0f && glm::length(toe_dir) > 1e-6f &&
                 glm::length(toe_want) > 1e-6f) {
        const glm::quat turn = glm::rotation(glm::normalize(toe_dir), glm::normalize(toe_want));
        ankle_world =
            glm::normalize(glm::slerp(glm::quat(1, 0, 0, 0), turn, wh * wt) * ankle_world);
      }
      // A toe under the reference's floor: the foot turns about the ankle to lift it.
      const glm::vec3 toe_now = reached + ankle_world * glm::conjugate(rot[leg.ankle]) * toe_dir;
      const float toe_length = glm::length(toe_dir);
      if (toe_now.y < floor_toe[side] && toe_length > 1e-6f) {
        const glm::vec3 from = toe_now - reached;
        const float lift = std::min(floor_toe[side] - reached.y, toe_length);
        glm::vec3 flat(from.x, 0.0f, from.z);
        if (glm::length(flat) < 1e-6f) flat = glm::vec3(0, 0, 1);
        const glm::vec3 want =
            glm::normalize(flat) *
                std::sqrt(std::max(0.0f, toe_length * toe_length - lift * lift)) +
            glm::vec3(0, lift, 0);
        ankle_world =
            glm::normalize(glm::rotation(glm::normalize(from), glm::normalize(want)) * ankle_world);
      }
      local[leg.hip] = glm::normalize(glm::conjugate(parent_world) * hip_world);
      local[leg.knee] = glm::normalize(glm::conjugate(hip_world) * knee_world);
      local[leg.ankle] = glm::normalize(glm::conjugate(knee_world) * ankle_world);
    }
  }
  return Status::Ok();
}

float mean_contact_slide_m_s(const Clip& clip, const LegJoints& left, const LegJoints& right,
                             std::span<const float> contacts) {
  const int frames = clip.num_frames();
  const int n = clip.num_joints();
  if (frames < 2 || contacts.size() != static_cast<size_t>(frames) * kNumContacts) return 0.0f;
  // Forward kinematics a frame at a time, keeping the previous frame's contact points.
  std::vector<glm::vec3> pos(n);
  std::vector<glm::quat> rot(n);
  const int points[kNumContacts] = {left.ankle, left.toe, right.ankle, right.toe};
  glm::vec3 previous[kNumContacts];
  forward_kinematics(clip, 0, pos, rot);
  for (int c = 0; c < kNumContacts; ++c) previous[c] = pos[points[c]];
  double total = 0.0;
  int count = 0;
  for (int f = 1; f < frames; ++f) {
    forward_kinematics(clip, f, pos, rot);
    for (int c = 0; c < kNumContacts; ++c) {
      const glm::vec3 now = pos[points[c]];
      const glm::vec3 before = previous[c];
      previous[c] = now;
      if (contacts[static_cast<size_t>(f) * kNumContacts + c] <= 0.5f ||
          contacts[static_cast<size_t>(f - 1) * kNumContacts + c] <= 0.5f) {
        continue;
      }
      glm::vec3 d = now - before;
      d.y = 0;
      total += glm::length(d) * clip.fps;
      ++count;
    }
  }
  return count > 0 ? static_cast<float>(total / count) : 0.0f;
}

}  // namespace styleerd
