// Hand-made motion features of a window of frames (issue 14 item 2), the inputs of the motion
// judges: what an animator looks at, not what a network happens to find. Torch-free.
//
// Computed from ClipFeatures (core/model/features.h) on the model skeleton: root-relative joint
// positions in the heading frame (x right, y up, z forward), joint velocities, contacts and
// the root trajectory. Nothing that carries the capture session is used (no root height, no
// world position, no skeleton offsets beyond what positions show). Per window:
//   posture .... mean and standard deviation of the positions of head, chest, elbows, hands,
//                knees and feet (10 joints x 3 axes x 2)
//   angles ..... knee and elbow bends, spine lean forward and sideways, neck lean, upper-arm
//                elevation, thigh swing (11 angles, radians): mean, std, 10th and 90th
//                percentiles
//   speeds ..... root speed (mean, std), forward and sideways velocity, turning rate (signed
//                and absolute), vertical bounce, hand speeds relative to the root (mean and
//                90th percentile), foot and head speeds relative to the root
//   rhythm ..... log amplitudes in four frequency bands (0.25-1.25, 1.25-2.25, 2.25-3.75,
//                3.75-7.5 Hz) of the feet's fore-aft distance (steps), of each hand's
//                sideways and vertical position (waving) and of the root's bounce; the
//                steps' spectral centroid (step frequency, Hz)
//   contacts ... share of frames with both feet, with no foot and the mean number of the four
//                contact points on the ground
// Percentiles, band amplitudes and standard deviations rather than extremes and zero-crossing
// counts: 2 degrees of rotation noise or a 5-frame blur barely move them (DESIGN.md).
#pragma once

#include <span>
#include <string>
#include <vector>

#include "core/model/features.h"
#include "core/motion/result.h"

namespace styleerd {

// The model-skeleton joints the features read.
struct MotionJoints {
  int hips = -1, chest = -1, head = -1;
  int upper_arm[2] = {-1, -1}, lower_arm[2] = {-1, -1}, hand[2] = {-1, -1};  // [0] left
  int upper_leg[2] = {-1, -1}, lower_leg[2] = {-1, -1}, foot[2] = {-1, -1};
  int num_joints = 0;

  // From the model skeleton's joint names (bandai2: Hips, Chest, Head, UpperArm_L, ...).
  // Fails naming the first joint that is missing.
  static Result<MotionJoints> find(const std::vector<std::string>& joint_names);
};

// The number of features per window and a name for each (for files and messages).
int motion_feature_dim();
const std::vector<std::string>& motion_feature_names();

// Is feature d one of how the trunk and legs are held (mean positions of head, chest, knees
// and feet, any joint's mean sideways position, the mean and percentiles of spine and neck
// lean, knee bend and thigh swing means)? A retarget from another rig shifts exactly these (its
// rest pose and proportions) while the action stays the same, so the content judge does not
// read them; the style judge does (a held posture is style).
bool is_held_posture_feature(int d);

// The shortest window the features are defined on.
inline constexpr int kMinMotionWindowFrames = 10;

// Features of frames [start, start + length) into `out` (motion_feature_dim() floats). Fails
// when the window is outside the clip, shorter than kMinMotionWindowFrames, or the features'
// layout does not have the joints' count.
Status motion_window_features(const ClipFeatures& features, const MotionJoints& joints, int start,
                              int length, std::span<float> out);

// The largest heading change (degrees, absolute) of the root over any window of `length`
// frames (the whole clip when shorter): how much the clip turns at once.
double peak_turn_degrees(const ClipFeatures& features, int length);

// Start frames of windows of `length` frames, `stride` apart, covering a clip of num_frames:
// the last window ends at the clip's end. A clip shorter than `length` (but at least
// kMinMotionWindowFrames) gives one window of the whole clip: see motion_window_length.
std::vector<int> motion_window_starts(int num_frames, int length, int stride);
inline int motion_window_length(int num_frames, int length) {
  return num_frames < length ? num_frames : length;
}

}  // namespace styleerd
