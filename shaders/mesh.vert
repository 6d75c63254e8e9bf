#version 330 core
// Faces: positions and smooth normals in world space, an optional per-vertex scalar and
// material colour.
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in float a_scalar;
layout(location = 3) in vec3 a_color;  // a material's colour, or r < 0 for the clay

uniform mat4 u_view;
uniform mat4 u_projection;

out vec3 v_position_view;
out vec3 v_normal_view;
out float v_scalar;
out vec3 v_color;

void main() {
  vec4 p = u_view * vec4(a_position, 1.0);
  v_position_view = p.xyz;
  v_normal_view = mat3(u_view) * a_normal;  // the view is a rigid motion
  v_scalar = a_scalar;
  v_color = a_color;
  gl_Position = u_projection * p;
}
