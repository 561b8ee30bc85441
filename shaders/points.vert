#version 450 core
// Particles as GL_POINTS: one sprite a particle, large enough to hold its sphere's silhouette;
// points.frag intersects the view ray with the sphere. One vertex = 4 floats (x, y, z, speed),
// the layout CUDA writes into the buffer directly (cuda/render_attributes.cu). Colour from the
// speed through the ramp of render/colour_map.cpp,
// t = sqrt(clamp((speed - speed_min) / (speed_max - speed_min), 0, 1)), or one fixed colour
// for body particles (u_fixed_colour_on). The sprite is the square about the centre's image
// that holds the sphere's whole projection (sphere_pixel_bounds, shaders/sphere_bounds.glsl,
// included before this).
layout(location = 0) in vec4 a_position_speed;

uniform mat4 u_view;
uniform mat4 u_proj;
uniform float u_radius;
uniform vec2 u_viewport;
uniform float u_speed_min;
uniform float u_speed_max;
uniform vec3 u_stops[4];
uniform bool u_fixed_colour_on;
uniform vec3 u_fixed_colour;
// The water style's depth pass sets it: the sprite drawn at its sphere's nearest depth, c.z + r,
// on the ray through its centre (the same place on the screen), so that every depth its fragment
// shader writes lies behind the sprite's and it may declare depth_greater, which lets the depth
// test reject hidden spheres before their fragments run. Off (the default): at the centre. A
// sphere within its radius of the camera keeps its centre (the shift would pass the eye); its
// depths may then break depth_greater, which only the camera inside the water would show.
uniform bool u_sprite_at_front;

out vec3 v_center_view;
out vec3 v_colour;
out float v_speed;  // for the water style's depth pass (water_depth.frag)

vec3 ramp(float speed) {
  float span = u_speed_max - u_speed_min;
  float t = (span > 0.0 && speed > u_speed_min) ? sqrt(min((speed - u_speed_min) / span, 1.0)) : 0.0;
  float u = t * 3.0;
  int i = min(int(u), 2);
  return mix(u_stops[i], u_stops[i + 1], u - float(i));
}

void main() {
  vec4 p = u_view * vec4(a_position_speed.xyz, 1.0);
  v_center_view = p.xyz;
  v_speed = a_position_speed.w;
  v_colour = u_fixed_colour_on ? u_fixed_colour : ramp(a_position_speed.w);
  vec3 q = p.xyz;
  if (u_sprite_at_front && p.z < -u_radius) q *= (p.z + u_radius) / p.z;
  gl_Position = u_proj * vec4(q, 1.0);
  // Twice the farthest side of the sphere's box from the centre's image, and a pixel of margin.
  vec4 box = sphere_pixel_bounds(p.xyz, u_radius, u_proj, u_viewport);
  vec2 centre = (p.xy / -p.z * vec2(u_proj[0][0], u_proj[1][1]) * 0.5 + 0.5) * u_viewport;
  vec2 reach = max(centre - box.xy, box.zw - centre);
  gl_PointSize = p.z < 0.0 ? clamp(2.0 * max(reach.x, reach.y) + 2.0, 1.0, 511.0) : 1.0;
}
