#include "core/motion/stride_speed.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "tests/core/motion/humanoid_fixtures.h"

using namespace styleerd;
using namespace styleerd::test;

namespace {

struct Walk {
  Clip clip;
  std::vector<float> contacts;  // 4 per frame
  LegJoints left, right;
};

// The model-like skeleton stood up, walking along +X at 1 m/s for `seconds`: each thigh swings
// `swing` radians either way at one step a second, the legs half a cycle apart; a foot is
// planted (heel and toe) while it moves back against the body, as a walking foot does.
Walk walk(float swing, float seconds = 6.0f) {
  Walk w;
  w.clip.name = "walk";
  w.clip.skeleton = model_like_skeleton();
  w.clip.fps = 30.0;
  const int frames = static_cast<int>(seconds * 30.0f);
  w.clip.resize(frames);
  const Skeleton& s = w.clip.skeleton;
  w.left = {s.find("UpperLeg_L"), s.find("LowerLeg_L"), s.find("Foot_L"), s.find("Toes_L")};
  w.right = {s.find("UpperLeg_R"), s.find("LowerLeg_R"), s.find("Foot_R"), s.find("Toes_R")};
  w.contacts.assign(static_cast<size_t>(frames) * 4, 0.0f);
  const glm::quat stand = glm::angleAxis(1.5707964f, glm::vec3(0, 0, 1));  // +X -> +Y
  const float omega = 2.0f * 3.14159265f * 0.5f;  // a stride (two steps) in two seconds
  for (int f = 0; f < frames; ++f) {
    const float t = static_cast<float>(f) / 30.0f;
    std::span<glm::quat> local = w.clip.rotations(f);
    local[0] = stand;
    for (int side = 0; side < 2; ++side) {
      const float phase = omega * t + (side == 0 ? 0.0f : 3.14159265f);
      const LegJoints& leg = side == 0 ? w.left : w.right;
      // Positive angles about Z swing the foot towards -X (backwards) once stood up.
      local[leg.hip] = glm::angleAxis(swing * std::sin(phase), glm::vec3(0, 0, 1));
      // Moving back while the angle grows: d/dt sin > 0.
      const float planted = std::cos(phase) > 0.0f ? 1.0f : 0.0f;
      w.contacts[static_cast<size_t>(f) * 4 + 2 * side] = planted;
      w.contacts[static_cast<size_t>(f) * 4 + 2 * side + 1] = planted;
    }
    w.clip.root_translations[f] = glm::vec3(1.0f * t, 0.85f, 0.0f);
  }
  return w;
}

// The output's horizontal travel over the input's between frames a and b.
float pace(const Clip& output, const Clip& input, int a, int b) {
  auto flat = [](glm::vec3 v) { return glm::vec3(v.x, 0.0f, v.z); };
  return glm::length(flat(output.root_translations[b] - output.root_translations[a])) /
         glm::length(flat(input.root_translations[b] - input.root_translations[a]));
}

std::vector<float> alphas(const Clip& clip, float alpha) {
  return std::vector<float>(static_cast<size_t>(clip.num_frames()), alpha);
}

}  // namespace

TEST_CASE("The root moves at the pace the output's legs step at, on the input's path") {
  const Walk in = walk(0.30f);
  for (const float scale : {0.6f, 1.0f, 1.4f}) {
    INFO("stride scale " << scale);
    Walk out = walk(0.30f * scale);
    REQUIRE(
        follow_stride(out.clip, in.clip, in.left, in.right, in.contacts, alphas(in.clip, 1)).ok());
    // Settled after the first two seconds: the stride's share of the input's, to 5%.
    CHECK(pace(out.clip, in.clip, 60, in.clip.num_frames() - 1) == Approx(scale).epsilon(0.05));
    for (int f = 0; f < in.clip.num_frames(); ++f) {
      // Same height, same direction (along +X only), never going back.
      CHECK(out.clip.root_translations[f].y == in.clip.root_translations[f].y);
      CHECK(out.clip.root_translations[f].z == Approx(0.0f).margin(1e-6));
      if (f > 0) CHECK(out.clip.root_translations[f].x >= out.clip.root_translations[f - 1].x);
    }
  }
}

