#version 330 core
// One contact shadow per instance: the floor rectangle around a bone's projection, grown by
// the shadow's spread, drawn with ground.frag in its shadow pass (render/contact_shadows.h).
layout(location = 0) in vec2 a_corner;  // [-1, 1]^2: x along the bone, y across
layout(location = 1) in vec4 i_ends;    // a.xz, b.xz (metres)
layout(location = 2) in vec4 i_params;  // 1/|ab|^2, 1/spread^2, strength, unused

uniform mat4 u_view_projection;

out vec3 v_world;
flat out vec4 v_shadow_ends;
flat out vec4 v_shadow_params;

void main() {
  vec2 a = i_ends.xy, b = i_ends.zw;
  float spread = inversesqrt(i_params.y);
  vec2 ab = b - a;
  vec2 along = i_params.x > 0.0 ? ab * sqrt(i_params.x) : vec2(1.0, 0.0);
  vec2 across = vec2(-along.y, along.x);
  vec2 end = a_corner.x < 0.0 ? a - along * spread : b + along * spread;
  vec2 p = end + across * (a_corner.y * spread);
  v_world = vec3(p.x, 0.0, p.y);
  v_shadow_ends = i_ends;
  v_shadow_params = i_params;
  gl_Position = u_view_projection * vec4(v_world, 1.0);
}
