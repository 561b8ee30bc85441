// The divergence-free velocity constraint of section 2.4: C^v_i = sum_j V v_ij . grad W_ij
// (eq. 14, the density change rate over rho0). Its lambda (eq. 19) reuses alpha, and its
// correction (eq. 20) has the shape of eq. (12): constraint_correction() with lambda^v.
#pragma once

#include "cuda/core/host_device.cuh"
#include "cuda/core/vec3.cuh"
#include "cuda/physics/neighbour_lanes.cuh"
#include "cuda/physics/neighbourhood.cuh"

#include <cstdint>

namespace dfpbf {

// v_ib = v_i - v_b; a resting boundary (boundary_v null, the static container) has v_b = 0.
template <class Lanes = SingleLane>
DFPBF_HD inline float velocity_divergence(uint32_t i, const Neighbourhood& nb, const Vec3* v,
                                          const Lanes& lanes = Lanes{}) {
  const Vec3 xi = nb.x[i];
  const Vec3 vi = v[i];
  float fluid = 0.0f;
  for_each_neighbour(nb.fluid, i, lanes, [&](uint32_t j) {
    const Vec3 xij = xi - nb.x[j];
    fluid += dot(vi - v[j], nb.kernel.grad(xij, length_squared(xij)));
  });
  float boundary = 0.0f;
  for_each_neighbour(nb.boundary, i, lanes, [&](uint32_t b) {
    const Vec3 xib = xi - nb.boundary_x[b];
    const Vec3 vib = nb.boundary_v ? vi - nb.boundary_v[b] : vi;
    boundary += nb.boundary_volume[b] * dot(vib, nb.kernel.grad(xib, length_squared(xib)));
  });
  return nb.volume * lanes.sum(fluid) + lanes.sum(boundary);
}

}  // namespace dfpbf
