#include "render/contact_shadows.h"

#include <cmath>
#include <vector>

#include <catch2/catch.hpp>

using styleerd::render::build_contact_shadows;
using styleerd::render::CharacterDraw;
using styleerd::render::contact_shadow_at;
using styleerd::render::ContactShadows;
using styleerd::render::kMaxShadowSegments;
using styleerd::render::segment_shadow_at;
using styleerd::render::shadow_rectangle_corner;
using styleerd::render::ShadowSegment;

namespace {

// A leg: hip at 0.9 m, knee at 0.5 m, ankle at 0.08 m, toe on the floor 0.15 m ahead.
const std::vector<glm::vec3> kLeg = {
    {0.0f, 0.9f, 0.0f}, {0.0f, 0.5f, 0.02f}, {0.0f, 0.08f, 0.0f}, {0.0f, 0.0f, 0.15f}};
const std::vector<int> kLegParents = {-1, 0, 1, 2};

CharacterDraw leg(glm::vec4 color = glm::vec4(1.0f)) {
  CharacterDraw d;
  d.world_positions = kLeg;
  d.parents = kLegParents;
  d.color = color;
  d.bone_radius_m = 0.03f;
  return d;
}

}  // namespace

TEST_CASE("Contact shadows are dark under a foot on the floor and zero far away",
          "[contact_shadows]") {
  ContactShadows s;
  const std::vector<CharacterDraw> characters = {leg()};
  build_contact_shadows(characters, s);
  REQUIRE(s.segments.size() == 3);
  // Under the foot (between ankle and toe): the foot bone is at height 0, full strength.
  CHECK(contact_shadow_at(s, {0.0f, 0.1f}) > 0.95f);
  // It falls off with the distance from the bones...
  const float near = contact_shadow_at(s, {0.06f, 0.1f});
  const float farther = contact_shadow_at(s, {0.1f, 0.1f});
  CHECK(near < 0.95f);
  CHECK(farther < near);
  // ...and is zero beyond every bone's spread.
  CHECK(contact_shadow_at(s, {0.5f, 0.1f}) == 0.0f);
  CHECK(contact_shadow_at(s, {3.0f, 3.0f}) == 0.0f);
}

TEST_CASE("Each bone's floor rectangle holds all of its shadow", "[contact_shadows]") {
  ContactShadows s;
  const std::vector<CharacterDraw> characters = {leg()};
  build_contact_shadows(characters, s);
  // A joint on the floor gives a zero-length bone: a square around it.
  s.segments.push_back({glm::vec4(0.3f, 0.3f, 0.3f, 0.3f), glm::vec4(0.0f, 100.0f, 1.0f, 0.0f)});
  for (const ShadowSegment& seg : s.segments) {
    const glm::vec2 c0 = shadow_rectangle_corner(seg, {-1, -1});
    const glm::vec2 c1 = shadow_rectangle_corner(seg, {1, -1});
    const glm::vec2 c3 = shadow_rectangle_corner(seg, {-1, 1});
    const glm::vec2 u = c1 - c0, v = c3 - c0;
    REQUIRE(std::abs(glm::dot(u, v)) < 1e-5f);  // a rectangle
    CHECK(glm::length(shadow_rectangle_corner(seg, {1, 1}) - (c0 + u + v)) < 1e-5f);
    int shadowed = 0;
    for (float x = -1.0f; x <= 1.0f; x += 0.01f) {
      for (float z = -1.0f; z <= 1.0f; z += 0.01f) {
        const glm::vec2 p(x, z);
        if (segment_shadow_at(seg, p) <= 0.0f) continue;
        ++shadowed;
        const float su = glm::dot(p - c0, u) / glm::dot(u, u);
        const float sv = glm::dot(p - c0, v) / glm::dot(v, v);
        INFO("x " << x << " z " << z);
        CHECK((su >= 0.0f && su <= 1.0f && sv >= 0.0f && sv <= 1.0f));
      }
    }
    CHECK(shadowed > 0);
  }
}

TEST_CASE("High bones, ghosts and hidden joints cast no shadow", "[contact_shadows]") {
  ContactShadows s;
  // The whole leg lifted 1.3 m: above the fade height.
  std::vector<glm::vec3> lifted = kLeg;
  for (glm::vec3& p : lifted) p.y += 1.3f;
  CharacterDraw high = leg();
  high.world_positions = lifted;
  std::vector<CharacterDraw> characters = {high};
  build_contact_shadows(characters, s);
  CHECK(s.segments.empty());
  CHECK(contact_shadow_at(s, {0.0f, 0.1f}) == 0.0f);

  characters = {leg(glm::vec4(1.0f, 1.0f, 1.0f, 0.3f))};
  build_contact_shadows(characters, s);
  CHECK(s.segments.empty());

  // Parents out of range or negative (the root, hidden helpers) are skipped.
  const std::vector<int> odd_parents = {-1, -2, 7, 2};
  CharacterDraw odd = leg();
  odd.parents = odd_parents;
  characters = {odd};
  build_contact_shadows(characters, s);
  CHECK(s.segments.size() == 1);
}

TEST_CASE("A joint on the floor (a zero-length bone) shadows a disc", "[contact_shadows]") {
  const std::vector<glm::vec3> points = {{1.0f, 0.0f, 1.0f}, {1.0f, 0.0f, 1.0f}};
  const std::vector<int> parents = {-1, 0};
  CharacterDraw d;
  d.world_positions = points;
  d.parents = parents;
  ContactShadows s;
  const std::vector<CharacterDraw> characters = {d};
  build_contact_shadows(characters, s);
  REQUIRE(s.segments.size() == 1);
  CHECK(s.segments[0].params.x == 0.0f);
  CHECK(contact_shadow_at(s, {1.0f, 1.0f}) == Approx(1.0f));
  CHECK(contact_shadow_at(s, {1.04f, 1.0f}) == Approx(contact_shadow_at(s, {1.0f, 0.96f})));
}

TEST_CASE("Contact shadows stop at the shader's limit", "[contact_shadows]") {
  std::vector<glm::vec3> chain;
  std::vector<int> parents;
  for (int j = 0; j < 2 * kMaxShadowSegments; ++j) {
    chain.emplace_back(0.01f * static_cast<float>(j), 0.0f, 0.0f);
    parents.push_back(j - 1);
  }
  CharacterDraw d;
  d.world_positions = chain;
  d.parents = parents;
  ContactShadows s;
  const std::vector<CharacterDraw> characters = {d};
  build_contact_shadows(characters, s);
  CHECK(s.segments.size() == static_cast<size_t>(kMaxShadowSegments));
}
