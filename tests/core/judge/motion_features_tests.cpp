#include "core/judge/motion_features.h"

#include <algorithm>
#include <cmath>
#include <set>

#include <catch2/catch.hpp>
#include <glm/gtc/constants.hpp>

#include "core/judge/perturbation.h"
#include "tests/core/model/model_skeleton_fixture.h"

using namespace styleerd;

namespace {

int feature(const std::string& name) {
  const std::vector<std::string>& names = motion_feature_names();
  const auto it = std::find(names.begin(), names.end(), name);
  REQUIRE(it != names.end());
  return static_cast<int>(it - names.begin());
}

std::vector<float> window_of(const Clip& clip, int start = 0, int length = -1) {
  Result<ClipFeatures> f = extract_features(clip);
  REQUIRE(f);
  Result<MotionJoints> joints = MotionJoints::find(clip.skeleton.names);
  REQUIRE(joints);
  std::vector<float> out(static_cast<size_t>(motion_feature_dim()));
  REQUIRE(motion_window_features(*f, *joints, start, length < 0 ? f->num_frames : length, out));
  return out;
}

// The fixture standing still: legs straight down, arms straight out sideways.
Clip standing(int frames) {
  Clip clip = test::walking_fixture(frames, 0.0f);
  for (int f = 0; f < frames; ++f) {
    clip.root_translations[f] = {0, 0.93f, 0};
    for (glm::quat& q : clip.rotations(f)) q = glm::quat(1, 0, 0, 0);
  }
  return clip;
}

}  // namespace

TEST_CASE("Motion features: names, joints and windows they refuse", "[motion_features]") {
  const std::vector<std::string>& names = motion_feature_names();
  CHECK(static_cast<int>(names.size()) == motion_feature_dim());
  CHECK(std::set<std::string>(names.begin(), names.end()).size() == names.size());

  std::vector<std::string> joint_names = test::model_skeleton_fixture().names;
  REQUIRE(MotionJoints::find(joint_names));
  joint_names.erase(std::find(joint_names.begin(), joint_names.end(), "Hand_R"));
  Result<MotionJoints> missing = MotionJoints::find(joint_names);
  REQUIRE_FALSE(missing);
  CHECK(missing.error() == "the skeleton has no joint 'Hand_R'");

  const Clip clip = test::walking_fixture(40);
  Result<ClipFeatures> f = extract_features(clip);
  REQUIRE(f);
  const MotionJoints joints = *MotionJoints::find(clip.skeleton.names);
  std::vector<float> out(static_cast<size_t>(motion_feature_dim()));
  CHECK(motion_window_features(*f, joints, 0, 40, out));
  CHECK_THAT(motion_window_features(*f, joints, 1, 40, out).error(),
             Catch::Contains("window [1, 41) outside the clip's 40 frames"));
  CHECK_THAT(motion_window_features(*f, joints, -1, 20, out).error(),
             Catch::Contains("outside the clip"));
  CHECK_THAT(motion_window_features(*f, joints, 0, kMinMotionWindowFrames - 1, out).error(),
             Catch::Contains("at least 10 needed"));
  std::vector<float> small(3);
  CHECK_THAT(motion_window_features(*f, joints, 0, 20, small).error(),
             Catch::Contains("output of 3 floats"));
  MotionJoints other = joints;
  other.num_joints = 22;
  CHECK_THAT(motion_window_features(*f, other, 0, 20, out).error(),
             Catch::Contains("the clip has 21 joints, the judges 22"));
}

TEST_CASE("Motion window starts cover the clip to its end", "[motion_features]") {
  CHECK(motion_window_starts(9, 60, 15).empty());
  CHECK(motion_window_starts(40, 60, 15) == std::vector<int>{0});
  CHECK(motion_window_length(40, 60) == 40);
  CHECK(motion_window_starts(60, 60, 15) == std::vector<int>{0});
  CHECK(motion_window_starts(100, 60, 15) == std::vector<int>{0, 15, 30, 40});
  CHECK(motion_window_starts(90, 60, 15) == std::vector<int>{0, 15, 30});
  CHECK(motion_window_starts(100, 60, 0).empty());
}

TEST_CASE("Motion features of a standing pose: straight joints, no speed", "[motion_features]") {
  const std::vector<float> x = window_of(standing(30));
  for (const char* name :
       {"angle_knee_bend_l_mean", "angle_elbow_bend_r_mean", "angle_spine_pitch_mean",
        "angle_spine_roll_mean", "angle_thigh_swing_l_mean", "speed_root_speed_mean",
        "speed_turn_rate", "speed_hand_speed_l_mean", "pos_head_x_std"}) {
    INFO(name);
    CHECK(x[feature(name)] == Approx(0.0).margin(1e-4));
  }
  // Arms straight out sideways: raised a right angle from hanging down.
  CHECK(x[feature("angle_arm_raise_l_mean")] == Approx(glm::half_pi<float>()).margin(1e-4));
  // The head 0.5 m above the hips (the fixture's offsets), the left hand to +x.
  CHECK(x[feature("pos_head_y_mean")] == Approx(0.5).margin(1e-4));
  CHECK(x[feature("pos_hand_l_x_mean")] * x[feature("pos_hand_r_x_mean")] < 0.0f);
  // Nothing oscillates: every band at the amplitude floor, log(0.01).
  CHECK(x[feature("rhythm_steps_0.25-1.25hz")] == Approx(std::log(0.01)).margin(1e-3));
  CHECK(x[feature("rhythm_step_frequency")] == Approx(0.0).margin(1e-3));
  // Both feet planted all the time.
  CHECK(x[feature("contact_both_feet")] == Approx(1.0));
  CHECK(x[feature("contact_no_foot")] == Approx(0.0));
}

