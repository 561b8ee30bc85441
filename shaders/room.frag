#version 450 core
// Tiles on the container's floor and walls, so that the refraction and the absorption of the
// water have something to show: a pale two-tone checker of u_tile metres with dark joints, lit
// by the sun from the inside of the box (the normal is the face's inward one).
in vec3 v_world;
in vec3 v_normal;

uniform float u_tile;
uniform vec3 u_sun;
uniform vec3 u_tile_light;
uniform vec3 u_tile_dark;

out vec4 frag_colour;

void main() {
  vec3 n = -normalize(v_normal);
  // The two coordinates in the face's plane.
  vec3 a = abs(n);
  vec2 uv = a.z > 0.5 ? v_world.xy : (a.x > 0.5 ? v_world.yz : v_world.xz);
  vec2 cell = uv / u_tile;
  vec2 f = fract(cell);
  float joint = min(min(f.x, 1.0 - f.x), min(f.y, 1.0 - f.y));
  ivec2 k = ivec2(floor(cell));
  vec3 base = ((k.x + k.y) & 1) == 0 ? u_tile_light : u_tile_dark;
  base = joint < 0.04 ? base * 0.45 : base;
  float light = 0.55 + 0.45 * max(dot(n, u_sun), 0.0);
  frag_colour = vec4(base * light, 1.0);
}
