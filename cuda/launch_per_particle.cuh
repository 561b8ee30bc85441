// The one per-particle launch of the CUDA backend (the CPU's is host/engine/parallel_for.h): a
// phase is a functor over the shared physics (cuda/phases/), and the launcher owns the thread
// layout, the lane dispatch, the block reduction of a phase's values, the solve gate and the
// launch check. NVIDIA warp's native/ layout is the model: one body, two launchers.
//   each(n, phase)                 phase(i) for i < n
//   each_reduced(n, phase)         PhaseValue phase(i), reduced into `partial` per block
//   each_lanes(n, phase)           phase(i, lanes, writes), L threads a particle
// Only .cu files include this (it launches kernels).
#pragma once

#include "cuda/core/cuda_check.cuh"
#include "cuda/kernel_timer.cuh"
#include "cuda/ordered_reduction.cuh"
#include "cuda/phases/phase_value.cuh"
#include "cuda/solve_control.cuh"
#include "cuda/warp_lanes.cuh"

#include <cuda_runtime.h>

#include <cstdint>
#include <type_traits>

namespace dfpbf {

constexpr int kParticleThreads = kReduceThreads;
inline unsigned particle_blocks(uint32_t n) { return (n + kParticleThreads - 1) / kParticleThreads; }

// Thread t serves particle t / L; the groups past the last particle repeat it, because every
// lane of a warp must take part in the group sums, and write nothing.
template <int L>
struct ParticleLanes {
  uint32_t particle;
  bool writes;
  WarpLanes<L> lanes;
};
template <int L>
__device__ inline ParticleLanes<L> particle_lanes(uint32_t n) {
  const uint32_t t = blockIdx.x * blockDim.x + threadIdx.x;
  const uint32_t i = t / L;
  const uint32_t lane = t % L;
  return ParticleLanes<L>{i < n ? i : n - 1, i < n && lane == 0, WarpLanes<L>{lane}};
}

template <class Phase>
__global__ void each_particle_kernel(Phase phase, uint32_t n, SolveGate gate) {
  if (gate.closed()) return;
  const uint32_t i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < n) phase(i);
}

template <class Phase>
__global__ void each_particle_reduced_kernel(Phase phase, uint32_t n, SumMaxD* partial, SolveGate gate) {
  if (gate.closed()) return;
  const uint32_t i = blockIdx.x * blockDim.x + threadIdx.x;
  const PhaseValue v = i < n ? phase(i) : kNoValue;
  block_reduce_store(v.sum, v.max, partial);
}

template <int L, class Phase>
__global__ void each_particle_lanes_kernel(Phase phase, uint32_t n, SumMaxD* partial, SolveGate gate) {
  if (gate.closed()) return;  // the same for the whole grid
  const ParticleLanes<L> p = particle_lanes<L>(n);
  if constexpr (std::is_void_v<decltype(phase(p.particle, p.lanes, p.writes))>) {
    phase(p.particle, p.lanes, p.writes);
  } else {
    const PhaseValue v = phase(p.particle, p.lanes, p.writes);
    block_reduce_store(v.sum, v.max, partial);
  }
}

class ParticleLauncher {
 public:
  // With a timer, every launch is timed under its name (kernel_timer.cuh).
  ParticleLauncher(cudaStream_t stream, int lanes, KernelTimer* timer = nullptr)
      : stream_(stream), lanes_(lanes), timer_(timer) {}
  int lanes() const { return lanes_; }
  KernelTimer* timer() const { return timer_; }
  // Blocks of a lane launch over n particles: the partial sums it leaves.
  unsigned lane_blocks(uint32_t n) const { return particle_blocks(n * static_cast<uint32_t>(lanes_)); }

  template <class Phase>
  void each(uint32_t n, const Phase& phase, const char* name, SolveGate gate = {}) const {
    if (n == 0) return;
    const TimedRegion timed(timer_, name);
    each_particle_kernel<<<particle_blocks(n), kParticleThreads, 0, stream_>>>(phase, n, gate);
    checked(name);
  }

  template <class Phase>
  void each_reduced(uint32_t n, const Phase& phase, SumMaxD* partial, const char* name, SolveGate gate = {}) const {
    if (n == 0) return;
    const TimedRegion timed(timer_, name);
    each_particle_reduced_kernel<<<particle_blocks(n), kParticleThreads, 0, stream_>>>(phase, n, partial, gate);
    checked(name);
  }

  // Each kernel is compiled for every lane count and launched with the one in use.
  template <class Phase>
  void each_lanes(uint32_t n, const Phase& phase, const char* name, SumMaxD* partial = nullptr,
                  SolveGate gate = {}) const {
    if (n == 0) return;
    const TimedRegion timed(timer_, name);
    switch (lanes_) {
      case 1: launch_lanes<1>(n, phase, partial, gate); break;
      case 2: launch_lanes<2>(n, phase, partial, gate); break;
      case 8: launch_lanes<8>(n, phase, partial, gate); break;
      case 16: launch_lanes<16>(n, phase, partial, gate); break;
      default: launch_lanes<4>(n, phase, partial, gate); break;
    }
    checked(name);
  }

 private:
  template <int L, class Phase>
  void launch_lanes(uint32_t n, const Phase& phase, SumMaxD* partial, SolveGate gate) const {
    each_particle_lanes_kernel<L><<<lane_blocks(n), kParticleThreads, 0, stream_>>>(phase, n, partial, gate);
  }
  static void checked(const char* name) {
    (void)name;
    DFPBF_CUDA_LAUNCHED(name);
  }

  cudaStream_t stream_;
  int lanes_;
  KernelTimer* timer_;
};

}  // namespace dfpbf
