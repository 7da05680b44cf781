// Root speed from the stride (issue 14, "speed as style"): the model carries the input's root
// trajectory (features.h), so a transfer to elderly keeps a neutral walk's pace while its legs
// take shorter steps, and the feet slide or the foot lock stretches them. StrideSpeed moves the
// output's root at the speed its own legs imply instead, frame by frame (online: one frame in,
// one root position out, nothing allocated per frame).
//
// The rule: while a foot is planted in the input (its heel or toe contact), it moves against
// the body by about as much as the body travels, in the input and in the output alike. So the
// ratio of the output's planted-foot motion relative to the root to the input's, over the last
// `time_constant_s` (an exponential average of both sums, started from `prior_s` seconds of
// ratio 1 so the first steps do not swing it), is how much faster or slower the output walks.
// The output root then travels the input's path (same direction, same turns, same height) at
// that ratio times the input's horizontal speed, eased in by alpha: at alpha 0 the ratio is 1
// and the root is the input's to the bit, at alpha 1 it is the measured ratio, clamped to
// [min_ratio, max_ratio].
//
// Measured (docs/RESULTS.md, "Speed as style"): on a bandai2 val/ neutral walk the default
// model's elderly legs imply about 0.78 of the input's pace (real elderly walks: 0.68 of real
// normal ones), its active legs 1.13 (real: 1.27).
//
// Positions are root-relative in the world's orientation, horizontal across `up`; the
// skeleton's local translations are its rest offsets (the model skeleton's case).
#pragma once

#include <array>
#include <span>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "core/motion/clip.h"
#include "core/motion/foot_lock.h"

namespace styleerd {

struct StrideSpeedOptions {
  float time_constant_s = 1.0f;  // of the exponential average
  float prior_s = 0.5f;          // seconds of ratio 1 the average starts from
  float min_ratio = 0.3f, max_ratio = 1.6f;
  glm::vec3 up{0.0f, 1.0f, 0.0f};
};

class StrideSpeed {
 public:
  // The legs' ankle and toe (the toe may be -1) are joints of `skeleton`, the root joint 0.
  StrideSpeed(const Skeleton& skeleton, const LegJoints& left, const LegJoints& right, double fps,
              StrideSpeedOptions options = {});

  // Starts a clip: the output's root starts where the input's does.
  void reset();
  // Frame k of the input and the output (local rotations of every joint, in order after
  // reset()), the input's root translation, its four contacts (foot_lock.h order) and alpha:
  // the output's root translation.
  glm::vec3 step(std::span<const glm::quat> input_local, std::span<const glm::quat> output_local,
                 glm::vec3 input_root, std::span<const float> contacts, float alpha);
  // The ratio the last step used (1 before the first, and at alpha 0).
  float ratio() const { return applied_; }

 private:
  // Foot positions (ankle, or toe when the leg has one too) relative to the root, horizontal.
  void feet(std::span<const glm::quat> local, std::array<glm::vec3, 2>& out) const;

  const Skeleton& skeleton_;
  std::array<std::vector<int>, 2> chains_;  // root (excluded) .. ankle, per side
  StrideSpeedOptions options_;
  glm::vec3 up_;
  float decay_ = 0.0f;    // per frame
  float min_sum_ = 0.0f;  // the input's averaged motion below which the ratio holds
  float prior_sum_ = 0.0f;
  bool started_ = false;
  std::array<bool, 2> planted_{};
  std::array<glm::vec3, 2> last_in_{}, last_out_{};
  glm::vec3 last_input_root_{0.0f};
  glm::vec3 offset_{0.0f};  // the output root minus the input's
  float sum_in_ = 0.0f, sum_out_ = 0.0f, measured_ = 1.0f, applied_ = 1.0f;
};

// The whole clip at once: `output` (the same skeleton and frame count as `input`) gets the root
// path StrideSpeed gives frame by frame; `alpha` holds one value per frame. Fails (output
// untouched) on mismatched skeletons, frame counts, contacts or alphas, or legs that are not
// legs of the skeleton.
Status follow_stride(Clip& output, const Clip& input, const LegJoints& left, const LegJoints& right,
                     std::span<const float> contacts, std::span<const float> alpha,
                     StrideSpeedOptions options = {});

}  // namespace styleerd
