#include "core/motion/clip.h"

#include <cmath>
#include <limits>

#include <catch2/catch.hpp>

using namespace styleerd;

namespace {
Clip two_joint_clip(int frames) {
  Clip clip;
  clip.skeleton.add_joint("root", kNoParent, {0, 1, 0});
  clip.skeleton.add_joint("child", 0, {0, 0.5f, 0});
  clip.resize(frames);
  return clip;
}
}  // namespace

TEST_CASE("Clip validate catches mismatched sizes and bad rotations", "[clip]") {
  Clip clip = two_joint_clip(3);
  CHECK(clip.validate().empty());

  Clip short_rotations = clip;
  short_rotations.local_rotations.pop_back();
  CHECK_FALSE(short_rotations.validate().empty());

  Clip not_unit = clip;
  not_unit.local_rotations[3] = glm::quat(2, 0, 0, 0);
  CHECK(not_unit.validate().find("frame 1") != std::string::npos);

  Clip bad_rate = clip;
  bad_rate.fps = 0;
  CHECK_FALSE(bad_rate.validate().empty());

  Clip bad_translations = clip;
  bad_translations.local_translations.resize(1);
  CHECK_FALSE(bad_translations.validate().empty());
}

TEST_CASE("Clip validate catches translations, scales and rest offsets that are not finite",
          "[clip][untrusted]") {
  Clip clip = two_joint_clip(3);
  clip.local_translations.assign(6, glm::vec3(0, 1, 0));
  clip.local_scales.assign(6, glm::vec3(1));
  REQUIRE(clip.validate().empty());
  Clip bad = clip;
  bad.local_translations[5].x = std::numeric_limits<float>::infinity();
  CHECK(bad.validate() ==
        "translation of joint '" + clip.skeleton.names[1] + "' at frame 2 is not finite");
  bad = clip;
  bad.local_scales[2].z = std::nanf("");
  CHECK(bad.validate() ==
        "scale of joint '" + clip.skeleton.names[0] + "' at frame 1 is not finite");
  bad = clip;
  bad.skeleton.rest_offsets[1].y = -std::numeric_limits<float>::infinity();
  CHECK(bad.validate() == "the rest pose of joint '" + clip.skeleton.names[1] + "' is not finite");
}

TEST_CASE("Clip resize and translation fallbacks", "[clip]") {
  Clip clip = two_joint_clip(4);
  CHECK(clip.num_frames() == 4);
  CHECK(clip.duration_seconds() == Approx(3.0 / 30.0));
  CHECK(clip.translation(2, 0) == glm::vec3(0, 1, 0));
  CHECK(clip.translation(2, 1) == glm::vec3(0, 0.5f, 0));
  clip.local_translations.assign(8, glm::vec3(0, 0.25f, 0));
  CHECK(clip.translation(2, 1) == glm::vec3(0, 0.25f, 0));
  clip.resize(6);
  CHECK(clip.local_translations.size() == 12);
  CHECK(clip.translation(5, 1) == glm::vec3(0, 0.5f, 0));
}
