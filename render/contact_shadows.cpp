#include "render/contact_shadows.h"

#include <algorithm>
#include <cmath>

namespace styleerd::render {

namespace {

float shadow_strength(float height_m) {
  const float x = std::clamp(height_m / kShadowFadeHeight_m, 0.0f, 1.0f);
  return 1.0f - x * x * (3.0f - 2.0f * x);
}

}  // namespace

void build_contact_shadows(std::span<const CharacterDraw> characters, ContactShadows& out) {
  out.segments.clear();
  for (const CharacterDraw& c : characters) {
    if (c.color.a < 1.0f) continue;
    const size_t n = std::min(c.world_positions.size(), c.parents.size());
    for (size_t j = 0; j < n; ++j) {
      if (out.segments.size() >= static_cast<size_t>(kMaxShadowSegments)) break;
      const int parent = c.parents[j];
      if (parent < 0 || static_cast<size_t>(parent) >= n) continue;
      const glm::vec3 a = c.world_positions[static_cast<size_t>(parent)];
      const glm::vec3 b = c.world_positions[j];
      const float height = std::max(std::min(a.y, b.y), 0.0f);
      const float strength = shadow_strength(height);
      if (strength < kMinShadowStrength) continue;
      const float spread = c.bone_radius_m + 0.05f + 0.25f * height;
      const glm::vec2 a2(a.x, a.z), b2(b.x, b.z);
      const glm::vec2 ab = b2 - a2;
      const float length2 = glm::dot(ab, ab);
      out.segments.push_back(
          {glm::vec4(a2, b2), glm::vec4(length2 > 1e-10f ? 1.0f / length2 : 0.0f,
                                        1.0f / (spread * spread), strength, 0.0f)});
    }
  }
}

float segment_shadow_at(const ShadowSegment& s, glm::vec2 p) {
  const glm::vec2 a(s.ends.x, s.ends.y), b(s.ends.z, s.ends.w);
  const glm::vec2 pa = p - a, ab = b - a;
  const float t = std::clamp(glm::dot(pa, ab) * s.params.x, 0.0f, 1.0f);
  const glm::vec2 d = pa - t * ab;
  const float q = std::max(1.0f - glm::dot(d, d) * s.params.y, 0.0f);
  return s.params.z * q * q;
}

float contact_shadow_at(const ContactShadows& shadows, glm::vec2 p) {
  float shadow = 0.0f;
  for (const ShadowSegment& s : shadows.segments)
    shadow = std::max(shadow, segment_shadow_at(s, p));
  return shadow;
}

glm::vec2 shadow_rectangle_corner(const ShadowSegment& s, glm::vec2 corner) {
  const glm::vec2 a(s.ends.x, s.ends.y), b(s.ends.z, s.ends.w);
  const float spread = 1.0f / std::sqrt(s.params.y);
  const glm::vec2 along = s.params.x > 0.0f ? (b - a) * std::sqrt(s.params.x) : glm::vec2(1, 0);
  const glm::vec2 across(-along.y, along.x);
  const glm::vec2 end = corner.x < 0.0f ? a - along * spread : b + along * spread;
  return end + across * (corner.y * spread);
}

}  // namespace styleerd::render
