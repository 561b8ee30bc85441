#version 450 core
// The water style's sphere passes as one compute pass (render.water_splat = "compute";
// render/water_splat.h): one invocation a particle walks the pixels of its sphere's projection
// (sphere_pixel_bounds, shaders/sphere_bounds.glsl, included before this: the box the sprites
// of points.vert hold), and for each pixel whose view ray meets the sphere, as the sprite
// passes (water_depth.frag, water_thickness.frag) do,
//   - keeps the nearest hit's view-space depth, as the depth pass's depth test does, by an
//     atomic minimum on the float's bits (a positive float orders as its bits do), where the hit
//     lies in front of the background (u_scene_depth);
//   - adds the ray's chord inside the sphere to the thickness, as the thickness pass's additive
//     blending does, in fixed point (u_thickness_scale units a metre: an integer sum does not
//     depend on the order of the additions, so the image is the same bits every time), where the
//     sphere's centre lies in front of the background.
// With u_pass = 1 it runs again over the same pixels for the water's speed tint: the speed of
// the particle whose hit is the kept depth (the largest, where two hits tie).
// Runs on the compute units, not the raster pipeline, which some data-centre GPUs have little of.
layout(local_size_x = 64) in;

layout(std430, binding = 0) readonly buffer Particles { vec4 position_speed[]; };
layout(r32ui, binding = 0) uniform coherent uimage2D u_depth_bits;
layout(r32ui, binding = 1) uniform uimage2D u_thickness_fixed;
layout(r32ui, binding = 2) uniform uimage2D u_speed_bits;

uniform sampler2D u_scene_depth;  // the background's depth buffer, window depth in [0, 1]
uniform mat4 u_view;
uniform mat4 u_proj;
uniform float u_radius;
uniform vec2 u_viewport;
uniform uint u_first;  // the first particle of this dispatch (one holds at most 65535 groups)
uniform uint u_count;
uniform float u_fill_inverse;     // as water_thickness.frag's
uniform float u_thickness_scale;  // fixed-point units a metre
uniform int u_pass;               // 0: depth and thickness, 1: speed

float window_depth(vec3 view_point) {
  vec4 clip = u_proj * vec4(view_point, 1.0);
  return clip.z / clip.w * 0.5 + 0.5;
}

void main() {
  uint i = u_first + gl_GlobalInvocationID.x;
  if (i >= u_count) return;
  vec4 ps = position_speed[i];
  vec3 c = (u_view * vec4(ps.xyz, 1.0)).xyz;
  vec4 clip = u_proj * vec4(c, 1.0);
  if (clip.w <= 1e-6) return;  // behind the camera: the raster pipeline clips it too
  vec4 box = clamp(sphere_pixel_bounds(c, u_radius, u_proj, u_viewport), vec4(-1.0), u_viewport.xyxy + 1.0);
  // The pixels whose centres lie in the box.
  ivec2 lo = max(ivec2(ceil(box.xy - 0.5)), ivec2(0));
  ivec2 hi = min(ivec2(floor(box.zw - 0.5)), ivec2(u_viewport) - 1);
  float centre_depth = window_depth(c);
  if (centre_depth < 0.0) return;  // in front of the near plane: clipped, as a point is by its centre
  float r2 = u_radius * u_radius;
  uint speed = floatBitsToUint(max(ps.w, 0.0));
  for (int y = lo.y; y <= hi.y; ++y) {
    for (int x = lo.x; x <= hi.x; ++x) {
      vec2 ndc = (vec2(x, y) + 0.5) / u_viewport * 2.0 - 1.0;
      vec3 d = normalize(vec3(ndc.x / u_proj[0][0], ndc.y / u_proj[1][1], -1.0));
      float b = dot(d, c);
      vec3 e = c - b * d;  // the ray's nearest approach to the centre (points.frag says why)
      float disc = r2 - dot(e, e);
      if (disc < 0.0) continue;
      ivec2 px = ivec2(x, y);
      float scene = texelFetch(u_scene_depth, px, 0).r;
      float t = b - sqrt(disc);
      bool depth_hit = t > 0.0 && window_depth(t * d) < scene;
      uint bits = floatBitsToUint(-(t * d).z);
      if (u_pass == 0) {
        if (depth_hit) imageAtomicMin(u_depth_bits, px, bits);
        if (centre_depth < scene)
          imageAtomicAdd(u_thickness_fixed, px, uint(2.0 * sqrt(disc) * u_fill_inverse * u_thickness_scale + 0.5));
      } else if (depth_hit && imageLoad(u_depth_bits, px).r == bits) {
        imageAtomicMax(u_speed_bits, px, speed);
      }
    }
  }
}
