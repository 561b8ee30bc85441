#version 450 core
// One direction of the water style's depth smoothing: a separable bilateral filter over the
// view-space depths of the first pass (render/water_renderer.cpp runs it across, then down,
// u_passes times). Its spatial radius is u_filter_radius metres at the pixel's own depth, so
// a near surface is smoothed over as many particles as a far one; its range weight keeps
// only neighbours within about u_depth_range metres of the pixel's depth, so that a splash in
// front of the surface, or the surface in front of the floor, keeps its silhouette (the
// narrow range of Truong & Yuksel 2018; the bilateral form of van der Laan et al. 2009).
// Pixels without water (depth >= u_no_water) stay without, and never count as neighbours.
in vec2 v_uv;

uniform sampler2D u_depth;
uniform vec2 u_step;           // one texel along the filter's direction, in uv
uniform float u_filter_radius; // m
uniform float u_depth_range;   // m
uniform float u_pixels_per_m;  // at distance 1 m: proj[1][1] * height / 2
uniform int u_max_radius_px;
uniform float u_no_water;

out float frag_depth;

void main() {
  float z = texture(u_depth, v_uv).r;
  if (z >= u_no_water) {
    frag_depth = z;
    return;
  }
  int radius = clamp(int(u_filter_radius * u_pixels_per_m / z + 0.5), 1, u_max_radius_px);
  float sigma = max(float(radius) * 0.5, 0.5);
  float inv_two_sigma2 = 1.0 / (2.0 * sigma * sigma);
  float inv_two_range2 = 1.0 / (2.0 * u_depth_range * u_depth_range);
  float sum = z;
  float weight = 1.0;
  for (int k = 1; k <= radius; ++k) {
    float g = exp(-float(k * k) * inv_two_sigma2);
    for (int side = -1; side <= 1; side += 2) {
      float zk = texture(u_depth, v_uv + float(side * k) * u_step).r;
      if (zk >= u_no_water) continue;
      float dz = zk - z;
      if (abs(dz) > 3.0 * u_depth_range) continue;
      float w = g * exp(-dz * dz * inv_two_range2);
      sum += w * zk;
      weight += w;
    }
  }
  frag_depth = sum / weight;
}
