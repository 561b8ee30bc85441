// The CUDA backend, seen from host code: a factory and a memory estimate, no CUDA types. The
// implementation (cuda/cuda_backend.cu) runs the same per-particle functions as the CPU backend.
#pragma once

#include "engine/backend.h"
#include "engine/cuda_tuning.h"

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

namespace dfpbf {

// Device bytes a run of this size needs (neighbour lists at `neighbours` fluid and
// `boundary_neighbours` boundary entries a particle, with the lists' growth slack; the warm
// start's two floats a particle where it is on, Chebyshev's two positions where it is on, the
// coarse correction's cell arrays where it is on).
std::size_t cuda_backend_bytes_needed(std::size_t fluid, std::size_t boundary, std::size_t cells,
                                      bool warm_start = false, bool chebyshev = false, bool coarse = false,
                                      double neighbours = 45.0, double boundary_neighbours = 25.0);

// DFPBF_CUDA_ROW_SCRATCH's rows: n + 1 of each capacity (cuda/phases/grid_phases.cuh).
std::size_t row_scratch_bytes(std::size_t fluid);

// Throws std::runtime_error with the numbers where a run of `fluid` particles and `boundary`
// ones needs more than the current device has free (cuda_backend_bytes_needed, plus `extra_bytes`
// of buffers a tuning adds, such as DFPBF_CUDA_ROW_SCRATCH's rows).
void check_cuda_backend_fits(const EngineConfig& config, std::size_t fluid, std::size_t boundary,
                             const std::string& device_name, std::size_t extra_bytes = 0);

// Throws std::runtime_error (CUDA failures, too little device memory: how much was needed and
// how much was free) when it cannot run.
// The boundary comes prepared (boundary_set.h) and the tuning read (cuda_tuning.h): the CUDA
// files take both as plain structs.
std::unique_ptr<Backend> make_cuda_backend(const EngineConfig& config, const FluidState& fluid,
                                           const BoundarySet& boundary, const CudaTuning& tuning, int device = 0);

}  // namespace dfpbf
