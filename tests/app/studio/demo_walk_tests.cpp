#include "app/studio/demo_walk.h"

#include <algorithm>
#include <cmath>

#include <catch2/catch.hpp>

#include "core/motion/forward_kinematics.h"

using namespace styleerd;
using namespace styleerd::studio;

TEST_CASE("Demo walk: degenerate options still give a valid clip", "[demo_walk]") {
  DemoWalkOptions bad;
  bad.fps = -1.0;
  bad.duration_seconds = 0.0;
  const Clip clip = make_demo_walk(bad);
  CHECK(clip.fps == 30.0);
  CHECK(clip.num_frames() >= 2);
  CHECK(clip.validate().empty());
}

TEST_CASE("Demo walk is a valid walk on the model's joint names", "[demo_walk]") {
  const Skeleton s = demo_skeleton();
  CHECK(s.validate().empty());
  REQUIRE(s.num_joints() == 21);
  CHECK(s.names[0] == "Hips");
  for (const char* name : {"Spine", "Chest", "Neck", "Head", "UpperArm_L", "Hand_R", "UpperLeg_L",
                           "LowerLeg_R", "Foot_L", "Toes_R"}) {
    CHECK(s.find(name) >= 0);
  }

  DemoWalkOptions options;
  const Clip clip = make_demo_walk(options);
  CHECK(clip.validate().empty());
  CHECK(clip.num_frames() == static_cast<int>(std::lround(options.duration_seconds * 30)) + 1);
  const std::vector<glm::vec3> world = world_positions_all_frames(clip);
  const int j = clip.num_joints();
  const int feet[] = {s.find("Foot_L"), s.find("Toes_L"), s.find("Foot_R"), s.find("Toes_R")};
  const int left = s.find("Foot_L"), right = s.find("Foot_R"), head = s.find("Head");
  int left_ahead = 0, right_ahead = 0;
  for (int k = 0; k < clip.num_frames(); ++k) {
    // The lowest foot point touches the floor (1 mm).
    float lowest = 1e9f;
    for (int f : feet) lowest = std::min(lowest, world[k * j + f].y);
    CHECK(lowest == Approx(0.0f).margin(1e-3f));
    // The head joint (base of the skull) stays at an adult's height (1.3-1.8 m).
    CHECK(world[k * j + head].y > 1.3f);
    CHECK(world[k * j + head].y < 1.8f);
    if (world[k * j + left].z > world[k * j + right].z + 0.2f) ++left_ahead;
    if (world[k * j + right].z > world[k * j + left].z + 0.2f) ++right_ahead;
  }
  // The feet take turns in front.
  CHECK(left_ahead > clip.num_frames() / 5);
  CHECK(right_ahead > clip.num_frames() / 5);
  // It walks forward at the asked speed (2%).
  const float travelled = world[(clip.num_frames() - 1) * j].z - world[0].z;
  CHECK(travelled == Approx(options.speed_m_s * clip.duration_seconds()).epsilon(0.02));
}
