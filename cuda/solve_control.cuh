// One solve (Algorithm A1 or A2) decided on the device. Every kernel of iteration k runs only
// while k <= last; the reduction of iteration k evaluates the stop rule and sets last = k when
// the solve is done, so the corrections of that iteration still run and the next iteration's
// kernels return at once. The host enqueues iterations in batches and reads this back once a
// batch instead of waiting for every iteration's error.
#pragma once

#include "cuda/ordered_reduction.cuh"
#include "cuda/physics/chebyshev.cuh"
#include "cuda/physics/stop_rule.cuh"

#include <cuda_runtime.h>

#include <climits>
#include <cstdint>

namespace dfpbf {

struct SolveControl {
  int last;
  int unused;
  double error;
  double max;
};

// Where a launch sits in a solve: none (control null) runs always; else iteration k runs only
// while the solve has not stopped before it.
struct SolveGate {
  const SolveControl* control = nullptr;
  int k = 0;
  __device__ bool closed() const { return control && k > control->last; }
};

__global__ void start_solve_kernel(SolveControl* c);

// partial[0..n) -> total, then the stop rule on error = scale * sum / particles (iteration k).
__global__ void reduce_and_decide_kernel(const SumMaxD* partial, int n, SumMaxD* total, SolveControl* c, int k,
                                         StopRule rule, double scale, uint32_t particles);

// Iteration k's Chebyshev weight (chebyshev_advance) from the error decide(k) left in c and the
// trust region's running count *bounded, where the solve has not stopped before k.
__global__ void advance_chebyshev_kernel(const SolveControl* c, const uint32_t* bounded, ChebyshevSchedule* s, int k,
                                         int delay, float rho, bool restart, float hold_error);

}  // namespace dfpbf
