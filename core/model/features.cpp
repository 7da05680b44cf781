#include "core/model/features.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/gtc/constants.hpp>

#include "core/motion/forward_kinematics.h"

namespace styleerd {

namespace {

constexpr glm::vec3 kUp(0, 1, 0);

glm::quat yaw_rotation(float heading_rad) { return glm::angleAxis(heading_rad, kUp); }

float wrap_angle(float a) {
  while (a > glm::pi<float>()) a -= glm::two_pi<float>();
  while (a < -glm::pi<float>()) a += glm::two_pi<float>();
  return a;
}

int find_any(const Skeleton& s, std::initializer_list<const char*> names) {
  for (const char* name : names) {
    if (int j = s.find(name); j >= 0) return j;
  }
  return -1;
}

struct AcrossJoints {
  int left_hip = -1, right_hip = -1, left_shoulder = -1, right_shoulder = -1;
};

AcrossJoints find_across_joints(const Skeleton& s) {
  AcrossJoints a;
  a.left_hip = find_any(s, {"UpperLeg_L"});
  a.right_hip = find_any(s, {"UpperLeg_R"});
  a.left_shoulder = find_any(s, {"UpperArm_L"});
  a.right_shoulder = find_any(s, {"UpperArm_R"});
  return a;
}

void write_quat(float* out, const glm::quat& q) {
  out[0] = q.w;
  out[1] = q.x;
  out[2] = q.y;
  out[3] = q.z;
}

void write_vec3(float* out, const glm::vec3& v) {
  out[0] = v.x;
  out[1] = v.y;
  out[2] = v.z;
}

}  // namespace

FootJoints find_foot_joints(const Skeleton& s) {
  FootJoints feet;
  feet.left_heel = find_any(s, {"Foot_L"});
  feet.left_toe = find_any(s, {"Toes_L"});
  feet.right_heel = find_any(s, {"Foot_R"});
  feet.right_toe = find_any(s, {"Toes_R"});
  return feet;
}

float heading_from_positions(const Skeleton& s, std::span<const glm::vec3> p) {
  const AcrossJoints a = find_across_joints(s);
  glm::vec3 across(0);
  if (a.left_hip >= 0 && a.right_hip >= 0) across += p[a.left_hip] - p[a.right_hip];
  if (a.left_shoulder >= 0 && a.right_shoulder >= 0) {
    across += p[a.left_shoulder] - p[a.right_shoulder];
  }
  glm::vec3 forward = glm::cross(across, kUp);
  forward.y = 0;
  if (glm::length(forward) < 1e-6f) return 0.0f;
  return std::atan2(forward.x, forward.z);
}

std::vector<float> clip_headings(const Clip& model_clip) {
  std::vector<float> headings(static_cast<size_t>(model_clip.num_frames()));
  std::vector<glm::vec3> world(static_cast<size_t>(model_clip.num_joints()));
  std::vector<glm::quat> world_rotations(world.size());
  for (int f = 0; f < model_clip.num_frames(); ++f) {
    forward_kinematics(model_clip, f, world, world_rotations);
    headings[f] = heading_from_positions(model_clip.skeleton, world);
  }
  return headings;
}

Result<ClipFeatures> extract_features(const Clip& clip, const ContactOptions& contact_options) {
  const std::string where = clip.name.empty() ? std::string("clip") : clip.name;
  if (clip.num_frames() < 2) return Error{where + ": needs at least 2 frames for features"};
  const AcrossJoints across = find_across_joints(clip.skeleton);
  if (across.left_hip < 0 || across.right_hip < 0) {
    return Error{where + ": not on the model skeleton (no UpperLeg_L / UpperLeg_R)"};
  }
  const FootJoints feet = find_foot_joints(clip.skeleton);
  if (!feet.valid()) return Error{where + ": not on the model skeleton (feet not found)"};

  ClipFeatures out;
  out.layout.num_joints = clip.num_joints();
  out.fps = clip.fps;
  out.num_frames = clip.num_frames();
  const int n = clip.num_joints();
  const int frames = clip.num_frames();
  const int dim = out.layout.frame_dim();
  out.frames.assign(static_cast<size_t>(frames) * dim, 0.0f);
  out.trajectory.assign(static_cast<size_t>(frames) * FeatureLayout::kTrajectoryDim, 0.0f);

  const std::vector<glm::vec3> world = world_positions_all_frames(clip);
  auto P = [&](int f, int j) { return world[static_cast<size_t>(f) * n + j]; };

  std::vector<float> heading(frames);
  for (int f = 0; f < frames; ++f) {
    heading[f] = heading_from_positions(clip.skeleton,
                                        std::span(world).subspan(static_cast<size_t>(f) * n, n));
  }
  out.start_position = P(0, 0);
  out.start_heading_rad = heading[0];

  const int contact_joints[4] = {feet.left_heel, feet.left_toe, feet.right_heel, feet.right_toe};
  std::array<float, 4> planted_y = contact_options.planted_heights_m;
  for (int c = 0; c < 4; ++c) {
    if (std::isfinite(planted_y[c])) continue;
    planted_y[c] = std::numeric_limits<float>::max();
    for (int f = 0; f < frames; ++f)
      planted_y[c] = std::min(planted_y[c], P(f, contact_joints[c]).y);
  }
  const float fps = static_cast<float>(clip.fps);

  for (int f = 0; f < frames; ++f) {
    const glm::quat inv_heading = glm::conjugate(yaw_rotation(heading[f]));
    // Backward differences keep the features causal (online mode sees no future frame);
    // frame 0 uses the forward difference.
    const int a = f > 0 ? f - 1 : 0;
    const int b = f > 0 ? f : 1;
    float* row = out.frames.data() + static_cast<size_t>(f) * dim;
    const std::span<const glm::quat> local = clip.rotations(f);
    for (int j = 0; j < n; ++j) {
      glm::quat q = j == 0 ? inv_heading * local[0] : local[j];
      q = glm::normalize(q);
      if (f > 0) {
        const float* prev = row - dim + 4 * j;
        const float d = prev[0] * q.w + prev[1] * q.x + prev[2] * q.y + prev[3] * q.z;
        if (d < 0) q = -q;
      } else if (q.w < 0) {
        q = -q;
      }
      write_quat(row + out.layout.rotation_offset() + 4 * j, q);
      write_vec3(row + out.layout.position_offset() + 3 * j, inv_heading * (P(f, j) - P(f, 0)));
      write_vec3(row + out.layout.velocity_offset() + 3 * j,
                 inv_heading * ((P(b, j) - P(a, j)) * fps));
    }
    for (int c = 0; c < FeatureLayout::kNumContacts; ++c) {
      const int j = contact_joints[c];
      const float speed = glm::length(P(b, j) - P(a, j)) * fps;
      const bool planted = P(f, j).y < planted_y[c] + contact_options.max_height_m &&
                           speed < contact_options.max_speed_m_s;
      row[out.layout.contact_offset() + c] = planted ? 1.0f : 0.0f;
    }
    float* traj = out.trajectory.data() + static_cast<size_t>(f) * FeatureLayout::kTrajectoryDim;
    const glm::vec3 root_velocity = inv_heading * ((P(b, 0) - P(a, 0)) * fps);
    traj[0] = root_velocity.x;
    traj[1] = root_velocity.z;
    traj[2] = wrap_angle(heading[b] - heading[a]) * fps;
    traj[3] = P(f, 0).y;
  }
  return out;
}

std::vector<float> frame_contacts(std::span<const float> frames, const FeatureLayout& layout) {
  constexpr int C = FeatureLayout::kNumContacts;
  const size_t dim = static_cast<size_t>(layout.frame_dim());
  const size_t n = frames.size() / dim;
  std::vector<float> out(n * C);
  for (size_t k = 0; k < n; ++k) {
    std::copy_n(&frames[k * dim + layout.contact_offset()], C, &out[k * C]);
  }
  return out;
}

std::vector<float> contact_heights(const ClipFeatures& features, const Skeleton& model_skeleton) {
  constexpr int C = FeatureLayout::kNumContacts;
  const FootJoints feet = find_foot_joints(model_skeleton);
  if (!feet.valid()) return {};
  const int joints[C] = {feet.left_heel, feet.left_toe, feet.right_heel, feet.right_toe};
  const size_t dim = static_cast<size_t>(features.layout.frame_dim());
  const size_t frames = static_cast<size_t>(features.num_frames);
  std::vector<float> out(frames * C);
  for (size_t k = 0; k < frames; ++k) {
    // Positions are relative to the root, whose height the trajectory carries.
    const float* positions = &features.frames[k * dim + features.layout.position_offset()];
    const float root_height = features.trajectory[k * FeatureLayout::kTrajectoryDim + 3];
    for (int c = 0; c < C; ++c) out[k * C + c] = positions[3 * joints[c] + 1] + root_height;
  }
  return out;
}

Clip features_to_clip(const ClipFeatures& features, const Skeleton& model_skeleton) {
  Clip clip;
  clip.skeleton = model_skeleton;
  clip.fps = features.fps;
  clip.resize(features.num_frames);
  const int n = model_skeleton.num_joints();
  const int dim = features.layout.frame_dim();
  const float dt = 1.0f / static_cast<float>(features.fps);
  float heading = features.start_heading_rad;
  glm::vec3 root = features.start_position;
  for (int f = 0; f < features.num_frames; ++f) {
    const float* row = features.frames.data() + static_cast<size_t>(f) * dim;
    const float* traj =
        features.trajectory.data() + static_cast<size_t>(f) * FeatureLayout::kTrajectoryDim;
    if (f > 0) {
      heading += traj[2] * dt;
      root += yaw_rotation(heading) * glm::vec3(traj[0], 0, traj[1]) * dt;
    }
    root.y = traj[3];
    clip.root_translations[f] = root;
    std::span<glm::quat> local = clip.rotations(f);
    for (int j = 0; j < n; ++j) {
      const float* q = row + features.layout.rotation_offset() + 4 * j;
      glm::quat r(q[0], q[1], q[2], q[3]);
      const float len = glm::length(r);
      r = len > 1e-8f ? r / len : glm::quat(1, 0, 0, 0);
      local[j] = j == 0 ? glm::normalize(yaw_rotation(heading) * r) : r;
    }
  }
  return clip;
}

Result<Clip> to_model_skeleton(const Clip& in) {
  const std::string where = in.source.path.empty() ? in.name : in.source.path;
  const Skeleton& s = in.skeleton;
  const bool has_dummy_root = s.num_joints() == 22 && s.names[0] == "joint_Root" &&
                              s.names[1] == "Hips" && s.parents[1] == 0;
  const bool already_model = s.num_joints() == 21 && s.names[0] == "Hips";
  if (!has_dummy_root && !already_model) {
    return Error{where +
                 ": not the bandai2 skeleton (expected joint_Root + Hips and 20 more joints); "
                 "other skeletons need retargeting"};
  }
  for (const char* name : {"UpperLeg_L", "UpperLeg_R", "Foot_L", "Toes_L", "Foot_R", "Toes_R",
                           "UpperArm_L", "UpperArm_R", "Spine", "Head"}) {
    if (s.find(name) < 0) return Error{where + ": bandai2 joint '" + name + "' is missing"};
  }
  if (already_model) {
    Clip out = in;
    return out;
  }
  Clip out;
  out.name = in.name;
  out.fps = in.fps;
  out.source = in.source;
  for (int j = 1; j < s.num_joints(); ++j) {
    out.skeleton.add_joint(s.names[j], j == 1 ? kNoParent : s.parents[j] - 1, s.rest_offsets[j],
                           s.rest_rotations[j], s.rest_scales[j]);
    out.skeleton.end_sites[j - 1] = s.end_sites[j];
  }
  out.skeleton.rest_offsets[0] = glm::vec3(0);
  out.resize(in.num_frames());
  // The 6-channel translations of bandai2's non-root joints equal their offsets; the model
  // uses the rest offsets, so they are dropped. joint_Root is composed into Hips.
  for (int f = 0; f < in.num_frames(); ++f) {
    const glm::quat dummy_rotation = in.rotations(f)[0];
    const glm::vec3 dummy_translation = in.translation(f, 0);
    out.root_translations[f] = dummy_translation + dummy_rotation * in.translation(f, 1);
    std::span<glm::quat> local = out.rotations(f);
    const std::span<const glm::quat> source = in.rotations(f);
    local[0] = glm::normalize(dummy_rotation * source[1]);
    for (int j = 2; j < s.num_joints(); ++j) local[j - 1] = source[j];
  }
  if (!out.source.bvh_rotation_orders.empty()) {
    out.source.bvh_rotation_orders.erase(out.source.bvh_rotation_orders.begin());
  }
  if (!out.source.bvh_channel_counts.empty()) {
    out.source.bvh_channel_counts.erase(out.source.bvh_channel_counts.begin());
  }
  return out;
}

Normalizer Normalizer::fit(std::span<const float> rows, int dim) {
  Normalizer norm;
  norm.mean.assign(dim, 0.0f);
  norm.std.assign(dim, 1.0f);
  const size_t count = dim > 0 ? rows.size() / dim : 0;
  if (count == 0) return norm;
  std::vector<double> sum(dim, 0.0), sum_sq(dim, 0.0);
  for (size_t r = 0; r < count; ++r) {
    for (int d = 0; d < dim; ++d) {
      const double v = rows[r * dim + d];
      sum[d] += v;
      sum_sq[d] += v * v;
    }
  }
  for (int d = 0; d < dim; ++d) {
    const double m = sum[d] / count;
    const double var = std::max(0.0, sum_sq[d] / count - m * m);
    norm.mean[d] = static_cast<float>(m);
    norm.std[d] = std::max(kMinStd, static_cast<float>(std::sqrt(var)));
  }
  return norm;
}

std::vector<glm::vec3> hinge_axes(const Normalizer& normalizer, int num_joints) {
  const FeatureLayout layout{num_joints};
  if (num_joints <= 0 || normalizer.dim() != layout.frame_dim() ||
      static_cast<int>(normalizer.std.size()) != layout.frame_dim()) {
    return {};
  }
  std::vector<glm::vec3> axes(static_cast<size_t>(num_joints), glm::vec3(0.0f));
  for (int j = 1; j < num_joints; ++j) {
    const float* sd = normalizer.std.data() + layout.rotation_offset() + 4 * j + 1;  // x, y, z
    const int k = static_cast<int>(std::max_element(sd, sd + 3) - sd);
    const float others = std::max(sd[(k + 1) % 3], sd[(k + 2) % 3]);
    if (sd[k] >= 10.0f * others) axes[j][k] = 1.0f;
  }
  return axes;
}

std::vector<glm::quat> canonical_pose(const std::vector<float>& mean, int num_joints) {
  std::vector<glm::quat> pose(static_cast<size_t>(num_joints), glm::quat(1, 0, 0, 0));
  for (int j = 0; j < num_joints && 4 * j + 3 < static_cast<int>(mean.size()); ++j) {
    const glm::quat q(mean[4 * j], mean[4 * j + 1], mean[4 * j + 2], mean[4 * j + 3]);
    if (glm::length(q) > 1e-3f) pose[j] = glm::normalize(q);
  }
  return pose;
}

FeatureDistance feature_distance(std::span<const float> frames, const FeatureLayout& layout,
                                 const Normalizer& normalizer) {
  FeatureDistance out;
  const int dim = layout.frame_dim();
  if (dim <= 0 || normalizer.dim() != dim || static_cast<int>(normalizer.std.size()) != dim ||
      frames.size() < static_cast<size_t>(dim)) {
    return out;
  }
  const size_t count = frames.size() / static_cast<size_t>(dim);
  std::vector<double> z(static_cast<size_t>(dim), 0.0);
  for (size_t k = 0; k < count; ++k) {
    const float* row = frames.data() + k * static_cast<size_t>(dim);
    for (int d = 0; d < dim; ++d) {
      z[d] += std::abs((row[d] - normalizer.mean[d]) / normalizer.std[d]);
    }
  }
  auto mean_of = [&](int first, int n) {
    double total = 0.0;
    for (int d = first; d < first + n; ++d) total += z[d];
    return total / (static_cast<double>(n) * static_cast<double>(count));
  };
  const int joints = layout.num_joints;
  out.rotations = mean_of(layout.rotation_offset(), 4 * joints);
  out.positions = mean_of(layout.position_offset(), 3 * joints);
  out.velocities = mean_of(layout.velocity_offset(), 3 * joints);
  for (int j = 0; j < joints; ++j) {
    const double joint = mean_of(layout.rotation_offset() + 4 * j, 4);
    if (joint > out.worst_joint_rotation) {
      out.worst_joint_rotation = joint;
      out.worst_joint = j;
    }
  }
  return out;
}

bool on_model_joints(const Skeleton& skeleton, const Skeleton& model) {
  for (const std::string& name : model.names) {
    if (skeleton.find(name) < 0) return false;
  }
  return true;
}

void Normalizer::normalize(std::span<float> row) const {
  for (int d = 0; d < dim(); ++d) row[d] = (row[d] - mean[d]) / std[d];
}

void Normalizer::denormalize(std::span<float> row) const {
  for (int d = 0; d < dim(); ++d) row[d] = row[d] * std[d] + mean[d];
}

}  // namespace styleerd
