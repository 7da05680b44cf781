#include "core/motion/skeleton.h"

#include <catch2/catch.hpp>

using namespace styleerd;

TEST_CASE("Skeleton validate rejects empty and disordered skeletons", "[skeleton]") {
  Skeleton empty;
  CHECK_FALSE(empty.validate().empty());

  Skeleton bad;
  bad.add_joint("root", kNoParent, {0, 0, 0});
  bad.add_joint("a", 0, {0, 1, 0});
  bad.parents[1] = 1;  // its own parent: not parents-before-children
  CHECK(bad.validate().find("'a'") != std::string::npos);

  Skeleton sizes;
  sizes.add_joint("root", kNoParent, {0, 0, 0});
  sizes.rest_offsets.push_back({});
  CHECK_FALSE(sizes.validate().empty());
}

TEST_CASE("Skeleton find and children", "[skeleton]") {
  Skeleton s;
  s.add_joint("Hips", kNoParent, {0, 1, 0});
  s.add_joint("mixamorig:Spine", 0, {0, 0.1f, 0});
  s.add_joint("Left Leg.001", 0, {0.1f, 0, 0});
  s.add_joint("Head", 1, {0, 0.5f, 0});
  CHECK(s.validate().empty());
  CHECK(s.find("mixamorig:Spine") == 1);
  CHECK(s.find("Left Leg.001") == 2);
  CHECK(s.find("left leg.001") == -1);
  CHECK(s.children(0) == std::vector<int>{1, 2});
  CHECK(s.children(3).empty());
}
