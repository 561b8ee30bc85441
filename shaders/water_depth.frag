#version 450 core
// The water style's first pass: each particle a sphere of radius u_radius (render/water_look.h:
// a little larger than the particle, so that a resting lattice closes into one sheet), the
// view-space distance of its front surface written to an R32F target and its depth to the
// depth buffer, so that the nearest sphere wins (van der Laan et al. 2009, section 3.1); beside
// it the particle's speed, for render.water_speed_tint.
in vec3 v_center_view;
in vec3 v_colour;
in float v_speed;

uniform mat4 u_proj;
uniform float u_radius;
uniform vec2 u_viewport;

out vec2 frag_depth_speed;
// The sprite stands at the sphere's nearest depth (points.vert, u_sprite_at_front), so the hit
// is never in front of it: the depth test may run before this shader.
layout(depth_greater) out float gl_FragDepth;

void main() {
  vec2 ndc = gl_FragCoord.xy / u_viewport * 2.0 - 1.0;
  vec3 d = normalize(vec3(ndc.x / u_proj[0][0], ndc.y / u_proj[1][1], -1.0));
  vec3 c = v_center_view;
  float b = dot(d, c);
  vec3 e = c - b * d;  // the ray's nearest approach to the centre (points.frag says why)
  float disc = u_radius * u_radius - dot(e, e);
  if (disc < 0.0) discard;
  float t = b - sqrt(disc);
  if (t <= 0.0) discard;
  vec3 hit = t * d;
  frag_depth_speed = vec2(-hit.z, v_speed);
  vec4 clip = u_proj * vec4(hit, 1.0);
  gl_FragDepth = clip.z / clip.w * 0.5 + 0.5;
}
