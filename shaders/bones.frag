#version 330 core
// Hemisphere ambient, one key light and a rim term: readable shapes on software GL.
in vec3 v_world;
in vec3 v_normal;
in vec4 v_color;

uniform vec3 u_light_dir;   // towards the light, world, unit
uniform vec3 u_camera_pos;  // world

out vec4 frag_color;

void main() {
  vec3 n = normalize(v_normal);
  vec3 view = normalize(u_camera_pos - v_world);
  float key = max(dot(n, u_light_dir), 0.0);
  float sky = 0.5 + 0.5 * n.y;
  float r = 1.0 - max(dot(n, view), 0.0);
  float rim = r * r * r;
  vec3 h = normalize(u_light_dir + view);
  // s^32 by squaring: pow is an exp and a log per pixel on software GL.
  float s = max(dot(n, h), 0.0);
  s *= s;
  s *= s;
  s *= s;
  s *= s;
  s *= s;
  float spec = 0.25 * s;
  vec3 base = v_color.rgb;
  vec3 color = base * (0.25 + 0.2 * sky + 0.65 * key) + vec3(spec) + 0.15 * rim * vec3(1.0);
  frag_color = vec4(color, v_color.a);
}
