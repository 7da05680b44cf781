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

// True when `ancestor` is a proper ancestor of `joint`.
bool is_ancestor(const Skeleton& s, int ancestor, int joint) {
  for (int j = s.parents[joint]; j >= 0; j = s.parents[j]) {
    if (j == ancestor) return true;
  }
  return false;
}

float height(glm::vec3 p, glm::vec3 up) { return glm::dot(p, up); }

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
      lock.frame[k] = follow.empty() ? start : k;
      lock.target[k] = follow.empty() ? positions[start] : follow[lock.frame[k]];
    }
  }
  return lock;
}

// Adds to `path` (one foot's followed reference path) the body shift of each planted stretch of
// that foot (heel or toe down) at its first frame, held through the stretch and interpolated
// linearly between stretches (the nearest stretch's before the first and after the last).
void shift_planted(std::span<const float> contacts, int side, const std::vector<glm::vec3>& shift,
                   std::vector<glm::vec3>& path) {
  const int frames = static_cast<int>(path.size());
  auto planted = [&](int f) {
    return contacts[static_cast<size_t>(f) * kNumContacts + 2 * side] > 0.5f ||
           contacts[static_cast<size_t>(f) * kNumContacts + 2 * side + 1] > 0.5f;
  };
  int last_end = -1;  // the last stretch's last frame
  glm::vec3 last_shift(0.0f);
  int f = 0;
  while (f < frames) {
    if (!planted(f)) {
      ++f;
      continue;
    }
    const int start = f;
    while (f < frames && planted(f)) ++f;
    const glm::vec3 s = shift[start];
    for (int k = last_end + 1; k < start; ++k) {
      const float t = last_end < 0
                          ? 1.0f
                          : static_cast<float>(k - last_end) / static_cast<float>(start - last_end);
      path[k] += last_end < 0 ? s : last_shift + t * (s - last_shift);
    }
    for (int k = start; k < f; ++k) path[k] += s;
    last_end = f - 1;
    last_shift = s;
  }
  // After the last stretch its shift holds; a foot never planted follows the body.
  for (int k = last_end + 1; k < frames; ++k) path[k] += last_end < 0 ? shift[k] : last_shift;
}

// The angle at the knee (pi: a straight leg) of hip a, knee b and ankle c.
float knee_angle(glm::vec3 a, glm::vec3 b, glm::vec3 c) {
  const glm::vec3 u = a - b, v = c - b;
  if (glm::length(u) < 1e-6f || glm::length(v) < 1e-6f) return glm::pi<float>();
  return std::acos(std::clamp(glm::dot(glm::normalize(u), glm::normalize(v)), -1.0f, 1.0f));
}

// The most the IK may open a knee whose angle is `now`: a bend of min_bend_rad, or the
// leg's own bend where it is straighter (FootLockOptions::min_knee_bend_deg).
float widest_knee(float now, float min_bend_rad) {
  return std::max(now, glm::pi<float>() - min_bend_rad);
}

// How far from the hip the ankle of a leg with thigh lab and shin lcb is at knee angle k.
float hip_to_ankle(float lab, float lcb, float k) {
  return std::sqrt(std::max(0.0f, lab * lab + lcb * lcb - 2.0f * lab * lcb * std::cos(k)));
}

// Two-bone IK in world space: rotates the hip and knee so that the ankle reaches `target`
// (or gets as near as the leg allows without opening the knee beyond widest_knee).
// `bend_axis` carries the last good knee axis. Returns where the ankle ends up.
glm::vec3 solve_leg(glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 target, float min_bend_rad,
                    glm::quat& hip_world, glm::quat& knee_world, glm::vec3& bend_axis) {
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
  const float knee_now = knee_angle(a, b, c);
  const float knee_want = std::min(
      std::acos(std::clamp((lab * lab + lcb * lcb - lat * lat) / (2 * lab * lcb), -1.0f, 1.0f)),
      widest_knee(knee_now, min_bend_rad));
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

// How far the body must come down (along `up`) for a hip at `hip` to put the ankle at
// `target` with a leg of `reach`: 0 when it reaches, at most `most`.
float drop_to_reach(glm::vec3 hip, glm::vec3 target, float reach, glm::vec3 up, float most) {
  const glm::vec3 v = target - hip;
  if (glm::dot(v, v) <= reach * reach) return 0.0f;
  const float h = height(v, up);
  const float across2 = std::max(0.0f, glm::dot(v, v) - h * h);
  // With the hip lowered by d the height difference is h + d (h < 0: the target is below).
  const float d = -h - std::sqrt(std::max(0.0f, reach * reach - across2));
  return std::clamp(d, 0.0f, most);
}

// Per frame the most of `amount` at any frame within `ramp` frames, eased (smoothstep) down to
// 0 beyond them, so a body moved by it never jumps from one frame to the next.
std::vector<float> eased_over_ramp(const std::vector<float>& amount, int ramp) {
  const int frames = static_cast<int>(amount.size());
  std::vector<float> eased(amount.size(), 0.0f);
  for (int k = 0; k < frames; ++k) {
    if (amount[k] <= 0.0f) continue;
    for (int f = std::max(0, k - ramp); f <= std::min(frames - 1, k + ramp); ++f) {
      const float x = 1.0f - static_cast<float>(std::abs(f - k)) / static_cast<float>(ramp + 1);
      eased[f] = std::max(eased[f], amount[k] * x * x * (3.0f - 2.0f * x));
    }
  }
  return eased;
}

// plan_lock's `follow` for a lock that holds each run's first position.
const std::vector<glm::vec3> kHold;

}  // namespace

