// Artificial viscosity, eq. (6): dv_i = dt nu 2(d+2) sum_j (m_j/rho_j) v_ij (x_ij . grad W_ij)
// / (|x_ij|^2 + 0.01 h^2), with m_j / rho_j = V rho0 / rho_j. Fluid neighbours only.
#pragma once

#include "cuda/core/host_device.cuh"
#include "cuda/core/vec3.cuh"
#include "cuda/physics/neighbour_lanes.cuh"
#include "cuda/physics/neighbourhood.cuh"

#include <cstdint>

namespace dfpbf {

// density_ratio holds rho_j / rho0 from the last density iteration.
template <class Lanes = SingleLane>
DFPBF_HD inline Vec3 viscosity_delta(uint32_t i, const Neighbourhood& nb, const Vec3* v,
                                     const float* density_ratio, float dt, float nu, const Lanes& lanes = Lanes{}) {
  const Vec3 xi = nb.x[i];
  const Vec3 vi = v[i];
  const float eps = 0.01f * nb.kernel.h2;
  Vec3 sum{0.0f, 0.0f, 0.0f};
  for_each_neighbour(nb.fluid, i, lanes, [&](uint32_t j) {
    const Vec3 xij = xi - nb.x[j];
    const float r2 = length_squared(xij);
    const float s = dot(xij, nb.kernel.grad(xij, r2)) / ((r2 + eps) * density_ratio[j]);
    sum += s * (vi - v[j]);
  });
  const float d = 3.0f;
  return (dt * nu * 2.0f * (d + 2.0f) * nb.volume) * lanes.sum(sum);
}

}  // namespace dfpbf
