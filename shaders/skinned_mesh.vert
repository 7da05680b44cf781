#version 330 core
// Linear blend skinning (glTF 2.0, 3.7.3): four joints and weights per vertex; the skinning
// matrices (world * inverse bind, metres) sit in a texture buffer, one column per RGBA32F
// texel, so rigs of any size fit. render/skinned_mesh_renderer.h has the CPU side and
// core/motion/skinned_mesh.h the CPU twin, skin_position().
layout(location = 0) in vec3 a_position;  // bind space, metres
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec2 a_uv;
layout(location = 3) in uvec4 a_joints;   // skin joint indices
layout(location = 4) in vec4 a_weights;   // sum to 1

uniform samplerBuffer u_skinning;
uniform mat4 u_view_projection;

out vec3 v_world;
out vec3 v_normal;
out vec2 v_uv;

mat4 skinning_matrix(uint joint) {
  int base = int(joint) * 4;
  return mat4(texelFetch(u_skinning, base), texelFetch(u_skinning, base + 1),
              texelFetch(u_skinning, base + 2), texelFetch(u_skinning, base + 3));
}

void main() {
  // Joints of zero weight are skipped: most vertices have one or two influences.
  mat4 skin = a_weights.x * skinning_matrix(a_joints.x);
  if (a_weights.y > 0.0) skin += a_weights.y * skinning_matrix(a_joints.y);
  if (a_weights.z > 0.0) skin += a_weights.z * skinning_matrix(a_joints.z);
  if (a_weights.w > 0.0) skin += a_weights.w * skinning_matrix(a_joints.w);
  vec4 world = skin * vec4(a_position, 1.0);
  v_world = world.xyz;
  v_normal = mat3(skin) * a_normal;
  v_uv = a_uv;
  gl_Position = u_view_projection * world;
}
