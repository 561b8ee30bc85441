// The CUDA backend's device memory estimate (host/engine/cuda_backend.h) and its check against
// the device's free memory before it allocates anything.
#include "engine/cuda_backend.h"

#include "cuda/core/cuda_check.cuh"
#include "cuda/core/vec3.cuh"
#include "cuda/phases/grid_phases.cuh"

#include <cuda_runtime.h>

#include <cstdint>
#include <stdexcept>

namespace dfpbf {

std::size_t cuda_backend_bytes_needed(std::size_t fluid, std::size_t boundary, std::size_t cells, bool warm_start,
                                      bool chebyshev, bool coarse, double neighbours, double boundary_neighbours) {
  const double per_fluid = 4 * sizeof(Vec3)                        // x, x*, v, delta (also the gather's target)
                           + 2 * sizeof(uint32_t)                  // id and its scratch
                           + (warm_start ? 6 : 4) * sizeof(float)  // alpha, lambda, density, divergence (+ 2)
                           + (chebyshev ? 2 : 0) * sizeof(Vec3)    // the sweep's start and the iterate before last
                           + 3 * sizeof(uint32_t)                  // keys, rank, permutation
                           + 2 * sizeof(uint32_t)                  // neighbour offsets (counts scanned in place)
                           + (coarse ? 1 : 0) * sizeof(float)      // the coarse correction's density change
                           + 1.1 * (neighbours + boundary_neighbours) * sizeof(uint32_t);
  const double per_boundary = 2 * sizeof(Vec3) + sizeof(float) + sizeof(uint32_t);  // x, v, volume, body
  // Fluid and boundary cell starts; the coarse correction's type, fill, source, diagonal,
  // pressure, centre value, the fit's two terms and its partial sums (coarse_correction_device.cuh).
  const double per_cell = 2 * sizeof(uint32_t) + (coarse ? sizeof(uint8_t) + 7 * sizeof(float) + 16.0 / 256 : 0.0);
  return static_cast<std::size_t>(per_fluid * fluid + per_boundary * boundary + per_cell * cells) + (64u << 20);
}

std::size_t row_scratch_bytes(std::size_t fluid) {
  return (fluid + 1) * (kRowScratchFluid + kRowScratchBoundary) * sizeof(uint32_t);
}

void check_cuda_backend_fits(const EngineConfig& config, std::size_t fluid, std::size_t boundary,
                             const std::string& device_name, std::size_t extra_bytes) {
  std::size_t free_b = 0, total_b = 0;
  DFPBF_CUDA_CHECK(cudaMemGetInfo(&free_b, &total_b));
  const std::size_t need = cuda_backend_bytes_needed(fluid, boundary, config.grid.cell_count(), config.warm_start > 0.0f,
                                                     config.chebyshev_rho > 0.0f, config.coarse_sweeps > 0) +
                           extra_bytes;
  if (need > free_b) {
    throw std::runtime_error("--backend cuda: the scene needs about " + std::to_string(need >> 20) +
                             " MiB of device memory and " + device_name + " has " + std::to_string(free_b >> 20) +
                             " MiB free (" + std::to_string(fluid) + " fluid, " + std::to_string(boundary) +
                             " boundary particles)");
  }
}

}  // namespace dfpbf