TEST_CASE("Motion features of a walk: speed, turning and step frequency", "[motion_features]") {
  // The fixture walks 1.2 m/s, turns 0.5 rad/s and swings its legs at 6 rad/s (0.95 Hz).
  const std::vector<float> x = window_of(test::walking_fixture(90, 0.5f));
  CHECK(x[feature("speed_root_speed_mean")] == Approx(1.2).epsilon(0.05));
  CHECK(x[feature("speed_forward_velocity")] == Approx(1.2).epsilon(0.05));
  CHECK(x[feature("speed_turn_rate")] == Approx(0.5).epsilon(0.1));
  CHECK(x[feature("rhythm_step_frequency")] == Approx(6.0 / glm::two_pi<double>()).epsilon(0.2));
  CHECK(x[feature("rhythm_steps_0.25-1.25hz")] > x[feature("rhythm_steps_1.25-2.25hz")] + 1.0f);
  CHECK(x[feature("angle_thigh_swing_l_std")] > 0.2f);
  // Turning the other way flips the sign of the turning rate, not its size.
  const std::vector<float> right = window_of(test::walking_fixture(90, -0.5f));
  CHECK(right[feature("speed_turn_rate")] == Approx(-x[feature("speed_turn_rate")]).epsilon(0.1));
  CHECK(right[feature("speed_turn_rate_abs")] ==
        Approx(x[feature("speed_turn_rate_abs")]).epsilon(0.1));
}

TEST_CASE("Motion features see a waving hand's frequency", "[motion_features]") {
  Clip clip = standing(60);
  const int shoulder = clip.skeleton.find("UpperArm_L");
  for (int f = 0; f < 60; ++f) {
    // The left arm swings up and down at 2 Hz, 0.6 rad.
    const float t = f / 30.0f;
    clip.rotations(f)[shoulder] =
        glm::angleAxis(0.6f * std::sin(glm::two_pi<float>() * 2.0f * t), glm::vec3(0, 0, 1));
  }
  const std::vector<float> x = window_of(clip);
  CHECK(x[feature("rhythm_hand_l_y_1.25-2.25hz")] >
        x[feature("rhythm_hand_l_y_0.25-1.25hz")] + 1.0f);
  CHECK(x[feature("rhythm_hand_r_y_1.25-2.25hz")] == Approx(std::log(0.01)).margin(1e-3));
  CHECK(x[feature("speed_hand_speed_l_mean")] > 1.0f);
  CHECK(x[feature("speed_hand_speed_r_mean")] == Approx(0.0).margin(1e-3));
}

TEST_CASE("Motion features barely move under 2 degrees of noise and a 5-frame blur",
          "[motion_features]") {
  const Clip clip = test::walking_fixture(90, 0.5f);
  const std::vector<float> clean = window_of(clip);
  const std::vector<float> perturbed = window_of(blur_clip(add_rotation_noise(clip, 2.0f, 3), 5));
  // Angles within 2 degrees, speeds within 10 cm/s, step frequency within 0.1 Hz.
  for (size_t d = 0; d < clean.size(); ++d) {
    const std::string& name = motion_feature_names()[d];
    INFO(name << ": " << clean[d] << " -> " << perturbed[d]);
    if (name.rfind("angle_", 0) == 0 && name.find("_std") == std::string::npos) {
      CHECK(std::abs(clean[d] - perturbed[d]) < glm::radians(2.0f));
    }
    if (name == "speed_root_speed_mean" || name == "speed_forward_velocity") {
      CHECK(std::abs(clean[d] - perturbed[d]) < 0.1f);
    }
    if (name == "rhythm_step_frequency") CHECK(std::abs(clean[d] - perturbed[d]) < 0.1f);
  }
}

TEST_CASE("Peak turn: the most the root turns within a window", "[motion_features]") {
  // 0.5 rad/s for 90 frames: a 60-frame window (2 s) turns 1 rad.
  Result<ClipFeatures> turning = extract_features(test::walking_fixture(90, 0.5f));
  REQUIRE(turning);
  CHECK(peak_turn_degrees(*turning, 60) == Approx(glm::degrees(1.0)).epsilon(0.03));
  // The whole clip (30 frames, 1 s) when shorter than the window; a right turn counts the same.
  Result<ClipFeatures> right = extract_features(test::walking_fixture(30, -0.5f));
  REQUIRE(right);
  CHECK(peak_turn_degrees(*right, 60) == Approx(glm::degrees(0.5)).epsilon(0.05));
  Result<ClipFeatures> straight = extract_features(standing(30));
  REQUIRE(straight);
  CHECK(peak_turn_degrees(*straight, 60) == Approx(0.0).margin(1e-3));
}

TEST_CASE("Held posture features: the trunk's and legs' held pose, not the action",
          "[motion_features]") {
  for (const char* held :
       {"pos_head_z_mean", "pos_knee_l_y_mean", "pos_hand_r_x_mean", "angle_spine_roll_mean",
        "angle_spine_pitch_p90", "angle_knee_bend_r_p10", "angle_thigh_swing_l_mean"}) {
    INFO(held);
    CHECK(is_held_posture_feature(feature(held)));
  }
  for (const char* action :
       {"pos_hand_l_y_mean", "pos_hand_l_z_std", "angle_spine_roll_std", "angle_knee_bend_l_p90",
        "speed_turn_rate", "rhythm_step_frequency", "contact_no_foot", "angle_arm_raise_l_mean"}) {
    INFO(action);
    CHECK_FALSE(is_held_posture_feature(feature(action)));
  }
  CHECK_FALSE(is_held_posture_feature(-1));
  CHECK_FALSE(is_held_posture_feature(motion_feature_dim()));
}
