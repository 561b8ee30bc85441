// The least any solver iteration can cost: every particle sums W over its neighbours, found
// through the grid (27 cells, the 9 rows of 3), and does nothing else. Benchmarks only.
#pragma once

#include "cuda/core/host_device.cuh"
#include "cuda/physics/grid_cell.cuh"
#include "cuda/physics/sph_kernel.cuh"

#include <cstdint>

namespace dfpbf {

DFPBF_HD inline float bare_neighbour_sum(uint32_t i, GridView fluid, SphKernel kernel) {
  const Vec3 xi = fluid.x[i];
  float sum = 0.0f;
  for_each_point_near(fluid, xi, kernel.h2, [&](uint32_t j) { sum += kernel.w(length_squared(xi - fluid.x[j])); });
  return sum;
}

}  // namespace dfpbf
