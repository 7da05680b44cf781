#version 330 core
// One capsule per instance, built from a unit sphere: vertices of the upper half go to the
// bone's end, those of the lower half to its start, so a joint (start == end) is a sphere.
layout(location = 0) in vec3 a_position;  // unit sphere, y is the capsule axis
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec3 i_start;     // metres, world
layout(location = 3) in vec3 i_end;       // metres, world
layout(location = 4) in float i_radius;   // metres
layout(location = 5) in vec4 i_color;     // linear RGB, alpha

uniform mat4 u_view_projection;

out vec3 v_world;
out vec3 v_normal;
out vec4 v_color;

void main() {
  vec3 axis = i_end - i_start;
  float len = length(axis);
  vec3 y = len > 1e-6 ? axis / len : vec3(0.0, 1.0, 0.0);
  vec3 helper = abs(y.y) < 0.99 ? vec3(0.0, 1.0, 0.0) : vec3(1.0, 0.0, 0.0);
  vec3 x = normalize(cross(helper, y));
  vec3 z = cross(x, y);
  mat3 basis = mat3(x, y, z);
  vec3 centre = a_position.y >= 0.0 ? i_end : i_start;
  v_world = centre + basis * (a_position * i_radius);
  v_normal = basis * a_normal;
  v_color = i_color;
  gl_Position = u_view_projection * vec4(v_world, 1.0);
}
