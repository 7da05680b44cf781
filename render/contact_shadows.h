// Contact shadows: every bone near the floor, projected straight down, darkens the ground by
// its distance to the bone, softer and weaker the higher the bone. Built on the CPU once per
// viewport; the renderer draws one floor rectangle per bone (shadow.vert) that ground.frag
// fills with the darkened floor, blended MIN so overlaps keep the darkest. The cost is the
// shadows' area, not (floor pixels x bones) as with a per-pixel loop over the bones, which
// was the ground's main cost on software OpenGL.
//
// At floor point p, a bone from a to b (projected to the floor) with height h = max(min(a.y,
// b.y), 0) gives strength(h) * (1 - d^2 / spread(h)^2)^2 for d < spread(h), d the distance of
// p to the segment, where strength(h) = 1 - smoothstep(0, kShadowFadeHeight_m, h) and
// spread(h) = radius + 0.05 + 0.25 h; the shadow is the largest of these. No GL here.
#pragma once

#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "render/character_draw.h"

namespace styleerd::render {

constexpr int kMaxShadowSegments = 64;       // per viewport
constexpr float kShadowFadeHeight_m = 1.2f;  // no shadow from bones this high
constexpr float kMinShadowStrength = 0.05f;  // weaker bones are left out (under 3 % darker)

struct ShadowSegment {
  glm::vec4 ends;    // a.x, a.z, b.x, b.z (metres, floor plane)
  glm::vec4 params;  // 1 / |b - a|^2 (0 for a point), 1 / spread^2, strength, unused
};

struct ContactShadows {
  std::vector<ShadowSegment> segments;
};

// The bones of the opaque characters (ghosts cast none), up to kMaxShadowSegments. Reuses
// out's storage.
void build_contact_shadows(std::span<const CharacterDraw> characters, ContactShadows& out);

// The shadow of one bone at floor point p (x, z), in [0, 1]: the CPU twin of ground.frag.
float segment_shadow_at(const ShadowSegment& segment, glm::vec2 p);
// The shadow of all bones at p: the largest of theirs.
float contact_shadow_at(const ContactShadows& shadows, glm::vec2 p);
// A corner of the floor rectangle drawn for a bone (corner in {-1, 1}^2: x along the bone, y
// across), the CPU twin of shadow.vert. The bone's shadow is zero outside it.
glm::vec2 shadow_rectangle_corner(const ShadowSegment& segment, glm::vec2 corner);

}  // namespace styleerd::render
