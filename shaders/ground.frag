#version 330 core
// Ground grid (1 m lines, 0.25 m minor lines, anti-aliased with screen derivatives) and a soft
// contact shadow: each bone, projected straight down, darkens the floor by its distance.
in vec3 v_world;

const int kMaxSegments = 96;
uniform int u_num_segments;
uniform vec4 u_segments[2 * kMaxSegments];  // (start.xyz, radius), (end.xyz, unused)
uniform vec3 u_centre;
uniform float u_half_size;
uniform vec3 u_ground_color;
uniform vec3 u_line_color;
uniform vec3 u_shadow_bounds;  // xz centre and radius of every segment's shadow, metres

out vec4 frag_color;

float grid_line(vec2 p, float spacing, float width_px) {
  vec2 q = p / spacing;
  vec2 d = abs(fract(q - 0.5) - 0.5) / max(fwidth(q), vec2(1e-5));
  return 1.0 - clamp(min(d.x, d.y) / width_px, 0.0, 1.0);
}

float segment_distance(vec2 p, vec2 a, vec2 b) {
  vec2 ab = b - a;
  float t = clamp(dot(p - a, ab) / max(dot(ab, ab), 1e-8), 0.0, 1.0);
  return length(p - (a + t * ab));
}

void main() {
  vec2 p = v_world.xz;
  float major = grid_line(p, 1.0, 1.2);
  float minor = grid_line(p, 0.25, 0.8) * 0.35;
  vec3 color = mix(u_ground_color, u_line_color, max(major, minor));

  float shadow = 0.0;
  // Most of the floor is far from any bone: skip the loop there (it dominates on software GL).
  int count = length(p - u_shadow_bounds.xy) < u_shadow_bounds.z ? u_num_segments : 0;
  for (int i = 0; i < count; ++i) {
    vec4 a = u_segments[2 * i];
    vec4 b = u_segments[2 * i + 1];
    float height = max(min(a.y, b.y), 0.0);
    float d = segment_distance(p, a.xz, b.xz);
    float spread = a.w + 0.05 + 0.25 * height;
    float s = (1.0 - smoothstep(0.0, spread, d)) * (1.0 - smoothstep(0.0, 1.2, height));
    shadow = max(shadow, s);
  }
  color *= 1.0 - 0.55 * shadow;

  float edge = length(p - u_centre.xz) / u_half_size;
  float fade = 1.0 - smoothstep(0.6, 1.0, edge);
  frag_color = vec4(color, fade);
}
