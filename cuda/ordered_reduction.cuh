// Sums and maxima over particles in a fixed order: each block reduces its 256 values in
// shared memory along a fixed tree, and one block reduces the block results the same way.
// The same input gives the same bits on every run (no atomics on floating-point values).
#pragma once

#include <cuda_runtime.h>

namespace dfpbf {

constexpr int kReduceThreads = 256;

struct SumMaxD {
  double sum;
  double max;
};

// Reduces the calling block's values into out[blockIdx.x]. Every thread of the block must call it.
__device__ inline void block_reduce_store(double sum, double max, SumMaxD* out) {
  __shared__ double s_sum[kReduceThreads];
  __shared__ double s_max[kReduceThreads];
  const int t = threadIdx.x;
  s_sum[t] = sum;
  s_max[t] = max;
  __syncthreads();
  for (int stride = kReduceThreads / 2; stride > 0; stride >>= 1) {
    if (t < stride) {
      s_sum[t] += s_sum[t + stride];
      s_max[t] = s_max[t] > s_max[t + stride] ? s_max[t] : s_max[t + stride];
    }
    __syncthreads();
  }
  if (t == 0) out[blockIdx.x] = SumMaxD{s_sum[0], s_max[0]};
}

// One block of kReduceThreads: partial[0..n) -> *total.
__global__ void reduce_partials_kernel(const SumMaxD* partial, int n, SumMaxD* total);

}  // namespace dfpbf
