// The CUDA backend's solve loop (Algorithms A1 and A2 under their stop rules, decided on the
// device, solve_control.cuh): it enqueues iterations in batches and waits once a batch for the
// device's decision. The first batch is as long as the last solve of this kind took (the count
// changes slowly from step to step); iterations enqueued past the end return at once.
#pragma once

#include "cuda/core/cuda_check.cuh"
#include "cuda/core/device_buffer.cuh"
#include "cuda/launch_per_particle.cuh"
#include "cuda/solve_control.cuh"

#include <algorithm>
#include <climits>

namespace dfpbf {

struct DeviceSolveResult {
  int iterations;
  double error;
  double max;
};

class DeviceSolver {
 public:
  // `host_control` is pinned host memory the decision is copied into.
  DeviceSolver(cudaStream_t stream, SolveControl* host_control) : stream_(stream), host_(host_control) {
    control_.resize(1);
    chebyshev_.resize(1);
    DFPBF_CUDA_CHECK(cudaEventCreateWithFlags(&decided_, cudaEventDisableTiming));
  }
  ~DeviceSolver() { cudaEventDestroy(decided_); }
  DeviceSolver(const DeviceSolver&) = delete;
  DeviceSolver& operator=(const DeviceSolver&) = delete;

  const SolveControl* control() const { return control_.data(); }
  SolveGate gate(int k) const { return SolveGate{control_.data(), k}; }
  // Opens a solve: every gate is open until a decision closes it.
  void start() {
    start_solve_kernel<<<1, 1, 0, stream_>>>(control_.data());
    DFPBF_CUDA_LAUNCHED("start_solve_kernel");
  }
  // Iteration k's error from `blocks` partial sums, and the stop rule, on the device.
  void decide(const SumMaxD* partial, unsigned blocks, SumMaxD* total, const StopRule& rule, double scale, int k,
              uint32_t particles) {
    reduce_and_decide_kernel<<<1, kParticleThreads, 0, stream_>>>(partial, static_cast<int>(blocks), total,
                                                                  control_.data(), k, rule, scale, particles);
    DFPBF_CUDA_LAUNCHED("reduce_and_decide_kernel");
  }

  // The density solve's Chebyshev weights (chebyshev.cuh): zeroed where a solve starts, advanced
  // after decide(k) from its error and iteration k's correction; ChebyshevPhase reads the weight.
  const ChebyshevSchedule* chebyshev() const { return chebyshev_.data(); }
  void reset_chebyshev() {
    DFPBF_CUDA_CHECK(cudaMemsetAsync(chebyshev_.data(), 0, sizeof(ChebyshevSchedule), stream_));
  }
  // `bounded`: the trust region's running count of shortened corrections, on the device.
  void advance_chebyshev(int k, const uint32_t* bounded, int delay, float rho, bool restart, float hold_error) {
    advance_chebyshev_kernel<<<1, 1, 0, stream_>>>(control_.data(), bounded, chebyshev_.data(), k, delay, rho,
                                                   restart, hold_error);
    DFPBF_CUDA_LAUNCHED("advance_chebyshev_kernel");
  }
  std::size_t bytes() const { return control_.bytes() + chebyshev_.bytes(); }

  template <class Enqueue>
  DeviceSolveResult solve(const StopRule& rule, int& hint, Enqueue&& enqueue_iteration) {
    start();
    int k = 0;
    int batch = std::clamp(hint, 1, rule.max_iterations);
    for (;;) {
      const int stop = std::min(rule.max_iterations, k + batch);
      for (; k < stop; ++k) enqueue_iteration(k);
      DFPBF_CUDA_CHECK(cudaMemcpyAsync(host_, control_.data(), sizeof(SolveControl), cudaMemcpyDeviceToHost, stream_));
      DFPBF_CUDA_CHECK(cudaEventRecord(decided_, stream_));
      DFPBF_CUDA_CHECK(cudaEventSynchronize(decided_));
      if (host_->last != INT_MAX || k >= rule.max_iterations) break;
      batch = std::max(2, hint / 8);
    }
    const SolveControl c = *host_;
    DeviceSolveResult r{c.last != INT_MAX ? c.last + 1 : k, c.error, c.max};
    if (rule.max_iterations > 1) hint = r.iterations;
    return r;
  }

 private:
  cudaStream_t stream_;
  SolveControl* host_;
  DeviceBuffer<SolveControl> control_;
  DeviceBuffer<ChebyshevSchedule> chebyshev_;
  cudaEvent_t decided_ = nullptr;
};

}  // namespace dfpbf
