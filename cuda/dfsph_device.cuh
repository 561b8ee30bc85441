// DFSPH's two solvers on the CUDA backend ([BK17] Algorithms 2 and 3, dfsph_phases.cuh): the warm
// start and the iterations, with the same batched, on-device stop decisions as the
// position-based solves (device_solver.cuh). The backend owns the arrays and hands them in.
#pragma once

#include "cuda/core/device_buffer.cuh"
#include "cuda/device_solver.cuh"
#include "cuda/launch_per_particle.cuh"
#include "cuda/ordered_reduction.cuh"
#include "cuda/physics/neighbourhood.cuh"
#include "cuda/physics/stop_rule.cuh"

#include <array>
#include <cstdint>

namespace dfpbf {

// What one solve reads and writes: the state in grid order, the step's densities and factors,
// and scratch for the multipliers, the corrections and the error's partial sums.
struct DfsphDeviceArrays {
  Neighbourhood nb;
  Vec3* v;
  const float* density;  // rho_i / rho0 at the step's positions
  const float* alpha;
  float* lambda;
  float* divergence;  // C^v of the divergence solver's last measurement
  Vec3* delta;
  SumMaxD* partial;
  SumMaxD* total;
  uint32_t n;
};

struct DfsphDeviceResult {
  int iterations;
  double error;
  double max_density;  // the largest rho* / rho0 (density solver), 1 (divergence)
};

class DfsphDevice {
 public:
  // Each solver's summed multipliers, zero until it first runs; the backend reorders them with the
  // grid sort (those of size n).
  std::array<DeviceBuffer<float>, 2>& sums() { return sums_; }
  std::size_t bytes() const { return sums_[0].bytes() + sums_[1].bytes(); }
  void start(const DfsphDeviceArrays& a, bool density, float dt, float carry, float omega,
             const ParticleLauncher& launch, cudaStream_t stream);
  DfsphDeviceResult solve(const DfsphDeviceArrays& a, bool density, float dt, float omega, const StopRule& rule,
                          const ParticleLauncher& launch, DeviceSolver& solver, cudaStream_t stream);

 private:
  DeviceBuffer<float>& sum(bool density, uint32_t n, cudaStream_t stream);
  std::array<DeviceBuffer<float>, 2> sums_;  // divergence, density
  int hint_[2] = {1, 1};                     // each solver's last iteration count
};

}  // namespace dfpbf
