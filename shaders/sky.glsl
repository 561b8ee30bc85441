// The sky of the water style, shared by the background (sky.frag) and the reflection of the
// water surface (water_shade.frag), so that the water reflects the sky the frame shows. World
// directions, z up (the engine's up axis). A gradient from a pale horizon to a deeper zenith,
// a darker ground below the horizon, and a sun disk with a soft glow.
uniform vec3 u_sun;          // towards the sun, world space, unit length
uniform vec3 u_sky_zenith;
uniform vec3 u_sky_horizon;
uniform vec3 u_ground;

vec3 sky_colour(vec3 d) {
  float up = d.z;
  vec3 c = up >= 0.0 ? mix(u_sky_horizon, u_sky_zenith, pow(up, 0.6)) : mix(u_sky_horizon, u_ground, min(-up * 4.0, 1.0));
  float s = max(dot(d, u_sun), 0.0);
  c += vec3(1.0, 0.95, 0.85) * (pow(s, 800.0) * 4.0 + pow(s, 12.0) * 0.12);
  return c;
}
