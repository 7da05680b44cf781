#include "core/judge/motion_features.h"

#include <algorithm>
#include <cmath>

#include <glm/gtc/constants.hpp>

namespace styleerd {

namespace {

constexpr int kNumPostureJoints = 10;
constexpr int kNumAngles = 11;
constexpr int kNumSpeeds = 14;
constexpr int kNumRhythmSignals = 6;
constexpr int kNumBands = 4;
constexpr int kNumContactFeatures = 3;
constexpr int kDim = kNumPostureJoints * 6 + kNumAngles * 4 + kNumSpeeds +
                     kNumRhythmSignals * kNumBands + 1 + kNumContactFeatures;

// Band edges in Hz; a band's amplitude is read as log(amplitude + kAmplitudeFloorM), so that
// sub-centimetre jitter is one flat floor rather than a large negative log.
constexpr double kBandEdgesHz[kNumBands + 1] = {0.25, 1.25, 2.25, 3.75, 7.5};
constexpr double kAmplitudeFloorM = 0.01;

double mean_of(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}

double std_of(const std::vector<double>& v) {
  const double m = mean_of(v);
  double s = 0.0;
  for (double x : v) s += (x - m) * (x - m);
  return v.empty() ? 0.0 : std::sqrt(s / static_cast<double>(v.size()));
}

// Linear-interpolated percentile, q in [0, 1].
double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double at = q * static_cast<double>(v.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(at));
  const size_t hi = std::min(v.size() - 1, lo + 1);
  const double t = at - static_cast<double>(lo);
  return v[lo] * (1.0 - t) + v[hi] * t;
}

// Angle at b between the bones b->a and b->c, as a bend: 0 straight, pi folded.
double bend(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
  const glm::vec3 u = a - b, w = c - b;
  const float lu = glm::length(u), lw = glm::length(w);
  if (lu < 1e-6f || lw < 1e-6f) return 0.0;
  const float cosine = std::clamp(glm::dot(u, w) / (lu * lw), -1.0f, 1.0f);
  return glm::pi<double>() - std::acos(static_cast<double>(cosine));
}

// Amplitudes of a signal in the frequency bands: linear trend removed, Hann window, DFT
// (Oppenheim & Schafer, ch. 10: a tapered window keeps a band's leakage local). The amplitude
// of a band is the root of its bins' power, scaled so a sine of amplitude A in one bin gives A.
void band_amplitudes(const std::vector<double>& x, double fps, double* bands, double* centroid_hz) {
  const int n = static_cast<int>(x.size());
  double mt = 0.0, mx = 0.0;
  for (int i = 0; i < n; ++i) {
    mt += i;
    mx += x[i];
  }
  mt /= n;
  mx /= n;
  double stx = 0.0, stt = 0.0;
  for (int i = 0; i < n; ++i) {
    stx += (i - mt) * (x[i] - mx);
    stt += (i - mt) * (i - mt);
  }
  const double slope = stt > 0.0 ? stx / stt : 0.0;
  std::vector<double> y(static_cast<size_t>(n));
  double window_sum = 0.0;
  for (int i = 0; i < n; ++i) {
    const double hann = 0.5 - 0.5 * std::cos(glm::two_pi<double>() * (i + 0.5) / n);
    y[i] = (x[i] - mx - slope * (i - mt)) * hann;
    window_sum += hann;
  }
  double power[kNumBands] = {0, 0, 0, 0};
  double weighted = 0.0, total = 0.0;
  for (int k = 1; 2 * k <= n; ++k) {
    const double hz = k * fps / n;
    double re = 0.0, im = 0.0;
    for (int i = 0; i < n; ++i) {
      const double phase = glm::two_pi<double>() * k * i / n;
      re += y[i] * std::cos(phase);
      im -= y[i] * std::sin(phase);
    }
    const double amplitude = 2.0 * std::sqrt(re * re + im * im) / window_sum;
    for (int b = 0; b < kNumBands; ++b) {
      if (hz >= kBandEdgesHz[b] && hz < kBandEdgesHz[b + 1]) power[b] += amplitude * amplitude;
    }
    if (hz >= kBandEdgesHz[0] && hz < kBandEdgesHz[3]) {
      weighted += hz * amplitude * amplitude;
      total += amplitude * amplitude;
    }
  }
  for (int b = 0; b < kNumBands; ++b) bands[b] = std::log(std::sqrt(power[b]) + kAmplitudeFloorM);
  // The centroid leans to 0 when the steps are too small to have a frequency.
  const double rms = std::sqrt(total);
  *centroid_hz = total > 0.0 ? (weighted / total) * rms / (rms + kAmplitudeFloorM) : 0.0;
}

std::vector<std::string> make_names() {
  std::vector<std::string> names;
  const char* posture[kNumPostureJoints] = {"head",    "chest",  "hand_l", "hand_r", "elbow_l",
                                            "elbow_r", "knee_l", "knee_r", "foot_l", "foot_r"};
  for (const char* j : posture)
    for (const char* stat : {"mean", "std"})
      for (const char* axis : {"x", "y", "z"})
        names.push_back(std::string("pos_") + j + "_" + axis + "_" + stat);
  const char* angles[kNumAngles] = {"knee_bend_l", "knee_bend_r",   "elbow_bend_l", "elbow_bend_r",
                                    "spine_pitch", "spine_roll",    "neck_pitch",   "arm_raise_l",
                                    "arm_raise_r", "thigh_swing_l", "thigh_swing_r"};
  for (const char* a : angles)
    for (const char* stat : {"mean", "std", "p10", "p90"})
      names.push_back(std::string("angle_") + a + "_" + stat);
  for (const char* s :
       {"root_speed_mean", "root_speed_std", "forward_velocity", "sideways_velocity", "turn_rate",
        "turn_rate_abs", "bounce_velocity_std", "hand_speed_l_mean", "hand_speed_l_p90",
        "hand_speed_r_mean", "hand_speed_r_p90", "foot_speed_l_mean", "foot_speed_r_mean",
        "head_speed_mean"})
    names.push_back(std::string("speed_") + s);
  for (const char* s : {"steps", "hand_l_x", "hand_l_y", "hand_r_x", "hand_r_y", "bounce"})
    for (const char* band : {"0.25-1.25hz", "1.25-2.25hz", "2.25-3.75hz", "3.75-7.5hz"})
      names.push_back(std::string("rhythm_") + s + "_" + band);
  names.push_back("rhythm_step_frequency");
  for (const char* c : {"both_feet", "no_foot", "contact_points"})
    names.push_back(std::string("contact_") + c);
  return names;
}

}  // namespace

