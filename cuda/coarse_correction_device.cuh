// The coarse correction on the GPU (coarse_pressure.cuh, docs/physics.md "The coarse
// correction"): the phases of cuda/phases/coarse_phases.cuh launched per cell and per particle,
// the fit summed in a fixed order (ordered_reduction.cuh) and read back once, the one wait it adds.
#pragma once

#include "cuda/core/device_buffer.cuh"
#include "cuda/launch_per_particle.cuh"
#include "cuda/ordered_reduction.cuh"
#include "cuda/physics/coarse_pressure.cuh"
#include "engine/backend.h"

#include <cuda_runtime.h>

#include <cstdint>

namespace dfpbf {

// The grid's cell ranges on the device: the fluid's (from the step's sort), the boundary's, and
// each boundary particle's body.
struct CoarseCellRanges {
  const uint32_t* fluid_start;
  const uint32_t* boundary_start;
  const uint32_t* boundary_body;
};

// What the correction writes: x* moved, rho / rho0 before the move, the move, and the trust
// region's counters (bound[0] the count, bound[1] the lowest index).
struct CoarseTargets {
  Vec3* xp;
  float* density;
  Vec3* delta;
  uint32_t* bound;
};

class CoarseCorrectionGpu {
 public:
  CoarseCorrectionGpu() = default;
  CoarseCorrectionGpu(const CoarseCorrectionGpu&) = delete;
  CoarseCorrectionGpu& operator=(const CoarseCorrectionGpu&) = delete;
  ~CoarseCorrectionGpu();
  // Returns the move's scale (0: no move). `density_current`: out.density already holds rho at
  // x* (step 3's walk, nothing moved since), so it is not formed again (as the CPU's).
  double apply(const EngineConfig& config, CoarseCellRanges cells, const Neighbourhood& nb, uint32_t n,
               const ParticleLauncher& launch, cudaStream_t stream, CoarseTargets out, bool density_current);
  std::size_t bytes() const;

 private:
  DeviceBuffer<uint8_t> type_;
  DeviceBuffer<float> fill_, source_, diagonal_, pressure_, ghost_, change_, fit_a_, fit_b_;
  DeviceBuffer<SumMaxD> partial_, total_;
  SumMaxD* host_ = nullptr;  // pinned: the fit's two sums
};

}  // namespace dfpbf
