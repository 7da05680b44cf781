// Per-frame features of the Style-ERD model (paper section 3.1, DESIGN.md "The model").
//
// The model works on the 21-joint skeleton of the training data (bandai2 without its
// always-zero `joint_Root`; `Hips` is the root). Every clip the model sees is first put on
// that skeleton (bandai2 clips by to_model_skeleton, other skeletons by retargeting).
//
// Frame vector x_t (frame_dim = 10 J + 4 floats, J = num_joints), in this order:
//   rotations  [0, 4J)      local joint rotations as unit quaternions (w, x, y, z); the root's
//                           relative to the heading frame (yaw removed); sign continuous
//   positions  [4J, 7J)     joint positions minus the root position, in the root's heading
//                           frame (x right, y up, z forward), metres
//   velocities [7J, 10J)    joint world velocities in the heading frame, metres per second
//   contacts   [10J, +4)    foot contacts 0/1: left heel, left toe, right heel, right toe
//                           (from height above the clip's floor and speed)
// Root trajectory (trajectory_dim = 4 floats per frame), carried from input to output:
//   planar root velocity in the heading frame (x, z, m/s), turning rate (rad/s, + = left,
//   about +Y), root height (m).
// Nothing here is normalized; Normalizer does that with statistics from the training data.
#pragma once

#include <array>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "core/motion/clip.h"
#include "core/motion/result.h"

namespace styleerd {

struct FeatureLayout {
  int num_joints = 21;
  int rotation_offset() const { return 0; }
  int position_offset() const { return 4 * num_joints; }
  int velocity_offset() const { return 7 * num_joints; }
  int contact_offset() const { return 10 * num_joints; }
  int frame_dim() const { return 10 * num_joints + 4; }
  static constexpr int kTrajectoryDim = 4;
  static constexpr int kNumContacts = 4;
};

// Which model-skeleton joints are the feet (for contacts and foot lock).
struct FootJoints {
  int left_heel = -1, left_toe = -1, right_heel = -1, right_toe = -1;
  bool valid() const {
    return left_heel >= 0 && left_toe >= 0 && right_heel >= 0 && right_toe >= 0;
  }
};

// Finds Foot_L/Toes_L/Foot_R/Toes_R (bandai2 names) in a model skeleton.
FootJoints find_foot_joints(const Skeleton& model_skeleton);

struct ClipFeatures {
  FeatureLayout layout;
  double fps = 30.0;
  int num_frames = 0;
  std::vector<float> frames;      // num_frames * frame_dim
  std::vector<float> trajectory;  // num_frames * kTrajectoryDim
  // World placement of frame 0: root position (metres) and heading (radians about +Y, 0 when
  // the root faces +Z), so features_to_clip can put the result back where the input was.
  glm::vec3 start_position{0};
  float start_heading_rad = 0.0f;