Result<MotionJoints> MotionJoints::find(const std::vector<std::string>& names) {
  MotionJoints j;
  j.num_joints = static_cast<int>(names.size());
  std::string missing;
  auto at = [&](const char* name) {
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) {
      if (missing.empty()) missing = name;
      return -1;
    }
    return static_cast<int>(it - names.begin());
  };
  j.hips = at("Hips");
  j.chest = at("Chest");
  j.head = at("Head");
  const char* sides[2] = {"_L", "_R"};
  for (int s = 0; s < 2; ++s) {
    j.upper_arm[s] = at((std::string("UpperArm") + sides[s]).c_str());
    j.lower_arm[s] = at((std::string("LowerArm") + sides[s]).c_str());
    j.hand[s] = at((std::string("Hand") + sides[s]).c_str());
    j.upper_leg[s] = at((std::string("UpperLeg") + sides[s]).c_str());
    j.lower_leg[s] = at((std::string("LowerLeg") + sides[s]).c_str());
    j.foot[s] = at((std::string("Foot") + sides[s]).c_str());
  }
  if (!missing.empty()) return Error{"the skeleton has no joint '" + missing + "'"};
  return j;
}

int motion_feature_dim() { return kDim; }

bool is_held_posture_feature(int d) {
  if (d < 0 || d >= kDim) return false;
  const std::string& n = motion_feature_names()[static_cast<size_t>(d)];
  auto starts = [&](const char* p) { return n.rfind(p, 0) == 0; };
  auto ends = [&](const char* s) {
    const size_t l = std::char_traits<char>::length(s);
    return n.size() >= l && n.compare(n.size() - l, l, s) == 0;
  };
  if (starts("pos_") && ends("_mean")) {
    return starts("pos_head_") || starts("pos_chest_") || starts("pos_knee_") ||
           starts("pos_foot_") || ends("_x_mean");
  }
  if (starts("angle_spine_") || starts("angle_neck_")) return !ends("_std");
  if (starts("angle_knee_bend_")) return ends("_mean") || ends("_p10");
  if (starts("angle_thigh_swing_")) return ends("_mean");
  return false;
}

