#version 330 core
// The character's own colours: base colour factor times the base-colour texture (sRGB
// texels in a plain RGBA8 texture, decoded here with a square, the inverse of the output's
// sqrt; render/skinned_mesh_renderer.cpp says why), lit like the capsules (hemisphere ambient, one
// key light, a little specular) in linear light and written as sRGB, with a thin rim in the
// viewport's colour so input, stylized and reference still read apart.
in vec3 v_world;
in vec3 v_normal;
in vec2 v_uv;

uniform sampler2D u_base_color_texture;
uniform int u_has_texture;
uniform vec4 u_base_color;     // linear RGBA
uniform float u_alpha_cutoff;  // alphaMode MASK; < 0: opaque
uniform float u_opacity;       // < 1 for a ghost
uniform vec3 u_rim_color;
uniform vec3 u_light_dir;      // towards the light, world, unit
uniform vec3 u_camera_pos;     // world

out vec4 frag_color;

void main() {
  vec4 albedo = u_base_color;
  if (u_has_texture != 0) {
    vec4 texel = texture(u_base_color_texture, v_uv);
    albedo *= vec4(texel.rgb * texel.rgb, texel.a);
  }
  if (u_alpha_cutoff >= 0.0 && albedo.a < u_alpha_cutoff) discard;
  vec3 n = normalize(v_normal);
  if (!gl_FrontFacing) n = -n;  // double-sided materials
  vec3 view = normalize(u_camera_pos - v_world);
  float key = max(dot(n, u_light_dir), 0.0);
  float sky = 0.5 + 0.5 * n.y;
  float r = 1.0 - max(dot(n, view), 0.0);
  float rim = r * r * r;
  vec3 h = normalize(u_light_dir + view);
  float s = max(dot(n, h), 0.0);
  s *= s;
  s *= s;
  s *= s;
  s *= s;
  float spec = 0.12 * s;
  vec3 linear = albedo.rgb * (0.18 + 0.22 * sky + 0.75 * key) + vec3(spec) + 0.35 * rim * u_rim_color;
  // sRGB encoding, close enough for display (the exact curve costs more on software GL).
  vec3 encoded = sqrt(max(linear, vec3(0.0)));
  frag_color = vec4(encoded, u_opacity);
}
