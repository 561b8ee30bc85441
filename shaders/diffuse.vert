#version 450 core
// The water style's spray, foam and bubbles as point sprites (render/water_renderer.cpp). One
// vertex = x, y, z and kind + life (the integer part the kind: 0 spray, 1 foam, 2 bubble; the
// fraction what is left of its lifetime, 0 to 1). Foam and spray are drawn over the surface;
// bubbles, under it, are left out.
layout(location = 0) in vec4 a_position_kind;

uniform mat4 u_view;
uniform mat4 u_proj;
uniform float u_radius;
uniform float u_viewport_height;

out vec3 v_center_view;
out float v_opacity;

void main() {
  float kind = floor(a_position_kind.w);
  float life = a_position_kind.w - kind;
  vec4 p = u_view * vec4(a_position_kind.xyz, 1.0);
  v_center_view = p.xyz;
  // Fade out over the last third of a life; spray a little fainter than foam.
  v_opacity = kind > 1.5 ? 0.0 : clamp(life * 3.0, 0.0, 1.0) * (kind < 0.5 ? 0.7 : 0.9);
  gl_Position = kind > 1.5 ? vec4(2.0, 2.0, 2.0, 1.0) : u_proj * p;  // bubbles: off the screen
  float w = max(gl_Position.w, 1e-6);
  gl_PointSize = clamp(2.0 * u_radius * u_proj[1][1] * u_viewport_height / w + 1.0, 1.0, 64.0);
}
