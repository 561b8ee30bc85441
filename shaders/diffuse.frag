#version 450 core
// A soft white disc a diffuse particle, alpha-blended over the shaded water. Its depth is the
// near side of a sphere of u_lift (a few particle radii) around it, so that foam lying on the
// surface wins the depth test against the water it floats on, and a wall still hides it.
in vec3 v_center_view;
in float v_opacity;

uniform mat4 u_proj;
uniform float u_lift;

out vec4 frag_colour;

void main() {
  vec2 d = gl_PointCoord * 2.0 - 1.0;
  float r2 = dot(d, d);
  if (r2 > 1.0 || v_opacity <= 0.0) discard;
  frag_colour = vec4(vec3(0.96, 0.98, 1.0), v_opacity * (1.0 - r2));
  vec4 clip = u_proj * vec4(v_center_view + vec3(0.0, 0.0, u_lift), 1.0);
  gl_FragDepth = clip.z / clip.w * 0.5 + 0.5;
}
