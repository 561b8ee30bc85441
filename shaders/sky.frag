// The water style's background (render/water_renderer.cpp prepends the version line and
// sky.glsl): the sky along each pixel's view ray.
in vec2 v_uv;

uniform mat4 u_proj;
uniform mat3 u_view_to_world;

out vec4 frag_colour;

void main() {
  vec2 ndc = v_uv * 2.0 - 1.0;
  vec3 d = normalize(vec3(ndc.x / u_proj[0][0], ndc.y / u_proj[1][1], -1.0));
  frag_colour = vec4(sky_colour(normalize(u_view_to_world * d)), 1.0);
}