const std::vector<std::string>& motion_feature_names() {
  static const std::vector<std::string> names = make_names();
  return names;
}

double peak_turn_degrees(const ClipFeatures& features, int length) {
  const int n = features.num_frames;
  if (n < 1 || !(features.fps > 0.0)) return 0.0;
  const int w = std::max(1, std::min(length, n));
  // Running sum of the turning rate over a sliding window of w frames.
  double sum = 0.0, peak = 0.0;
  for (int k = 0; k < n; ++k) {
    sum += features.trajectory[static_cast<size_t>(k) * FeatureLayout::kTrajectoryDim + 2];
    if (k >= w)
      sum -= features.trajectory[static_cast<size_t>(k - w) * FeatureLayout::kTrajectoryDim + 2];
    if (k >= w - 1) peak = std::max(peak, std::abs(sum));
  }
  return glm::degrees(peak / features.fps);
}

std::vector<int> motion_window_starts(int num_frames, int length, int stride) {
  std::vector<int> starts;
  if (num_frames < kMinMotionWindowFrames || length <= 0 || stride <= 0) return starts;
  if (num_frames <= length) return {0};
  for (int s = 0; s + length <= num_frames; s += stride) starts.push_back(s);
  if (starts.back() + length < num_frames) starts.push_back(num_frames - length);
  return starts;
}

