// The benchmarks' yardstick on the GPU (Backend::time_bare_neighbour_pass): the median time of a
// neighbour pass that only sums the kernel over each particle's grid cells, the floor a solver
// iteration is measured against.
#pragma once

#include "cuda/launch_per_particle.cuh"
#include "cuda/physics/grid_cell.cuh"
#include "cuda/physics/sph_kernel.cuh"

#include <cstdint>

namespace dfpbf {

// `repeats` timed launches after two warm-up ones, over n particles of `fluid`, writing `out`
// (n floats of scratch); milliseconds, by CUDA events on `stream`.
double median_bare_neighbour_pass_ms(const GridView& fluid, const SphKernel& kernel, float* out, uint32_t n,
                                     int repeats, const ParticleLauncher& launch, cudaStream_t stream);

}  // namespace dfpbf