TEST_CASE("At alpha 0 the root is the input's to the bit, and the pace grows with alpha") {
  const Walk in = walk(0.30f);
  Walk zero = walk(0.18f), half = zero, full = zero;
  REQUIRE(
      follow_stride(zero.clip, in.clip, in.left, in.right, in.contacts, alphas(in.clip, 0)).ok());
  CHECK(zero.clip.root_translations == in.clip.root_translations);
  REQUIRE(follow_stride(half.clip, in.clip, in.left, in.right, in.contacts, alphas(in.clip, 0.5f))
              .ok());
  REQUIRE(
      follow_stride(full.clip, in.clip, in.left, in.right, in.contacts, alphas(in.clip, 1)).ok());
  const int last = in.clip.num_frames() - 1;
  CHECK(pace(full.clip, in.clip, 60, last) < pace(half.clip, in.clip, 60, last));
  CHECK(pace(half.clip, in.clip, 60, last) < 1.0f);
  // Alpha above 1 does not push the pace past the measured ratio.
  Walk over = walk(0.18f);
  REQUIRE(
      follow_stride(over.clip, in.clip, in.left, in.right, in.contacts, alphas(in.clip, 2)).ok());
  CHECK(over.clip.root_translations == full.clip.root_translations);
}

TEST_CASE("The pace is clamped, starts from the input's, and the stream equals the whole clip") {
  const Walk in = walk(0.30f);
  Walk tiny = walk(0.01f);
  StrideSpeedOptions options;
  REQUIRE(
      follow_stride(tiny.clip, in.clip, in.left, in.right, in.contacts, alphas(in.clip, 1), options)
          .ok());
  CHECK(pace(tiny.clip, in.clip, 90, in.clip.num_frames() - 1) ==
        Approx(options.min_ratio).epsilon(0.02));

  // Frame by frame: the first frame keeps the input's root, the ratio leaves 1 gradually
  // (the prior), and the result is follow_stride's.
  Walk out = walk(0.18f);
  Clip whole = out.clip;
  REQUIRE(follow_stride(whole, in.clip, in.left, in.right, in.contacts, alphas(in.clip, 1)).ok());
  StrideSpeed speed(in.clip.skeleton, in.left, in.right, in.clip.fps);
  float previous = 1.0f, largest_change = 0.0f;
  for (int f = 0; f < in.clip.num_frames(); ++f) {
    const glm::vec3 root = speed.step(
        in.clip.rotations(f), out.clip.rotations(f), in.clip.root_translations[f],
        std::span<const float>(in.contacts).subspan(static_cast<size_t>(f) * 4, 4), 1.0f);
    CHECK(root == whole.root_translations[f]);
    if (f == 0) CHECK(root == in.clip.root_translations[0]);
    largest_change = std::max(largest_change, std::abs(speed.ratio() - previous));
    previous = speed.ratio();
  }
  CHECK(largest_change < 0.05f);
  // reset() starts again from the input's root and ratio 1.
  speed.reset();
  CHECK(speed.ratio() == 1.0f);
  CHECK(speed.step(in.clip.rotations(5), out.clip.rotations(5), in.clip.root_translations[5],
                   std::span<const float>(in.contacts).subspan(20, 4),
                   1.0f) == in.clip.root_translations[5]);
}

TEST_CASE("follow_stride refuses mismatched clips, contacts, alphas and legs, output untouched") {
  const Walk in = walk(0.30f, 2.0f);
  Walk out = walk(0.18f, 2.0f);
  const Clip before = out.clip;
  Clip shorter = out.clip;
  shorter.resize(10);
  Status s = follow_stride(shorter, in.clip, in.left, in.right, in.contacts, alphas(in.clip, 1));
  REQUIRE_FALSE(s.ok());
  CHECK_THAT(s.error(), Catch::Contains("skeleton") && Catch::Contains("60 frames"));
  const std::vector<float> few(8, 1.0f);
  s = follow_stride(out.clip, in.clip, in.left, in.right, few, alphas(in.clip, 1));
  REQUIRE_FALSE(s.ok());
  CHECK_THAT(s.error(), Catch::Contains("8 contact values"));
  s = follow_stride(out.clip, in.clip, in.left, in.right, in.contacts, few);
  REQUIRE_FALSE(s.ok());
  CHECK_THAT(s.error(), Catch::Contains("8 alphas"));
  LegJoints broken = in.left;
  broken.knee = in.clip.skeleton.find("LowerLeg_R");
  s = follow_stride(out.clip, in.clip, broken, in.right, in.contacts, alphas(in.clip, 1));
  REQUIRE_FALSE(s.ok());
  CHECK_THAT(s.error(), Catch::Contains("legs"));
  CHECK(out.clip.root_translations == before.root_translations);
  CHECK(out.clip.local_rotations == before.local_rotations);
}
