#include "core/motion/forward_kinematics.h"

#include <catch2/catch.hpp>
#include <glm/gtc/constants.hpp>

using namespace styleerd;

namespace {
constexpr float kTolerance = 1e-5f;
}

TEST_CASE("Forward kinematics chains translations and rotations", "[fk]") {
  Clip clip;
  clip.skeleton.add_joint("root", kNoParent, {0, 0, 0});
  clip.skeleton.add_joint("a", 0, {1, 0, 0});
  clip.skeleton.add_joint("b", 1, {1, 0, 0});
  clip.resize(1);
  clip.root_translations[0] = {0, 2, 0};
  // Root turns 90 degrees about Y: +X goes to -Z.
  clip.rotations(0)[0] = glm::angleAxis(glm::half_pi<float>(), glm::vec3(0, 1, 0));
  // Joint a turns 90 degrees about Y again: b ends at -X from a.
  clip.rotations(0)[1] = glm::angleAxis(glm::half_pi<float>(), glm::vec3(0, 1, 0));
  std::vector<glm::vec3> p(3);
  std::vector<glm::quat> r(3);
  forward_kinematics(clip, 0, p, r);
  CHECK(glm::length(p[0] - glm::vec3(0, 2, 0)) < kTolerance);
  CHECK(glm::length(p[1] - glm::vec3(0, 2, -1)) < kTolerance);
  CHECK(glm::length(p[2] - glm::vec3(-1, 2, -1)) < kTolerance);
  CHECK(std::abs(glm::dot(r[2], glm::angleAxis(glm::pi<float>(), glm::vec3(0, 1, 0)))) ==
        Approx(1.0f).margin(kTolerance));
}

TEST_CASE("Forward kinematics applies animated translations and parent scale", "[fk]") {
  Clip clip;
  clip.skeleton.add_joint("root", kNoParent, {0, 0, 0});
  clip.skeleton.add_joint("a", 0, {1, 0, 0});
  clip.resize(2);
  clip.local_translations.assign(4, glm::vec3(1, 0, 0));
  clip.local_translations[3] = {0, 3, 0};
  clip.local_scales.assign(4, glm::vec3(1));
  clip.local_scales[0] = glm::vec3(2);
  std::vector<glm::vec3> p(2);
  std::vector<glm::quat> r(2);
  forward_kinematics(clip, 0, p, r);
  CHECK(glm::length(p[1] - glm::vec3(2, 0, 0)) < kTolerance);
  forward_kinematics(clip, 1, p, r);
  CHECK(glm::length(p[1] - glm::vec3(0, 3, 0)) < kTolerance);
}

TEST_CASE("Rest height is the vertical extent of the rest pose", "[fk]") {
  Skeleton s;
  s.add_joint("hips", kNoParent, {0, 1, 0});
  s.add_joint("head", 0, {0, 0.7f, 0});
  s.add_joint("foot", 0, {0.1f, -0.9f, 0});
  CHECK(rest_height_m(s) == Approx(1.6f).margin(kTolerance));
  CHECK(rest_height_m(Skeleton{}) == 0.0f);
}
