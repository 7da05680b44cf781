// The 1-euro filter (Casiez, Roussel and Vogel, CHI 2012) on joint rotations: an adaptive
// low-pass filter for online streams, one frame in, one frame out, no look-ahead. Slow
// joints get a low cutoff (jitter removed), fast ones a higher cutoff (little lag), from the
// joint's own smoothed speed: cutoff = min_cutoff_hz + beta * speed.
//
// Used on the model's output rotations (issue 14's smoothness: the transfers' hands jitter
// with seven times real motion's jerk, and single-frame spikes). Each joint's quaternion is
// filtered as a 4-vector on the hemisphere of the previous output (q and -q are the same
// rotation), then normalized; its speed is the length of the 4-vector's rate, about half
// the joint's angular speed in rad/s. The first frame after reset() passes through.
// Allocates only at construction.
#pragma once

#include <vector>

#include <glm/glm.hpp>

namespace styleerd {

// The defaults were chosen on bandai2 val/ for the default model at 30 fps (docs/RESULTS.md,
// "Smoothing the output"): of the settings tried (min cutoff 1.5-12 Hz, beta 0.3-2), the one
// with the best headline style among those that cut single-frame spikes to a third.
struct OneEuroOptions {
  float min_cutoff_hz = 12.0f;   // the cutoff of a still joint
  float beta = 0.5f;             // added cutoff per unit of speed (Hz per 1/s)
  float speed_cutoff_hz = 1.0f;  // the cutoff of the speed estimate itself
};

class RotationFilter {
 public:
  RotationFilter(int num_joints, double fps, OneEuroOptions options = {});
  void reset();
  // Filters one frame's rotations in place, in order after reset(): `count` of them (at most
  // num_joints) stored as (w, x, y, z) floats every 4 from `data`, as in a frame vector.
  void step(float* data, int count);

 private:
  float smoothing(float cutoff_hz) const;  // the exponential smoothing factor at fps_
  void step_one(int joint, float* wxyz);

  int joints_;
  double fps_;
  OneEuroOptions options_;
  bool started_ = false;
  std::vector<glm::vec4> value_, rate_;
};

}  // namespace styleerd
