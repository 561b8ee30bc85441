#include "cuda/solve_control.cuh"

namespace dfpbf {

__global__ void start_solve_kernel(SolveControl* c) { *c = SolveControl{INT_MAX, 0, 0.0, 1.0}; }

__global__ void reduce_and_decide_kernel(const SumMaxD* partial, int n, SumMaxD* total, SolveControl* c, int k,
                                         StopRule rule, double scale, uint32_t particles) {
  if (k > c->last) return;
  double sum = 0.0, max = -1e300;
  for (int b = threadIdx.x; b < n; b += blockDim.x) {
    sum += partial[b].sum;
    max = partial[b].max > max ? partial[b].max : max;
  }
  block_reduce_store(sum, max, total);
  if (threadIdx.x == 0) {
    const SumMaxD t = *total;
    const double error = scale * t.sum / particles;
    c->error = error;
    c->max = t.max;
    // t.max is the largest rho / rho0 in a density solve (and 0 in a divergence solve, whose rule
    // has no largest threshold).
    if (!keep_iterating(rule, error, k + 1, t.max - 1.0)) c->last = k;
  }
}

__global__ void advance_chebyshev_kernel(const SolveControl* c, const uint32_t* bounded, ChebyshevSchedule* s, int k,
                                         int delay, float rho, bool restart, float hold_error) {
  if (k > c->last) return;
  chebyshev_advance(*s, c->error, *bounded, delay, rho, restart, hold_error);
}

__global__ void reduce_partials_kernel(const SumMaxD* partial, int n, SumMaxD* total) {
  double sum = 0.0, max = -1e300;
  for (int k = threadIdx.x; k < n; k += blockDim.x) {
    sum += partial[k].sum;
    max = partial[k].max > max ? partial[k].max : max;
  }
  block_reduce_store(sum, max, total);
}

}  // namespace dfpbf
