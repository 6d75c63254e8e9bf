#version 330 core
uniform vec4 u_color;
uniform int u_round_points;

out vec4 frag_color;

void main() {
  if (u_round_points != 0) {
    vec2 c = gl_PointCoord * 2.0 - 1.0;
    if (dot(c, c) > 1.0) discard;
  }
  frag_color = u_color;
}