  std::span<const float> frame(int k) const {
    return {frames.data() + static_cast<size_t>(k) * layout.frame_dim(),
            static_cast<size_t>(layout.frame_dim())};
  }
  std::span<float> frame(int k) {
    return {frames.data() + static_cast<size_t>(k) * layout.frame_dim(),
            static_cast<size_t>(layout.frame_dim())};
  }
};

// Thresholds for contact detection.
struct ContactOptions {
  float max_height_m = 0.06f;   // above the clip's lowest foot height
  float max_speed_m_s = 0.45f;  // horizontal+vertical speed
  // Per contact joint (left heel, left toe, right heel, right toe): its height when planted,
  // metres. NaN: the joint's lowest height over the whole clip. A stream (online mode) gives
  // them explicitly, so streaming and whole-clip features agree.
  std::array<float, 4> planted_heights_m = {kNaN, kNaN, kNaN, kNaN};
  static constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
};

// Features of a clip already on the model skeleton (rest offsets of the model). Fails with a
// message when the clip has fewer than 2 frames or does not match the layout.
Result<ClipFeatures> extract_features(const Clip& model_clip, const ContactOptions& contacts = {});

// The contacts of raw frame vectors (`frames`, whole frames of `layout`): kNumContacts per
// frame, in the frames' order.
std::vector<float> frame_contacts(std::span<const float> frames, const FeatureLayout& layout);

// The heights of the contact points (kNumContacts per frame, in the contacts' order, metres
// above the model skeleton's origin) of `features`, extracted from a clip on
// `model_skeleton`; empty when its feet are not found.
std::vector<float> contact_heights(const ClipFeatures& features, const Skeleton& model_skeleton);

// The inverse: rotations from the frame vectors (normalized again), root path integrated from
// the trajectory starting at start_position / start_heading_rad. Positions and velocities in
// the frames are not used (the skeleton's offsets define the bones).
Clip features_to_clip(const ClipFeatures& features, const Skeleton& model_skeleton);

// Puts a bandai2 clip (22 joints, joint_Root first) on the model skeleton: drops joint_Root,
// Hips becomes the root (its translation the root translation). Clips already without
// joint_Root pass through. Fails when the skeleton is not the bandai2 one.
Result<Clip> to_model_skeleton(const Clip& bandai_clip);

// Heading of a posed model skeleton: the yaw (radians about +Y, 0 facing +Z, positive
// turning left) of the forward direction cross(left - right, up), where left - right is the
// sum of the hip (UpperLeg) and shoulder (UpperArm) across vectors. The rest pose of a
// skeleton need not face +Z (bandai2 lies along X at rest), so heading comes from geometry,
// not from the root rotation.
float heading_from_positions(const Skeleton& model_skeleton,
                             std::span<const glm::vec3> world_positions);
// heading_from_positions of every frame of a clip on the model skeleton.
std::vector<float> clip_headings(const Clip& model_clip);

// Per-dimension mean and standard deviation of training features.
struct Normalizer {
  std::vector<float> mean;
  std::vector<float> std;  // never below kMinStd

  static constexpr float kMinStd = 1e-3f;
  int dim() const { return static_cast<int>(mean.size()); }
  // Statistics of frames (rows of `dim` floats).
  static Normalizer fit(std::span<const float> rows, int dim);
  void normalize(std::span<float> row) const;
  void denormalize(std::span<float> row) const;
};

// The hinge joints of the training data (Retargeter::set_hinge_axes): per joint, the local axis
// whose rotation feature's standard deviation is at least 10 times each of the other two's
// (bandai2's knees and toes turn about one axis only), else zero; the root is never a hinge.
// One entry per joint; empty when the statistics are not of `num_joints` joints' frames.
std::vector<glm::vec3> hinge_axes(const Normalizer& normalizer, int num_joints);
// The data's mean pose from a model file's normalization statistics (`feature_mean`, a frame's
// worth): per joint the mean of its rotation features, normalized (identity where they average
// to nothing). The pose the training data stands in: the rest pose a foreign rig's is matched
// to (StylizeOptions::canonical_rest).
std::vector<glm::quat> canonical_pose(const std::vector<float>& feature_mean, int num_joints);
// How far frame vectors (raw, `layout`) are from the training data whose statistics
// `normalizer` holds: the mean |z| of each group over every frame, and the joint whose rotation
// is farthest. A bandai2 take is about 0.6 for rotations and positions; a rig mapped against
// the data's conventions was 10 and more (docs/RESULTS.md "Foreign rigs in the data's
// conventions"). All zero (worst_joint -1) for no frames or statistics of another layout.
struct FeatureDistance {
  double rotations = 0.0, positions = 0.0, velocities = 0.0;
  int worst_joint = -1;
  double worst_joint_rotation = 0.0;
};
FeatureDistance feature_distance(std::span<const float> frames, const FeatureLayout& layout,
                                 const Normalizer& normalizer);
// Rotations farther than this from the training data, on the mean, are a mapping to check (the
// CLI warns, the editor says so): a bandai2 take is about 0.6, other tools' walks 1.1-2.0, a rig
// mapped against the data's conventions was 7-17, one with its legs' sides swapped 4.2.
inline constexpr double kFarFromTrainingData = 3.0;
// Whether a skeleton has every joint of the model skeleton by name (a bandai2 take): such an
// input is on the model's own joints and its retarget changes nothing.
bool on_model_joints(const Skeleton& skeleton, const Skeleton& model);

}  // namespace styleerd
