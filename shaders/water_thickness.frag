#version 450 core
// The water style's thickness pass: the length of the view ray inside each particle's sphere,
// summed over all particles in front of the scene behind (additive blending, depth test
// against the scene, no depth write). The sum over spheres of radius u_radius at the particle
// spacing s is the water's thickness times the spheres' share of the volume, which
// u_fill_inverse (s^3 / (4/3 pi u_radius^3)) takes out, so the result is metres of water.
in vec3 v_center_view;
in vec3 v_colour;
in float v_speed;

uniform mat4 u_proj;
uniform float u_radius;
uniform vec2 u_viewport;
uniform float u_fill_inverse;

out float frag_thickness;

void main() {
  vec2 ndc = gl_FragCoord.xy / u_viewport * 2.0 - 1.0;
  vec3 d = normalize(vec3(ndc.x / u_proj[0][0], ndc.y / u_proj[1][1], -1.0));
  vec3 c = v_center_view;
  float b = dot(d, c);
  vec3 e = c - b * d;  // the ray's nearest approach to the centre (points.frag says why)
  float disc = u_radius * u_radius - dot(e, e);
  if (disc < 0.0) discard;
  // The depth test is against the sphere's centre (gl_FragCoord.z of the sprite): a sphere
  // half behind a wall adds its whole chord; at the particle scale this does not show.
  frag_thickness = 2.0 * sqrt(disc) * u_fill_inverse;
}
