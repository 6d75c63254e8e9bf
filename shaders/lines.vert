#version 330 core
// Wireframe edges and landmark points: positions only, one colour.
layout(location = 0) in vec3 a_position;

uniform mat4 u_view;
uniform mat4 u_projection;
uniform float u_point_size;
uniform float u_depth_bias;  // pulls lines and points towards the eye so they sit on the surface

void main() {
  vec4 p = u_projection * u_view * vec4(a_position, 1.0);
  p.z -= u_depth_bias * p.w;
  gl_Position = p;
  gl_PointSize = u_point_size;
}
