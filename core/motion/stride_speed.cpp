#include "core/motion/stride_speed.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace styleerd {

namespace {

glm::vec3 across(glm::vec3 v, glm::vec3 up) { return v - up * glm::dot(v, up); }

}  // namespace

StrideSpeed::StrideSpeed(const Skeleton& skeleton, const LegJoints& left, const LegJoints& right,
                         double fps, StrideSpeedOptions options)
    : skeleton_(skeleton), options_(options) {
  up_ = glm::length(options.up) > 1e-6f ? glm::normalize(options.up) : glm::vec3(0, 1, 0);
  const LegJoints legs[2] = {left, right};
  for (int side = 0; side < 2; ++side) {
    for (int j = legs[side].ankle; j > 0; j = skeleton.parents[j]) chains_[side].push_back(j);
    std::reverse(chains_[side].begin(), chains_[side].end());
  }
  const float frames_per_tau = static_cast<float>(std::max(1e-3, options.time_constant_s * fps));
  decay_ = std::exp(-1.0f / frames_per_tau);
  // Sums of metres moved a frame; an average of v m/s settles at v / fps / (1 - decay).
  const float settle = 1.0f / (static_cast<float>(fps) * (1.0f - decay_));
  prior_sum_ = std::max(0.0f, options.prior_s);  // prior_s seconds at 1 m/s, in metres
  min_sum_ = 0.1f * settle;                      // 0.1 m/s
  reset();
}

void StrideSpeed::reset() {
  started_ = false;
  planted_ = {false, false};
  sum_in_ = sum_out_ = prior_sum_;
  measured_ = applied_ = 1.0f;
  offset_ = glm::vec3(0.0f);
}

void StrideSpeed::feet(std::span<const glm::quat> local, std::array<glm::vec3, 2>& out) const {
  for (int side = 0; side < 2; ++side) {
    glm::quat rotation = local[0];
    glm::vec3 position(0.0f);
    for (const int j : chains_[side]) {
      position += rotation * skeleton_.rest_offsets[j];
      rotation = rotation * local[j];
    }
    out[side] = across(position, up_);
  }
}

glm::vec3 StrideSpeed::step(std::span<const glm::quat> input_local,
                            std::span<const glm::quat> output_local, glm::vec3 input_root,
                            std::span<const float> contacts, float alpha) {
  std::array<glm::vec3, 2> in{}, out{};
  feet(input_local, in);
  feet(output_local, out);
  std::array<bool, 2> planted{};
  for (int side = 0; side < 2; ++side) {
    planted[side] = contacts[2 * side] > 0.5f || contacts[2 * side + 1] > 0.5f;
  }
  if (started_) {
    sum_in_ *= decay_;
    sum_out_ *= decay_;
    for (int side = 0; side < 2; ++side) {
      if (!planted[side] || !planted_[side]) continue;
      sum_in_ += glm::length(in[side] - last_in_[side]);
      sum_out_ += glm::length(out[side] - last_out_[side]);
    }
    if (sum_in_ >= min_sum_) {
      measured_ = std::clamp(sum_out_ / sum_in_, options_.min_ratio, options_.max_ratio);
    }
    const float a = std::clamp(alpha, 0.0f, 1.0f);
    applied_ = a == 0.0f ? 1.0f : 1.0f + a * (measured_ - 1.0f);
    // Kept as an offset from the input's root, so that ratio 1 leaves it exactly the input's.
    if (applied_ != 1.0f) offset_ += (applied_ - 1.0f) * across(input_root - last_input_root_, up_);
  }
  started_ = true;
  planted_ = planted;
  last_in_ = in;
  last_out_ = out;
  last_input_root_ = input_root;
  return input_root + offset_;
}

Status follow_stride(Clip& output, const Clip& input, const LegJoints& left, const LegJoints& right,
                     std::span<const float> contacts, std::span<const float> alpha,
                     StrideSpeedOptions options) {
  const int frames = input.num_frames();
  if (output.skeleton.parents != input.skeleton.parents || output.num_frames() != frames) {
    return Error{"stride speed: '" + output.name + "' is not on the skeleton of '" + input.name +
                 "' with " + std::to_string(frames) + " frames"};
  }
  if (!is_leg_chain(input.skeleton, left) || !is_leg_chain(input.skeleton, right)) {
    return Error{"stride speed: the leg joints are not legs of '" + input.name + "'"};
  }
  if (contacts.size() != static_cast<size_t>(frames) * 4 ||
      alpha.size() != static_cast<size_t>(frames)) {
    return Error{"stride speed: " + std::to_string(contacts.size()) + " contact values and " +
                 std::to_string(alpha.size()) + " alphas for " + std::to_string(frames) +
                 " frames (expected 4 and 1 per frame)"};
  }
  StrideSpeed speed(input.skeleton, left, right, input.fps, options);
  for (int f = 0; f < frames; ++f) {
    output.root_translations[f] =
        speed.step(input.rotations(f), output.rotations(f), input.root_translations[f],
                   contacts.subspan(static_cast<size_t>(f) * 4, 4), alpha[f]);
  }
  return Status::Ok();
}

}  // namespace styleerd
