// Measures of quality that need no network (DESIGN.md "Measures of quality"): the Frechet
// distance behind FMD and foot slide. Torch-free header.
#pragma once

#include "core/model/offline_only.h"

#include <string>
#include <vector>

#include "core/model/features.h"
#include "core/motion/clip.h"
#include "core/motion/result.h"

namespace styleerd {

// Feature vectors as rows: rows.size() == num_rows() * dim.
struct FeatureRows {
  int dim = 0;
  std::vector<float> rows;
  int num_rows() const { return dim > 0 ? static_cast<int>(rows.size()) / dim : 0; }
  void append(const FeatureRows& other) {
    rows.insert(rows.end(), other.rows.begin(), other.rows.end());
  }
};

// Frechet distance between Gaussians fitted to two sets (Heusel et al. 2017, as FID/FMD):
// |mu_a - mu_b|^2 + tr(S_a + S_b - 2 (S_a^1/2 S_b S_a^1/2)^1/2), covariances unbiased,
// computed in double. Fails when the dims differ or a set has fewer than 2 rows.
Result<double> frechet_distance(const FeatureRows& a, const FeatureRows& b);

// Foot slide: the mean horizontal speed (cm/s) of the heel and toe joints over the frame
// steps where the joint is in contact at both ends. Contact: the joint is within
// contact_height_m of its own lowest height in the clip (height only, so the measure is not
// limited by a speed threshold). The clip must be on the model skeleton.
struct FootSlide {
  double slide_cm_s = 0.0;  // 0 when there is no contact
  int contact_steps = 0;    // frame steps counted, over the four joints
};
Result<FootSlide> foot_slide(const Clip& model_clip, float contact_height_m = 0.025f);

// Smoothness of a clip's world joint positions (issue 14 item 3), at the clip's own rate.
// - Peak acceleration: the largest |p[t+1] - 2 p[t] + p[t-1]| fps^2 over joints and frames.
// - Spikes: with s[t] = |p[t] - p[t-1]| fps the speed of the step into frame t, a joint
//   spikes at frame t when it jumps there (s[t] more than `ratio` times both s[t-1] and
//   s[t+1]) or when frame t alone is displaced and comes back (s[t] and s[t+1] both more than
//   `ratio` times both s[t-1] and s[t+2]); the fast steps must exceed `min_speed_m_s`, so the
//   jitter of a joint at rest is not a spike. A frame with any spiking joint counts once.
struct Smoothness {
  double peak_accel_m_s2 = 0.0;
  int peak_joint = -1;  // where the peak is (-1 for clips under 3 frames)
  int peak_frame = -1;
  int spike_frames = 0;  // frames with at least one spiking joint
  int frames = 0;        // frames of the clip
};
struct SpikeRule {
  double ratio = 3.0;
  double min_speed_m_s = 0.5;
};
Smoothness smoothness(const Clip& clip, const SpikeRule& rule = {});

}  // namespace styleerd
