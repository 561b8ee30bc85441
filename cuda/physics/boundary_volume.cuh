// Akinci et al. 2012 boundary volumes: V_b = 1 / sum_k W(x_b - x_k) over the boundary particles
// of b's own body (k = b included), so that unevenly sampled walls weigh the same per area, and a
// rigid body's volumes stay as it moves (docs/physics.md, "Rigid bodies").
#pragma once

#include "cuda/core/host_device.cuh"
#include "cuda/physics/grid_cell.cuh"
#include "cuda/physics/sph_kernel.cuh"

#include <cstdint>

namespace dfpbf {

// body: the body id of each boundary particle.
DFPBF_HD inline float boundary_volume(uint32_t b, GridView boundary, const uint32_t* body, SphKernel kernel) {
  const Vec3 xb = boundary.x[b];
  const uint32_t own = body[b];
  float sum = 0.0f;
  for_each_point_near(boundary, xb, kernel.h2, [&](uint32_t k) {
    if (body[k] == own) sum += kernel.w(length_squared(xb - boundary.x[k]));
  });
  return 1.0f / sum;
}

}  // namespace dfpbf
