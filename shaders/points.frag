#version 450 core
// A lit sphere impostor: the view ray through this pixel meets the particle's sphere (or the
// fragment is discarded); the hit point gives the normal and the depth (gl_FragDepth): the
// sphere's own depth at this pixel, so that a sprite meets a mesh (mesh.frag) or another sprite
// where their surfaces cross, not where the sprite's flat square would.
in vec3 v_center_view;
in vec3 v_colour;

uniform mat4 u_proj;
uniform float u_radius;
uniform vec2 u_viewport;
uniform vec3 u_light;  // towards the light, view space (render/lighting.h)

out vec4 frag_colour;

void main() {
  // The view-space direction of this pixel's ray (symmetric perspective, camera at the origin).
  vec2 ndc = gl_FragCoord.xy / u_viewport * 2.0 - 1.0;
  vec3 d = normalize(vec3(ndc.x / u_proj[0][0], ndc.y / u_proj[1][1], -1.0));
  vec3 c = v_center_view;
  float b = dot(d, c);
  // r^2 less the ray's squared distance from the centre: b^2 - (|c|^2 - r^2) in a form that
  // does not cancel two numbers of the distance's size (which loses a millimetre at 2 m).
  vec3 e = c - b * d;
  float disc = u_radius * u_radius - dot(e, e);
  if (disc < 0.0) discard;
  float t = b - sqrt(disc);
  if (t <= 0.0) discard;
  vec3 hit = t * d;
  vec3 n = (hit - c) / u_radius;

  vec3 light = normalize(u_light);
  float diffuse = max(dot(n, light), 0.0);
  vec3 h = normalize(light - d);
  float specular = pow(max(dot(n, h), 0.0), 64.0);
  frag_colour = vec4(v_colour * (0.3 + 0.7 * diffuse) + vec3(0.2 * specular), 1.0);

  vec4 clip = u_proj * vec4(hit, 1.0);
  gl_FragDepth = clip.z / clip.w * 0.5 + 0.5;
}
