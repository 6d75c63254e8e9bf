#version 330 core
// A neutral "clay" look: warm grey albedo, a soft key light from the upper left, a dim
// fill from the right and a faint rim, so form reads without distracting highlights.
// A scalar overlay replaces the albedo through a colour-map texture, with optional
// isolines drawn at even steps of the normalised range.
in vec3 v_position_view;
in vec3 v_normal_view;
in float v_scalar;
in vec3 v_color;

uniform vec3 u_albedo;
uniform int u_use_scalar;
uniform vec2 u_scalar_range;  // values mapped to the colour map's ends
uniform sampler2D u_colormap;
uniform float u_isolines;     // number of isoline intervals across the range; 0 = none
uniform int u_lit;            // 0: the overlay's colours exactly, no shading (colour picking, tests)

out vec4 frag_color;

float wrap_diffuse(vec3 n, vec3 l, float wrap) {
  return max((dot(n, l) + wrap) / (1.0 + wrap), 0.0);
}

void main() {
  vec3 n = normalize(v_normal_view);
  if (!gl_FrontFacing) n = -n;  // inner mouth and lids seen from behind
  vec3 v = normalize(-v_position_view);

  vec3 key = normalize(vec3(-0.45, 0.55, 0.70));
  vec3 fill = normalize(vec3(0.65, 0.05, 0.75));
  float diffuse = 0.78 * wrap_diffuse(n, key, 0.25) + 0.30 * wrap_diffuse(n, fill, 0.5);
  float rim = 0.12 * pow(1.0 - max(dot(n, v), 0.0), 3.0);
  vec3 h = normalize(key + v);
  float specular = 0.06 * pow(max(dot(n, h), 0.0), 24.0);

  vec3 base = v_color.r < 0.0 ? u_albedo : v_color;
  float t = 0.0;
  if (u_use_scalar != 0) {
    float span = max(u_scalar_range.y - u_scalar_range.x, 1e-30);
    t = clamp((v_scalar - u_scalar_range.x) / span, 0.0, 1.0);
    base = texture(u_colormap, vec2(t, 0.5)).rgb;
  }
  vec3 color = base * (0.16 + diffuse) + vec3(specular + rim);
  if (u_use_scalar != 0) {
    // Overlays stay readable: less shading contrast than clay.
    color = u_lit != 0 ? mix(base, color, 0.55) : base;
    if (u_isolines > 0.0) {
      float f = t * u_isolines;
      float d = abs(fract(f - 0.5) - 0.5) / max(fwidth(f), 1e-6);
      color *= mix(0.35, 1.0, clamp(d - 0.5, 0.0, 1.0));
    }
  }
  frag_color = vec4(color, 1.0);
}
