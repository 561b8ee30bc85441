#include "cuda/dfsph_device.cuh"

#include "cuda/core/cuda_check.cuh"
#include "cuda/phases/dfsph_phases.cuh"
#include "cuda/phases/neighbour_row_phases.cuh"
#include "cuda/phases/particle_update_phases.cuh"

namespace dfpbf {

namespace {
const TensileCorrection kNone{0.0f, 1.0f, 0.0f};
}  // namespace

DeviceBuffer<float>& DfsphDevice::sum(bool density, uint32_t n, cudaStream_t stream) {
  DeviceBuffer<float>& s = sums_[density ? 1 : 0];
  if (s.size() != n) {
    s.resize(n);
    DFPBF_CUDA_CHECK(cudaMemsetAsync(s.data(), 0, n * sizeof(float), stream));
  }
  return s;
}

void DfsphDevice::start(const DfsphDeviceArrays& a, bool density, float dt, float carry, float omega,
                        const ParticleLauncher& launch, cudaStream_t stream) {
  if (a.n == 0) return;
  float* s = sum(density, a.n, stream).data();
  launch.each_lanes(a.n, DfsphWarmStartPhase{a.nb, a.v, density ? a.density : nullptr, dt, carry, s, a.lambda},
                    "dfsph_warm_start");
  launch.each_lanes(a.n, CorrectionPhase{a.nb, a.lambda, kNone, a.delta}, "dfsph_correction");
  launch.each(a.n, AddScaledPhase{a.v, a.delta, dfsph_velocity_scale(density, dt, omega), nullptr, nullptr},
              "dfsph_apply");
}

DfsphDeviceResult DfsphDevice::solve(const DfsphDeviceArrays& a, bool density, float dt, float omega,
                                     const StopRule& rule, const ParticleLauncher& launch, DeviceSolver& solver,
                                     cudaStream_t stream) {
  if (a.n == 0) return DfsphDeviceResult{1, 0.0, 1.0};
  float* s = sum(density, a.n, stream).data();
  const DfsphDensityPhase compression{a.nb, a.v, a.density, a.alpha, dt, a.lambda, s};
  const DivergenceLambdaPhase growth{a.nb, a.v, a.alpha, a.lambda, a.divergence, s};
  const CorrectionPhase correction{a.nb, a.lambda, kNone, a.delta};
  const AddScaledPhase apply{a.v, a.delta, dfsph_velocity_scale(density, dt, omega), nullptr, nullptr};
  // err = the mean of s_i (density); err^v = dt times the mean of max(C^v, 0) (divergence).
  const double scale = density ? 1.0 : static_cast<double>(dt);
  const DeviceSolveResult r = solver.solve(rule, hint_[density ? 1 : 0], [&](int k) {
    if (density)
      launch.each_lanes(a.n, compression, "dfsph_density", a.partial, solver.gate(k));
    else
      launch.each_lanes(a.n, growth, "dfsph_divergence", a.partial, solver.gate(k));
    solver.decide(a.partial, launch.lane_blocks(a.n), a.total, rule, scale, k, a.n);
    launch.each_lanes(a.n, correction, "dfsph_correction", nullptr, solver.gate(k));
    launch.each(a.n, apply, "dfsph_apply", solver.gate(k));
  });
  return DfsphDeviceResult{r.iterations, r.error, density ? r.max : 1.0};
}

}  // namespace dfpbf
