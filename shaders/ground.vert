#version 330 core
// A square on y = 0 centred under the character; the grid itself is drawn per pixel.
layout(location = 0) in vec2 a_corner;  // [-1, 1]^2

uniform mat4 u_view_projection;
uniform vec3 u_centre;      // world, y ignored
uniform float u_half_size;  // metres

out vec3 v_world;
flat out vec4 v_shadow_ends;    // unused by the ground pass (see shadow.vert)
flat out vec4 v_shadow_params;

void main() {
  v_world = vec3(u_centre.x + a_corner.x * u_half_size, 0.0, u_centre.z + a_corner.y * u_half_size);
  v_shadow_ends = vec4(0.0);
  v_shadow_params = vec4(0.0);
  gl_Position = u_view_projection * vec4(v_world, 1.0);
}
