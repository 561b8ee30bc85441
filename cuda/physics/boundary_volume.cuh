// Akinci et al. 2012 boundary volumes: V_b = 1 / sum_k W(x_b - x_k) over boundary particles
// (k = b included), so that unevenly sampled walls weigh the same per area.
#pragma once

#include "cuda/core/host_device.cuh"
#include "cuda/physics/grid_cell.cuh"
#include "cuda/physics/sph_kernel.cuh"

#include <cstdint>

namespace dfpbf {

DFPBF_HD inline float boundary_volume(uint32_t b, GridView boundary, SphKernel kernel) {
  const Vec3 xb = boundary.x[b];
  float sum = 0.0f;
  for_each_point_near(boundary, xb, kernel.h2, [&](uint32_t k) {
    sum += kernel.w(length_squared(xb - boundary.x[k]));
  });
  return 1.0f / sum;
}

}  // namespace dfpbf
