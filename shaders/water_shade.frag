// The water style's last pass (render/water_renderer.cpp prepends the version line and
// sky.glsl): the smoothed depth gives each water pixel its view-space position and normal
// (the smaller of the two one-sided differences on each axis, so a normal at a silhouette
// does not mix the water with what lies behind it); the surface reflects the sky with
// Schlick's Fresnel factor (F0 = 0.02, air to water), refracts the scene behind it (the
// background texture, displaced along the normal) and absorbs along the thickness towards the
// sea colour (Beer-Lambert: transmittance exp(-sigma t) a channel), with a sun highlight.
// Pixels without water show the background as it was drawn. u_debug_view picks a term
// instead (tests/test_render_water.cpp): 1 Fresnel, 2 the normal, 3 thickness, 4 the
// smoothed depth.
in vec2 v_uv;

uniform sampler2D u_scene_colour;
uniform sampler2D u_scene_depth;   // the depth buffer after the water's depth pass
uniform sampler2D u_water_depth;   // smoothed view-space depth, m
uniform sampler2D u_thickness;     // m
uniform mat4 u_proj;
uniform mat3 u_view_to_world;
uniform vec2 u_texel;
uniform float u_no_water;
uniform vec3 u_sea_colour;
uniform vec3 u_absorption;         // sigma, 1/m a channel
uniform float u_refraction;        // uv displacement per unit of normal and metre of water
uniform int u_debug_view;
// render.water_speed_tint: the water takes the particle style's speed colours (the nearest
// particle's speed, from the depth pass) instead of the sea colour.
uniform sampler2D u_raw_depth;     // r: unsmoothed depth, g: speed, m/s
uniform bool u_speed_tint;
uniform float u_speed_min;
uniform float u_speed_max;
uniform vec3 u_stops[4];

vec3 speed_ramp(float speed) {
  float span = u_speed_max - u_speed_min;
  float t = (span > 0.0 && speed > u_speed_min) ? sqrt(min((speed - u_speed_min) / span, 1.0)) : 0.0;
  float u = t * 3.0;
  int i = min(int(u), 2);
  return mix(u_stops[i], u_stops[i + 1], u - float(i));
}

out vec4 frag_colour;

vec3 view_position(vec2 uv, float z) {
  vec2 ndc = uv * 2.0 - 1.0;
  return vec3(ndc.x / u_proj[0][0] * z, ndc.y / u_proj[1][1] * z, -z);
}

// The one-sided difference towards the neighbour of nearer depth (or the only one with water).
vec3 side_difference(vec3 p, vec2 uv, vec2 step_uv) {
  float za = texture(u_water_depth, uv + step_uv).r;
  float zb = texture(u_water_depth, uv - step_uv).r;
  vec3 a = view_position(uv + step_uv, za) - p;
  vec3 b = p - view_position(uv - step_uv, zb);
  bool use_a = za < u_no_water && (zb >= u_no_water || abs(a.z) < abs(b.z));
  if (use_a) return a;
  if (zb < u_no_water) return b;
  return vec3(step_uv, 0.0);
}

void main() {
  float z = texture(u_water_depth, v_uv).r;
  gl_FragDepth = texture(u_scene_depth, v_uv).r;
  vec3 behind = texture(u_scene_colour, v_uv).rgb;
  if (z >= u_no_water) {
    frag_colour = vec4(u_debug_view == 0 ? behind : vec3(0.0), 1.0);
    return;
  }
  vec3 p = view_position(v_uv, z);
  vec3 dx = side_difference(p, v_uv, vec2(u_texel.x, 0.0));
  vec3 dy = side_difference(p, v_uv, vec2(0.0, u_texel.y));
  vec3 n = normalize(cross(dx, dy));
  vec3 v = normalize(-p);
  if (dot(n, v) < 0.0) n = -n;
  float cos_v = clamp(dot(n, v), 0.0, 1.0);
  float fresnel = 0.02 + 0.98 * pow(1.0 - cos_v, 5.0);
  float thickness = texture(u_thickness, v_uv).r;

  vec3 r_world = normalize(u_view_to_world * reflect(-v, n));
  vec3 reflected = sky_colour(r_world);
  vec2 refract_uv = clamp(v_uv - n.xy * u_refraction * min(thickness, 1.0), vec2(0.0), vec2(1.0));
  vec3 seen = texture(u_scene_colour, refract_uv).rgb;
  vec3 transmittance = exp(-u_absorption * thickness);
  vec3 base = u_speed_tint ? speed_ramp(texture(u_raw_depth, v_uv).g) : u_sea_colour;
  vec3 refracted = seen * transmittance + base * (1.0 - transmittance);
  if (u_speed_tint) refracted = mix(refracted, base, 0.35);  // thin water shows its speed too
  vec3 colour = mix(refracted, reflected, fresnel);
  vec3 n_world = u_view_to_world * n;
  vec3 h = normalize(u_sun + u_view_to_world * v);
  colour += vec3(1.0, 0.95, 0.85) * pow(max(dot(n_world, h), 0.0), 300.0) * 1.5;

  if (u_debug_view == 1) colour = vec3(fresnel);
  else if (u_debug_view == 2) colour = n * 0.5 + 0.5;
  else if (u_debug_view == 3) colour = vec3(thickness);
  else if (u_debug_view == 4) colour = vec3(z);
  frag_colour = vec4(colour, 1.0);
}
