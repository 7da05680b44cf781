#include "core/motion/resample.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <glm/gtc/constants.hpp>

using namespace styleerd;

TEST_CASE("Resample keeps duration and slerps rotations", "[resample]") {
  Clip clip;
  clip.fps = 120;
  clip.skeleton.add_joint("root", kNoParent, {0, 0, 0});
  clip.resize(121);  // 1 second
  for (int f = 0; f < 121; ++f) {
    clip.root_translations[f] = {f / 120.0f, 0, 0};
    // Spins 90 degrees over the second; every other key sign-flipped to test the short path.
    glm::quat q = glm::angleAxis(glm::half_pi<float>() * f / 120.0f, glm::vec3(0, 1, 0));
    clip.rotations(f)[0] = (f % 2) ? -q : q;
  }
  Clip out = resample(clip, 30);
  REQUIRE(out.num_frames() == 31);
  CHECK(out.fps == 30);
  CHECK(out.validate().empty());
  for (int k = 0; k < 31; ++k) {
    CHECK(out.root_translations[k].x == Approx(k / 30.0f).margin(1e-5));
    const glm::quat expected =
        glm::angleAxis(glm::half_pi<float>() * k / 30.0f, glm::vec3(0, 1, 0));
    CHECK(std::abs(glm::dot(out.rotations(k)[0], expected)) == Approx(1.0f).margin(1e-5));
  }
  // Upsampling midpoint between two keys.
  Clip up = resample(out, 60);
  REQUIRE(up.num_frames() == 61);
  CHECK(up.root_translations[1].x == Approx(1 / 60.0f).margin(1e-5));
}

TEST_CASE("Resample of a single frame only changes the rate", "[resample]") {
  Clip clip;
  clip.skeleton.add_joint("root", kNoParent, {0, 0, 0});
  clip.resize(1);
  Clip out = resample(clip, 24);
  CHECK(out.num_frames() == 1);
  CHECK(out.fps == 24);
}

TEST_CASE("Resample to a frame count holds the last frame past the source's end", "[resample]") {
  Clip clip;
  clip.fps = 30;
  clip.skeleton.add_joint("root", kNoParent, {0, 0, 0});
  clip.resize(82);  // 2.7 s
  for (int f = 0; f < 82; ++f) clip.root_translations[f] = {f / 30.0f, 0, 0};
  // 326 frames at 120 fps last 2.7083 s: the last two lie past the source's end.
  Clip out = resample(clip, 120, 326);
  REQUIRE(out.num_frames() == 326);
  CHECK(out.fps == 120);
  CHECK(out.validate().empty());
  for (int k = 0; k < 325; ++k) {
    CHECK(out.root_translations[k].x == Approx(std::min(k / 120.0f, 81 / 30.0f)).margin(1e-5));
  }
  CHECK(out.root_translations[325].x == Approx(81 / 30.0f).margin(1e-6));
  // Fewer frames stop early; zero frames is an empty clip.
  CHECK(resample(clip, 120, 10).num_frames() == 10);
  CHECK(resample(clip, 120, 0).num_frames() == 0);
  // The plain overload keeps its frame count rule.
  CHECK(resample(clip, 120).num_frames() == 325);
}
