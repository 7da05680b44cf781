#include "core/judge/perturbation.h"

#include <cmath>

#include <catch2/catch.hpp>

#include "tests/core/model/model_skeleton_fixture.h"

using namespace styleerd;

TEST_CASE("Rotation noise has the requested size", "[perturbation]") {
  const Clip clip = test::walking_fixture(60);
  const Clip same = add_rotation_noise(clip, 0.0f, 7);
  for (size_t i = 0; i < clip.local_rotations.size(); ++i) {
    CHECK(glm::abs(glm::dot(same.local_rotations[i], clip.local_rotations[i])) ==
          Approx(1.0).margin(1e-6));
  }
  // Angle ~ |N(0, 2 deg)|: mean 2 sqrt(2 / pi) = 1.596 deg (5% for 1260 samples).
  const Clip noisy = add_rotation_noise(clip, 2.0f, 7);
  double sum_deg = 0.0;
  for (size_t i = 0; i < clip.local_rotations.size(); ++i) {
    const float d =
        glm::min(1.0f, glm::abs(glm::dot(noisy.local_rotations[i], clip.local_rotations[i])));
    sum_deg += glm::degrees(2.0 * std::acos(d));
  }
  CHECK(sum_deg / clip.local_rotations.size() == Approx(1.596).epsilon(0.05));
  // Deterministic for a seed.
  CHECK(add_rotation_noise(clip, 2.0f, 7).local_rotations[5] == noisy.local_rotations[5]);
}

TEST_CASE("Blur keeps still and linear motion and smooths jitter", "[perturbation]") {
  Clip clip = test::walking_fixture(30);
  for (int f = 0; f < 30; ++f) {
    clip.root_translations[f] = {0.1f * f, 0.9f, 0};
    for (glm::quat& q : clip.rotations(f)) q = glm::angleAxis(0.3f, glm::vec3(0, 1, 0));
  }
  Clip jittered = clip;
  for (int f = 0; f < 30; f += 2)
    jittered.rotations(f)[3] = glm::angleAxis(0.5f, glm::vec3(0, 1, 0));

  const Clip still = blur_clip(clip, 5);
  for (int f = 0; f < 30; ++f) {
    CHECK(glm::abs(glm::dot(still.rotations(f)[3], clip.rotations(f)[3])) ==
          Approx(1.0).margin(1e-6));
  }
  // A linear root path is unchanged away from the ends (1e-5 m).
  for (int f = 2; f < 28; ++f) CHECK(still.root_translations[f].x == Approx(0.1f * f).margin(1e-5));

  // Alternating 0.3 / 0.5 rad becomes close to their mean 0.4 (within 0.03 rad).
  const Clip smooth = blur_clip(jittered, 5);
  const float angle = glm::angle(smooth.rotations(15)[3]);
  CHECK(angle == Approx(0.4f).margin(0.03));
}