bool is_leg_chain(const Skeleton& s, const LegJoints& leg) {
  const int n = s.num_joints();
  if (!leg.valid() || leg.hip >= n || leg.knee >= n || leg.ankle >= n || leg.toe >= n ||
      leg.hip == 0) {
    return false;
  }
  return is_ancestor(s, leg.hip, leg.knee) && is_ancestor(s, leg.knee, leg.ankle) &&
         (leg.toe < 0 || is_ancestor(s, leg.ankle, leg.toe));
}

Status apply_foot_lock(Clip& clip, const LegJoints& left, const LegJoints& right,
                       std::span<const float> contacts, const FootLockOptions& options) {
  const int frames = clip.num_frames();
  const int n = clip.num_joints();
  if (!is_leg_chain(clip.skeleton, left) || !is_leg_chain(clip.skeleton, right)) {
    return Error{"foot lock: the leg joints are not hip -> knee -> ankle (-> toe) chains of '" +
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
  // Following the reference's feet, or only keeping above its floor.
  const bool follow = ref && options.follow_reference;
  const int body = follow ? options.shift_with_body : -1;
  if (body >= n) {
    return Error{"foot lock: shift_with_body " + std::to_string(body) + " is not a joint of '" +
                 clip.name + "'"};
  }
  if (frames == 0) return Status::Ok();
  const int ramp = std::max(0, static_cast<int>(std::lround(options.blend_seconds * clip.fps)));
  const float min_bend_rad = glm::radians(std::clamp(options.min_knee_bend_deg, 0.0f, 180.0f));
  const glm::vec3 up =
      glm::length(options.up) > 1e-6f ? glm::normalize(options.up) : glm::vec3(0.0f, 1.0f, 0.0f);
  // The toe's position, or the ankle's for a leg without a toe.
  auto toe_of = [](const LegJoints& leg) { return leg.toe >= 0 ? leg.toe : leg.ankle; };

  std::vector<glm::quat> rot(n);
  std::vector<glm::vec3> pos(n);
  const LegJoints legs[2] = {left, right};
  Lock heel[2], toe[2];
  // The reference's floor per side: the lowest height of the ankle, and of each joint below it
  // (toe, toe end), over the clip.
  const bool keep_floor = ref && options.keep_above_reference_floor;
  float floor_ankle[2] = {-1e30f, -1e30f};
  std::vector<int> foot_points[2];  // the joints below the ankle (parents come first)
  std::vector<float> floor_point[2];
  for (int side = 0; side < 2; ++side) {
    std::vector<char> below(n, 0);
    for (int j = 0; j < n; ++j) {
      const int parent = clip.skeleton.parents[j];
      below[j] = parent >= 0 && (parent == legs[side].ankle || below[parent]);
      if (below[j]) foot_points[side].push_back(j);
    }
    floor_point[side].assign(foot_points[side].size(), keep_floor ? 1e30f : -1e30f);
  }
  // The contact points' paths (forward kinematics a frame at a time: memory per frame for
  // four points, not for every joint) and, with a reference, the reference's points and
  // foot orientation per frame: a followed foot takes it, so its heel and toe both land
  // where the reference's are, whichever of them is planted.
  std::vector<glm::vec3> ankle_path[2], toe_path[2], ref_ankle[2];
  std::vector<glm::vec3> body_shift;  // this clip's body minus the reference's, across up
  if (body >= 0) body_shift.resize(frames);
  std::vector<glm::quat> ref_foot[2];
  glm::vec3 to_right(0.0f);
  for (int side = 0; side < 2; ++side) {
    ankle_path[side].resize(frames);
    toe_path[side].resize(frames);
    if (follow) {
      ref_ankle[side].resize(frames);
      ref_foot[side].resize(frames);
    }
  }
  // The reference, read once before this clip's passes (the floors are needed by the raise):
  // its floors, lowered by the tolerance, and for followed feet its ankles, their turns and its
  // body (kept in body_shift until the paths pass makes the shift of it).
  // Its world positions as the caller keeps them, where rotations are not needed.
  const bool cached_ref =
      !follow && options.reference_positions.size() == static_cast<size_t>(frames) * n;
  if (keep_floor || follow) {
    if (keep_floor) {
      for (int side = 0; side < 2; ++side) floor_ankle[side] = 1e30f;
    }
    for (int f = 0; f < frames; ++f) {
      if (f % ProgressSteps::kCheckEvery == 0 && options.progress.cancelled()) {
        return cancelled_error();
      }
      if (cached_ref) {
        std::copy_n(&options.reference_positions[static_cast<size_t>(f) * n], n, pos.begin());
      } else {
        forward_kinematics(*ref, f, pos, rot);
      }
      if (body >= 0) body_shift[f] = pos[body];
      for (int side = 0; side < 2; ++side) {
        if (follow) {
          ref_ankle[side][f] = pos[legs[side].ankle];
          ref_foot[side][f] = rot[legs[side].ankle];
        }
        if (!keep_floor) continue;
        floor_ankle[side] = std::min(floor_ankle[side], height(pos[legs[side].ankle], up));
        for (size_t i = 0; i < foot_points[side].size(); ++i) {
          floor_point[side][i] =
              std::min(floor_point[side][i], height(pos[foot_points[side][i]], up));
        }
      }
    }
  }
  if (keep_floor) {
    const float tolerance = std::max(0.0f, options.floor_tolerance_m);
    for (int side = 0; side < 2; ++side) {
      floor_ankle[side] -= tolerance;
      for (float& h : floor_point[side]) h -= tolerance;
    }
  }
  if (keep_floor && options.raise_body_to_floor) {
    // Each frame's depth of the higher foot under the floors.
    std::vector<float> raise(frames, 0.0f);
    for (int f = 0; f < frames; ++f) {
      if (f % ProgressSteps::kCheckEvery == 0 && options.progress.cancelled()) {
        return cancelled_error();
      }
      forward_kinematics(clip, f, pos, rot);
      float depth[2];
      for (int side = 0; side < 2; ++side) {
        depth[side] = floor_ankle[side] - height(pos[legs[side].ankle], up);
        for (size_t i = 0; i < foot_points[side].size(); ++i) {
          depth[side] =
              std::max(depth[side], floor_point[side][i] - height(pos[foot_points[side][i]], up));
        }
      }
      raise[f] = std::max(0.0f, std::min(depth[0], depth[1]));
    }
    const std::vector<float> eased = eased_over_ramp(raise, ramp);
    for (int f = 0; f < frames; ++f) clip.root_translations[f] += up * eased[f];
  }
  // The two passes over the frames, half the part each.
  ProgressSteps paths(options.progress.sub(options.progress.units / 2), frames);
  ProgressSteps solve(options.progress.sub(options.progress.units - options.progress.units / 2),
                      frames);
  for (int f = 0; f < frames; ++f) {
    if (!paths.step(f - 1)) return cancelled_error();
    forward_kinematics(clip, f, pos, rot);
    // Until a bent knee shows its axis: the pelvis' left-to-right direction at the first
    // frame, about which a knee bends the shin backwards.
    if (f == 0) to_right = pos[right.hip] - pos[left.hip];
    for (int side = 0; side < 2; ++side) {
      ankle_path[side][f] = pos[legs[side].ankle];
      toe_path[side][f] = pos[toe_of(legs[side])];
    }
    if (body >= 0) {
      const glm::vec3 d = pos[body] - body_shift[f];  // the reference's body until now
      body_shift[f] = d - up * height(d, up);
    }
  }

  if (body >= 0) {
    for (int side = 0; side < 2; ++side) shift_planted(contacts, side, body_shift, ref_ankle[side]);
    std::vector<glm::vec3>().swap(body_shift);
  }
  for (int side = 0; side < 2; ++side) {
    const std::vector<glm::vec3>& followed = follow ? ref_ankle[side] : kHold;
    heel[side] = plan_lock(contacts, 2 * side, frames, ramp, ankle_path[side], followed);
    // A toe run that starts while the heel is held takes its target where the held foot
    // puts the toe, so the two locks agree (a followed reference agrees with itself).
    if (!follow) {
      for (int f = 0; f < frames; ++f) {
        toe_path[side][f] += heel[side].weight[f] * (heel[side].target[f] - ankle_path[side][f]);
      }
    }
    // Following a reference, a planted toe puts the ankle where the reference's is.
    toe[side] = plan_lock(contacts, 2 * side + 1, frames, ramp, toe_path[side], followed);
    // Freed as soon as planned (a long clip's paths are four points a frame each).
    std::vector<glm::vec3>().swap(ankle_path[side]);
    std::vector<glm::vec3>().swap(toe_path[side]);
    std::vector<glm::vec3>().swap(ref_ankle[side]);
  }

  // Where the held feet would be: the ankle moved by the locks, kept above the floor.
  auto ankle_target = [&](int side, int f, glm::vec3 ankle, glm::vec3 toe_pos) {
    const float wh = heel[side].weight[f], wt = toe[side].weight[f];
    const glm::vec3 toe_point = follow ? ankle : toe_pos;  // what the toe lock's target is for
    glm::vec3 shift =
        wh * (heel[side].target[f] - ankle) + (1.0f - wh) * wt * (toe[side].target[f] - toe_point);
    shift += up * std::max(0.0f, floor_ankle[side] - height(ankle + shift, up));
    return ankle + shift;
  };

  if (!paths.finish()) return cancelled_error();
  if (options.lower_hips_to_reach) {
    // Per frame, the most either held leg lacks (weighted by its lock), then eased in and out
    // over the ramp so the body never drops from one frame to the next.
    std::vector<float> drop(frames, 0.0f);
    for (int f = 0; f < frames; ++f) {
      // A pass of its own, checked for cancel like the others (its time is in theirs).
      if (f % ProgressSteps::kCheckEvery == 0 && options.progress.cancelled()) {
        return cancelled_error();
      }
      forward_kinematics(clip, f, pos, rot);
      for (int side = 0; side < 2; ++side) {
        const LegJoints& leg = legs[side];
        const float w = std::max(heel[side].weight[f], toe[side].weight[f]);
        if (w <= 0.0f) continue;
        const float thigh = glm::length(pos[leg.knee] - pos[leg.hip]);
        const float shin = glm::length(pos[leg.ankle] - pos[leg.knee]);
        // As far as the leg reaches with its knee opened no further than the IK may.
        const float widest =
            widest_knee(knee_angle(pos[leg.hip], pos[leg.knee], pos[leg.ankle]), min_bend_rad);
        const float reach = std::min(0.998f * (thigh + shin), hip_to_ankle(thigh, shin, widest));
        const glm::vec3 target = ankle_target(side, f, pos[leg.ankle], pos[toe_of(leg)]);
        drop[f] = std::max(
            drop[f], w * drop_to_reach(pos[leg.hip], target, reach, up, 0.1f * (thigh + shin)));
      }
    }
    const std::vector<float> eased = eased_over_ramp(drop, ramp);
    for (int f = 0; f < frames; ++f) clip.root_translations[f] -= up * eased[f];
  }

  const glm::vec3 default_axis =
      glm::length(to_right) > 1e-6f ? glm::normalize(to_right) : glm::vec3(-1, 0, 0);
  glm::vec3 bend_axis[2] = {default_axis, default_axis};
  for (int f = 0; f < frames; ++f) {
    if (!solve.step(f - 1)) return cancelled_error();
    forward_kinematics(clip, f, pos, rot);
    std::span<glm::quat> local = clip.rotations(f);
    for (int side = 0; side < 2; ++side) {
      const LegJoints& leg = legs[side];
      const float wh = heel[side].weight[f], wt = toe[side].weight[f];
      const glm::vec3 ankle = pos[leg.ankle], toe_pos = pos[toe_of(leg)];
      bool under = height(ankle, up) < floor_ankle[side];
      for (size_t i = 0; i < foot_points[side].size() && !under; ++i) {
        under = height(pos[foot_points[side][i]], up) < floor_point[side][i];
      }
      if (wh <= 0.0f && wt <= 0.0f && !under) continue;
      const glm::vec3 target = ankle_target(side, f, ankle, toe_pos);
      const glm::quat parent_world = rot[clip.skeleton.parents[leg.hip]];
      glm::quat hip_world = rot[leg.hip], knee_world = rot[leg.knee];
      glm::quat ankle_world = rot[leg.ankle];
      const glm::vec3 reached = solve_leg(pos[leg.hip], pos[leg.knee], ankle, target, min_bend_rad,
                                          hip_world, knee_world, bend_axis[side]);
      // Heel and toe both planted: also turn the foot so the toe points at its target.
      const glm::vec3 toe_dir = toe_pos - ankle, toe_want = toe[side].target[f] - reached;
      if (follow && (wh > 0.0f || wt > 0.0f)) {
        const int at = wh >= wt ? heel[side].frame[f] : toe[side].frame[f];
        ankle_world = glm::normalize(glm::slerp(ankle_world, ref_foot[side][at], std::max(wh, wt)));
      } else if (wh > 0.0f && wt > 0.0f && glm::length(toe_dir) > 1e-6f &&
                 glm::length(toe_want) > 1e-6f) {
        const glm::quat turn = glm::rotation(glm::normalize(toe_dir), glm::normalize(toe_want));
        ankle_world =
            glm::normalize(glm::slerp(glm::quat(1, 0, 0, 0), turn, wh * wt) * ankle_world);
      }
      // A toe or toe end under the reference's floor: the foot turns about the ankle to lift
      // the deepest (twice: lifting one may leave another under).
      for (int pass = 0; pass < 2 && keep_floor; ++pass) {
        const glm::quat turned = ankle_world * glm::conjugate(rot[leg.ankle]);
        int deepest = -1;
        float deficit = 1e-6f;
        glm::vec3 from(0.0f);
        for (size_t i = 0; i < foot_points[side].size(); ++i) {
          const glm::vec3 offset = turned * (pos[foot_points[side][i]] - ankle);
          const float d = floor_point[side][i] - height(reached + offset, up);
          if (d > deficit && glm::length(offset) > 1e-6f) {
            deficit = d;
            deepest = static_cast<int>(i);
            from = offset;
          }
        }
        if (deepest < 0) break;
        const float length = glm::length(from);
        const float lift = std::min(floor_point[side][deepest] - height(reached, up), length);
        glm::vec3 flat = from - up * height(from, up);
        if (glm::length(flat) < 1e-6f) flat = glm::cross(up, glm::vec3(1, 0, 0));
        if (glm::length(flat) < 1e-6f) flat = glm::cross(up, glm::vec3(0, 0, 1));
        const glm::vec3 want =
            glm::normalize(flat) * std::sqrt(std::max(0.0f, length * length - lift * lift)) +
            up * lift;
        ankle_world =
            glm::normalize(glm::rotation(glm::normalize(from), glm::normalize(want)) * ankle_world);
      }
      // Joints between hip and knee, or knee and ankle (segmented bones), turn with the joint
      // above them.
      const glm::quat knee_parent =
          hip_world * glm::conjugate(rot[leg.hip]) * rot[clip.skeleton.parents[leg.knee]];
      const glm::quat ankle_parent =
          knee_world * glm::conjugate(rot[leg.knee]) * rot[clip.skeleton.parents[leg.ankle]];
      local[leg.hip] = glm::normalize(glm::conjugate(parent_world) * hip_world);
      local[leg.knee] = glm::normalize(glm::conjugate(knee_parent) * knee_world);
      local[leg.ankle] = glm::normalize(glm::conjugate(ankle_parent) * ankle_world);
    }
  }
  if (!solve.finish()) return cancelled_error();
  return Status::Ok();
}

std::vector<float> limit_to_own_stance(std::span<const float> held, std::span<const float> own,
                                       const StanceLimitOptions& options,
                                       std::span<const float> own_heights) {
  std::vector<float> out(held.begin(), held.end());
  if (own.size() != held.size() || held.size() % kNumContacts != 0) return out;
  const int frames = static_cast<int>(held.size() / kNumContacts);
  const int max_gap = static_cast<int>(std::lround(options.max_gap_seconds * options.fps));
  const int min_run =
      std::max(1, static_cast<int>(std::lround(options.min_run_seconds * options.fps)));
  // Runs of `value` in `v` [from, to) passed to `f`.
  auto runs = [frames](const std::vector<char>& v, char value, auto&& f) {
    for (int k = 0; k < frames;) {
      if (v[k] != value) {
        ++k;
        continue;
      }
      int end = k;
      while (end < frames && v[end] == value) ++end;
      f(k, end);
      k = end;
    }
  };
  const bool fallback = options.fallback_height_m > 0.0f && own_heights.size() == held.size();
  const int fallback_min_run =
      static_cast<int>(std::lround(options.fallback_min_run_seconds * options.fps));
  std::vector<char> down(frames), both(frames);
  for (int c = 0; c < kNumContacts; ++c) {
    for (int k = 0; k < frames; ++k)
      down[k] = own[static_cast<size_t>(k) * kNumContacts + c] > 0.5f;
    runs(down, 0, [&](int from, int to) {  // short gaps between two runs filled
      if (from > 0 && to < frames && to - from <= max_gap) std::fill(&down[from], &down[to], 1);
    });
    runs(down, 1, [&](int from, int to) {
      if (to - from < min_run) std::fill(&down[from], &down[to], 0);
    });
    for (int k = 0; k < frames; ++k) {
      both[k] = down[k] && held[static_cast<size_t>(k) * kNumContacts + c] > 0.5f;
    }
    runs(both, 1, [&](int from, int to) {
      if (to - from < min_run) std::fill(&both[from], &both[to], 0);
    });
    if (fallback) {
      std::vector<char> input_down(frames);
      for (int k = 0; k < frames; ++k)
        input_down[k] = held[static_cast<size_t>(k) * kNumContacts + c] > 0.5f;
      runs(input_down, 1, [&](int from, int to) {
        if (to - from < fallback_min_run || std::find(&both[from], &both[to], 1) != &both[to])
          return;
        auto h = [&](int k) { return own_heights[static_cast<size_t>(k) * kNumContacts + c]; };
        float lowest = h(from);
        for (int k = from + 1; k < to; ++k) lowest = std::min(lowest, h(k));
        // The longest stretch of the run near the lowest point.
        int best_from = from, best_to = from;
        for (int k = from; k < to;) {
          if (h(k) > lowest + options.fallback_height_m) {
            ++k;
            continue;
          }
          int end = k;
          while (end < to && h(end) <= lowest + options.fallback_height_m) ++end;
          if (end - k > best_to - best_from) best_from = k, best_to = end;
          k = end;
        }
        if (best_to - best_from >= min_run) std::fill(&both[best_from], &both[best_to], 1);
      });
    }
    for (int k = 0; k < frames; ++k) out[static_cast<size_t>(k) * kNumContacts + c] = both[k];
  }
  return out;
}

ContactSlide::ContactSlide(const LegJoints& left, const LegJoints& right, double fps, glm::vec3 up)
    : points_{left.ankle, left.toe >= 0 ? left.toe : left.ankle, right.ankle,
              right.toe >= 0 ? right.toe : right.ankle},
      fps_(fps),
      up_(glm::length(up) < 1e-6f ? glm::vec3(0.0f, 1.0f, 0.0f) : glm::normalize(up)) {}

void ContactSlide::add(std::span<const glm::vec3> world_positions,
                       std::span<const float> contacts) {
  for (int c = 0; c < kNumContacts; ++c) {
    const glm::vec3 now = world_positions[points_[c]];
    if (started_ && contacts[c] > 0.5f && previous_contacts_[c] > 0.5f) {
      glm::vec3 d = now - previous_[c];
      d -= up_ * glm::dot(d, up_);
      total_ += glm::length(d) * fps_;
      ++count_;
    }
    previous_[c] = now;
    previous_contacts_[c] = contacts[c];
  }
  started_ = true;
}

float ContactSlide::mean_m_s() const {
  return count_ > 0 ? static_cast<float>(total_ / count_) : 0.0f;
}

float mean_contact_slide_m_s(const Clip& clip, const LegJoints& left, const LegJoints& right,
                             std::span<const float> contacts, glm::vec3 up) {
  const int frames = clip.num_frames();
  if (frames < 2 || contacts.size() != static_cast<size_t>(frames) * kNumContacts) return 0.0f;
  // Forward kinematics a frame at a time.
  std::vector<glm::vec3> pos(clip.num_joints());
  std::vector<glm::quat> rot(clip.num_joints());
  ContactSlide slide(left, right, clip.fps, up);
  for (int f = 0; f < frames; ++f) {
    forward_kinematics(clip, f, pos, rot);
    slide.add(pos, contacts.subspan(static_cast<size_t>(f) * kNumContacts, kNumContacts));
  }
  return slide.mean_m_s();
}

}  // namespace styleerd
