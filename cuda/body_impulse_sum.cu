#include "cuda/body_impulse_sum.cuh"

#include "cuda/core/cuda_check.cuh"

namespace dfpbf {

namespace {

constexpr int kThreads = 256;
constexpr int kParts = 6;

// Reduces the 6 values of every thread of the block along a fixed tree; thread 0 gets the sums.
__device__ void block_sum6(double (&v)[kParts], double (*shared)[kThreads]) {
  const int t = threadIdx.x;
  for (int c = 0; c < kParts; ++c) shared[c][t] = v[c];
  __syncthreads();
  for (int stride = kThreads / 2; stride > 0; stride >>= 1) {
    if (t < stride)
      for (int c = 0; c < kParts; ++c) shared[c][t] += shared[c][t + stride];
    __syncthreads();
  }
  for (int c = 0; c < kParts; ++c) v[c] = shared[c][0];
}

__global__ void block_sums_kernel(const Vec3* impulse, const Vec3* moment, uint32_t n, double* partial) {
  __shared__ double shared[kParts][kThreads];
  const uint32_t i = blockIdx.x * kThreads + threadIdx.x;
  double v[kParts] = {0, 0, 0, 0, 0, 0};
  if (i < n) {
    const Vec3 j = impulse[i], m = moment[i];
    v[0] = j.x, v[1] = j.y, v[2] = j.z, v[3] = m.x, v[4] = m.y, v[5] = m.z;
  }
  block_sum6(v, shared);
  if (threadIdx.x == 0)
    for (int c = 0; c < kParts; ++c) partial[blockIdx.x * kParts + c] = v[c];
}

// One block: thread t sums partials t, t + 256, ... in that order, then the tree.
__global__ void add_partials_kernel(const double* partial, uint32_t blocks, double* sums) {
  __shared__ double shared[kParts][kThreads];
  double v[kParts] = {0, 0, 0, 0, 0, 0};
  for (uint32_t b = threadIdx.x; b < blocks; b += kThreads)
    for (int c = 0; c < kParts; ++c) v[c] += partial[b * kParts + c];
  block_sum6(v, shared);
  if (threadIdx.x == 0)
    for (int c = 0; c < kParts; ++c) sums[c] += v[c];
}

}  // namespace

void BodyImpulseSum::reset(uint32_t bodies, cudaStream_t stream) {
  bodies_ = bodies;
  sums_.resize(static_cast<std::size_t>(bodies) * kParts);
  if (bodies > 0) DFPBF_CUDA_CHECK(cudaMemsetAsync(sums_.data(), 0, sums_.size() * sizeof(double), stream));
}

void BodyImpulseSum::add(uint32_t body, const Vec3* impulse, const Vec3* moment, uint32_t n, cudaStream_t stream) {
  if (n == 0 || body >= bodies_) return;
  const uint32_t blocks = (n + kThreads - 1) / kThreads;
  partial_.grow(static_cast<std::size_t>(blocks) * kParts);
  block_sums_kernel<<<blocks, kThreads, 0, stream>>>(impulse, moment, n, partial_.data());
  DFPBF_CUDA_CHECK(cudaGetLastError());
  add_partials_kernel<<<1, kThreads, 0, stream>>>(partial_.data(), blocks, sums_.data() + body * kParts);
  DFPBF_CUDA_CHECK(cudaGetLastError());
}

std::vector<double> BodyImpulseSum::take(cudaStream_t stream) {
  std::vector<double> out(sums_.size());
  if (!out.empty()) {
    DFPBF_CUDA_CHECK(cudaMemcpyAsync(out.data(), sums_.data(), out.size() * sizeof(double), cudaMemcpyDeviceToHost, stream));
    DFPBF_CUDA_CHECK(cudaMemsetAsync(sums_.data(), 0, sums_.size() * sizeof(double), stream));
    DFPBF_CUDA_CHECK(cudaStreamSynchronize(stream));
  }
  return out;
}

}  // namespace dfpbf