Status motion_window_features(const ClipFeatures& features, const MotionJoints& joints, int start,
                              int length, std::span<float> out) {
  if (static_cast<int>(out.size()) != kDim) {
    return Error{"motion features: output of " + std::to_string(out.size()) + " floats, expected " +
                 std::to_string(kDim)};
  }
  if (features.layout.num_joints != joints.num_joints) {
    return Error{"motion features: the clip has " + std::to_string(features.layout.num_joints) +
                 " joints, the judges " + std::to_string(joints.num_joints)};
  }
  if (length < kMinMotionWindowFrames) {
    return Error{"motion features: a window of " + std::to_string(length) + " frames; at least " +
                 std::to_string(kMinMotionWindowFrames) + " needed"};
  }
  if (start < 0 || start + length > features.num_frames) {
    return Error{"motion features: window [" + std::to_string(start) + ", " +
                 std::to_string(start + length) + ") outside the clip's " +
                 std::to_string(features.num_frames) + " frames"};
  }
  if (!(features.fps > 0.0)) return Error{"motion features: the clip has no frame rate"};
  const FeatureLayout& layout = features.layout;
  auto pos = [&](int f, int j) {
    const float* p = features.frame(f).data() + layout.position_offset() + 3 * j;
    return glm::vec3(p[0], p[1], p[2]);
  };
  auto vel = [&](int f, int j) {
    const float* v = features.frame(f).data() + layout.velocity_offset() + 3 * j;
    return glm::vec3(v[0], v[1], v[2]);
  };
  auto traj = [&](int f, int k) {
    return static_cast<double>(
        features.trajectory[static_cast<size_t>(f) * FeatureLayout::kTrajectoryDim + k]);
  };
  const size_t n = static_cast<size_t>(length);
  std::vector<double> series(n);
  float* o = out.data();
  auto emit = [&](double v) { *o++ = std::isfinite(v) ? static_cast<float>(v) : 0.0f; };

  // Posture.
  const int posture[kNumPostureJoints] = {
      joints.head,         joints.chest,        joints.hand[0],      joints.hand[1],
      joints.lower_arm[0], joints.lower_arm[1], joints.lower_leg[0], joints.lower_leg[1],
      joints.foot[0],      joints.foot[1]};
  for (int j : posture) {
    double stats[2][3];
    for (int axis = 0; axis < 3; ++axis) {
      for (size_t i = 0; i < n; ++i) series[i] = pos(start + static_cast<int>(i), j)[axis];
      stats[0][axis] = mean_of(series);
      stats[1][axis] = std_of(series);
    }
    for (auto& stat : stats)
      for (double v : stat) emit(v);
  }

  // Angles.
  for (int a = 0; a < kNumAngles; ++a) {
    for (size_t i = 0; i < n; ++i) {
      const int f = start + static_cast<int>(i);
      const int side = a % 2 == 0 ? 0 : 1;
      double v = 0.0;
      switch (a) {
        case 0:
        case 1:
          v = bend(pos(f, joints.upper_leg[side]), pos(f, joints.lower_leg[side]),
                   pos(f, joints.foot[side]));
          break;
        case 2:
        case 3:
          v = bend(pos(f, joints.upper_arm[a - 2]), pos(f, joints.lower_arm[a - 2]),
                   pos(f, joints.hand[a - 2]));
          break;
        case 4: {
          const glm::vec3 up = pos(f, joints.head) - pos(f, joints.hips);
          v = std::atan2(up.z, up.y);
          break;
        }
        case 5: {
          const glm::vec3 up = pos(f, joints.head) - pos(f, joints.hips);
          v = std::atan2(up.x, up.y);
          break;
        }
        case 6: {
          const glm::vec3 up = pos(f, joints.head) - pos(f, joints.chest);
          v = std::atan2(up.z, up.y);
          break;
        }
        case 7:
        case 8: {
          const int s = a - 7;
          const glm::vec3 arm = pos(f, joints.lower_arm[s]) - pos(f, joints.upper_arm[s]);
          const float l = glm::length(arm);
          v = l > 1e-6f ? std::acos(std::clamp(-arm.y / l, -1.0f, 1.0f)) : 0.0;
          break;
        }
        default: {
          const int s = a - 9;
          const glm::vec3 thigh = pos(f, joints.lower_leg[s]) - pos(f, joints.upper_leg[s]);
          v = std::atan2(thigh.z, -thigh.y);
          break;
        }
      }
      series[i] = v;
    }
    emit(mean_of(series));
    emit(std_of(series));
    emit(percentile(series, 0.1));
    emit(percentile(series, 0.9));
  }

  // Speeds.
  auto fill = [&](auto&& value) {
    for (size_t i = 0; i < n; ++i) series[i] = value(start + static_cast<int>(i));
  };
  fill([&](int f) { return std::hypot(traj(f, 0), traj(f, 1)); });
  emit(mean_of(series));
  emit(std_of(series));
  fill([&](int f) { return traj(f, 1); });
  emit(mean_of(series));
  fill([&](int f) { return traj(f, 0); });
  emit(mean_of(series));
  fill([&](int f) { return traj(f, 2); });
  emit(mean_of(series));
  fill([&](int f) { return std::abs(traj(f, 2)); });
  emit(mean_of(series));
  fill([&](int f) { return static_cast<double>(vel(f, joints.hips).y); });
  emit(std_of(series));
  auto relative_speed = [&](int f, int j) {
    return static_cast<double>(glm::length(vel(f, j) - vel(f, joints.hips)));
  };
  for (int s = 0; s < 2; ++s) {
    fill([&](int f) { return relative_speed(f, joints.hand[s]); });
    emit(mean_of(series));
    emit(percentile(series, 0.9));
  }
  for (int s = 0; s < 2; ++s) {
    fill([&](int f) { return relative_speed(f, joints.foot[s]); });
    emit(mean_of(series));
  }
  fill([&](int f) { return relative_speed(f, joints.head); });
  emit(mean_of(series));

  // Rhythm.
  double centroid = 0.0, bands[kNumBands];
  auto rhythm = [&](auto&& value, bool keep_centroid) {
    fill(value);
    double c = 0.0;
    band_amplitudes(series, features.fps, bands, &c);
    for (double b : bands) emit(b);
    if (keep_centroid) centroid = c;
  };
  rhythm(
      [&](int f) {
        return static_cast<double>(pos(f, joints.foot[0]).z - pos(f, joints.foot[1]).z);
      },
      true);
  for (int s = 0; s < 2; ++s) {
    rhythm([&](int f) { return static_cast<double>(pos(f, joints.hand[s]).x); }, false);
    rhythm([&](int f) { return static_cast<double>(pos(f, joints.hand[s]).y); }, false);
  }
  rhythm([&](int f) { return traj(f, 3); }, false);
  emit(centroid);

  // Contacts (left heel, left toe, right heel, right toe).
  double both = 0.0, none = 0.0, points = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const float* c = features.frame(start + static_cast<int>(i)).data() + layout.contact_offset();
    const bool left = c[0] > 0.5f || c[1] > 0.5f, right = c[2] > 0.5f || c[3] > 0.5f;
    both += left && right ? 1.0 : 0.0;
    none += !left && !right ? 1.0 : 0.0;
    points += (c[0] + c[1] + c[2] + c[3]) / 4.0;
  }
  emit(both / static_cast<double>(n));
  emit(none / static_cast<double>(n));
  emit(points / static_cast<double>(n));
  return Status::Ok();
}

}  // namespace styleerd
