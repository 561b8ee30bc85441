#version 450 core
// Lambert with ambient and a soft specular, with points.frag's light (u_light, view space) and
// coefficients, so that a body's mesh is lit like the sprites beside it.
in vec3 v_position_view;
in vec3 v_normal_view;

uniform vec3 u_colour;
uniform vec3 u_light;

out vec4 frag_colour;

void main() {
  vec3 n = normalize(v_normal_view);
  if (!gl_FrontFacing) n = -n;  // the inside of an open mesh, lit as the side that faces us
  vec3 light = normalize(u_light);
  vec3 d = normalize(v_position_view);  // from the eye to this point
  float diffuse = max(dot(n, light), 0.0);
  vec3 h = normalize(light - d);
  float specular = pow(max(dot(n, h), 0.0), 64.0);
  frag_colour = vec4(u_colour * (0.3 + 0.7 * diffuse) + vec3(0.2 * specular), 1.0);
}
