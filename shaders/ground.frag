#version 330 core
// Ground grid (major lines every u_grid_spacing metres, minor ones at a quarter of it, 1 m and
// 0.25 m for a human; anti-aliased with screen derivatives), faded out
// towards the square's edge over the viewport's background. Two passes share this shader:
//  - the ground pass (ground.vert) draws the floor, blended over the cleared background;
//  - the shadow pass (shadow.vert) draws one rectangle per bone near the floor and writes the
//    same floor darkened by that bone's contact shadow, with blending MIN: where shadows
//    overlap the darkest wins, so the floor gets the largest shadow (render/contact_shadows.h
//    has the formula and its CPU twin).
in vec3 v_world;
flat in vec4 v_shadow_ends;    // a.xz, b.xz
flat in vec4 v_shadow_params;  // 1/|ab|^2, 1/spread^2, strength, unused

uniform int u_shadow_pass;   // 0: ground pass, 1: shadow pass
uniform vec4 u_background;   // the viewport's clear colour (what the ground pass blends over)
uniform vec3 u_centre;
uniform float u_half_size;
uniform float u_grid_spacing;  // metres between major lines
uniform vec3 u_ground_color;
uniform vec3 u_line_color;

out vec4 frag_color;

// 1 on a line of the grid with this spacing, fading to 0 width_px pixels away; p_per_px is
// fwidth(p), shared by both grids.
float grid_line(vec2 p, vec2 p_per_px, float spacing, float width_px) {
  vec2 d = abs(fract(p / spacing - 0.5) - 0.5) * spacing / max(p_per_px, vec2(1e-5));
  return 1.0 - clamp(min(d.x, d.y) / width_px, 0.0, 1.0);
}

void main() {
  vec2 p = v_world.xz;
  vec2 p_per_px = fwidth(p);
  float major = grid_line(p, p_per_px, u_grid_spacing, 1.2);
  float minor = grid_line(p, p_per_px, 0.25 * u_grid_spacing, 0.8) * 0.35;
  vec3 color = mix(u_ground_color, u_line_color, max(major, minor));
  float edge = length(p - u_centre.xz) / u_half_size;
  float fade = 1.0 - smoothstep(0.6, 1.0, edge);
  if (u_shadow_pass == 0) {
    frag_color = vec4(color, fade);
    return;
  }

  vec2 pa = p - v_shadow_ends.xy;
  vec2 ab = v_shadow_ends.zw - v_shadow_ends.xy;
  vec2 d = pa - clamp(dot(pa, ab) * v_shadow_params.x, 0.0, 1.0) * ab;
  float q = max(1.0 - dot(d, d) * v_shadow_params.y, 0.0);
  float shadow = v_shadow_params.z * q * q;
  color *= 1.0 - 0.55 * shadow;
  // What the ground pass's blending (colour: src alpha, alpha: one) made of this pixel.
  frag_color = vec4(mix(u_background.rgb, color, fade), fade + u_background.a * (1.0 - fade));
}
