// 3D gradient (Perlin) noise for the stochastic wind field of eq. (22), written so that the CPU
// and the GPU give the same bits for the same input (docs/physics.md, "Perlin noise"):
// - the gradient of a lattice point comes from a stateless integer hash of (lattice point,
//   seed), not from a permutation table, so nothing has to be uploaded or kept in step;
// - every float operation is written out in a fixed order, and on the device with the
//   round-to-nearest intrinsics, which nvcc never fuses into an FMA (a plain a * b + c it would
//   fuse, and the GPU would then round differently from the CPU); g++ in ISO C++ mode does not
//   contract either (-ffp-contract=off is its default there).
// The gradients are Perlin's "improved noise" (2002) edge vectors with his quintic fade.
#pragma once

#include "cuda/core/host_device.cuh"
#include "cuda/core/vec3.cuh"

#include <cmath>
#include <cstdint>

namespace dfpbf {

// The largest |raw noise| of 3D improved-Perlin noise with the 12 edge gradients is 1.036354
// (tools/perlin_noise_range.py maximises it over the cell); this factor maps it into [-1, 1].
constexpr float kPerlinNormalisation = 0.96492f;

DFPBF_HD inline float mul_rn(float a, float b) {
#if defined(__CUDA_ARCH__)
  return __fmul_rn(a, b);
#else
  return a * b;
#endif
}
DFPBF_HD inline float add_rn(float a, float b) {
#if defined(__CUDA_ARCH__)
  return __fadd_rn(a, b);
#else
  return a + b;
#endif
}
DFPBF_HD inline float sub_rn(float a, float b) {
#if defined(__CUDA_ARCH__)
  return __fsub_rn(a, b);
#else
  return a - b;
#endif
}

// MurmurHash3's 32-bit finaliser: every input bit affects every output bit.
DFPBF_HD inline uint32_t hash_mix(uint32_t h) {
  h ^= h >> 16;
  h *= 0x85ebca6bu;
  h ^= h >> 13;
  h *= 0xc2b2ae35u;
  h ^= h >> 16;
  return h;
}

// The gradient index (0..11) of lattice point (ix, iy, iz) for one seed. Coordinates enter as
// their two's-complement bits, so negative lattice points are as random as positive ones.
DFPBF_HD inline uint32_t lattice_gradient_index(int32_t ix, int32_t iy, int32_t iz, uint32_t seed) {
  uint32_t h = hash_mix(seed ^ 0x9e3779b9u);
  h = hash_mix(h ^ (static_cast<uint32_t>(ix) * 0x8da6b343u));
  h = hash_mix(h ^ (static_cast<uint32_t>(iy) * 0xd8163841u));
  h = hash_mix(h ^ (static_cast<uint32_t>(iz) * 0xcb1ab31fu));
  return h % 12u;
}

// g . d for the gradient g = one of the 12 cube-edge vectors (Perlin 2002), d = (x, y, z), in the
// order (1,1,0), (-1,1,0), (1,-1,0), (-1,-1,0), (1,0,1), (-1,0,1), (1,0,-1), (-1,0,-1), (0,1,1),
// (0,-1,1), (0,1,-1), (0,-1,-1): index / 4 picks the pair of axes, bit 0 negates the first,
// bit 1 the second. Written with selects, not a switch, so that the threads of a warp (whose
// corners hash to different gradients) do not diverge; (-a) + (-b) rounds as -(a + b) does.
DFPBF_HD inline float gradient_dot(uint32_t g, float x, float y, float z) {
  float a = g < 8u ? x : y;
  float b = g < 4u ? y : z;
  a = (g & 1u) ? -a : a;
  b = (g & 2u) ? -b : b;
  return add_rn(a, b);
}

// Perlin's quintic fade 6t^5 - 15t^4 + 10t^3, as t t t (t (6 t - 15) + 10).
DFPBF_HD inline float perlin_fade(float t) {
  const float inner = add_rn(mul_rn(t, sub_rn(mul_rn(t, 6.0f), 15.0f)), 10.0f);
  return mul_rn(mul_rn(mul_rn(t, t), t), inner);
}

DFPBF_HD inline float perlin_lerp(float t, float a, float b) { return add_rn(a, mul_rn(t, sub_rn(b, a))); }

// Lattice cell of one coordinate. The clamp keeps the int conversion defined for any input
// (a particle far outside is reported by the step's checks; its noise does not matter).
DFPBF_HD inline int32_t perlin_cell(float p) {
  const float c = fminf(fmaxf(floorf(p), -1073741824.0f), 1073741824.0f);
  return static_cast<int32_t>(c);
}

// Noise at p (in lattice units: the caller divides positions by the noise's spatial scale), in
// [-1, 1]; 0 at every lattice point; continuous with continuous first and second derivatives.
DFPBF_HD inline float perlin_noise(Vec3 p, uint32_t seed) {
  const int32_t ix = perlin_cell(p.x), iy = perlin_cell(p.y), iz = perlin_cell(p.z);
  const float x = sub_rn(p.x, floorf(p.x)), y = sub_rn(p.y, floorf(p.y)), z = sub_rn(p.z, floorf(p.z));
  const float x1 = sub_rn(x, 1.0f), y1 = sub_rn(y, 1.0f), z1 = sub_rn(z, 1.0f);
  const float u = perlin_fade(x), v = perlin_fade(y), w = perlin_fade(z);
  const float n000 = gradient_dot(lattice_gradient_index(ix, iy, iz, seed), x, y, z);
  const float n100 = gradient_dot(lattice_gradient_index(ix + 1, iy, iz, seed), x1, y, z);
  const float n010 = gradient_dot(lattice_gradient_index(ix, iy + 1, iz, seed), x, y1, z);
  const float n110 = gradient_dot(lattice_gradient_index(ix + 1, iy + 1, iz, seed), x1, y1, z);
  const float n001 = gradient_dot(lattice_gradient_index(ix, iy, iz + 1, seed), x, y, z1);
  const float n101 = gradient_dot(lattice_gradient_index(ix + 1, iy, iz + 1, seed), x1, y, z1);
  const float n011 = gradient_dot(lattice_gradient_index(ix, iy + 1, iz + 1, seed), x, y1, z1);
  const float n111 = gradient_dot(lattice_gradient_index(ix + 1, iy + 1, iz + 1, seed), x1, y1, z1);
  const float nx00 = perlin_lerp(u, n000, n100), nx10 = perlin_lerp(u, n010, n110);
  const float nx01 = perlin_lerp(u, n001, n101), nx11 = perlin_lerp(u, n011, n111);
  const float nxy0 = perlin_lerp(v, nx00, nx10), nxy1 = perlin_lerp(v, nx01, nx11);
  const float n = mul_rn(perlin_lerp(w, nxy0, nxy1), kPerlinNormalisation);
  return fminf(fmaxf(n, -1.0f), 1.0f);  // rounding could pass 1 by an ulp at the maximum
}

}  // namespace dfpbf
