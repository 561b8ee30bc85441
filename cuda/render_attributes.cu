#include "cuda/render_attributes.cuh"

#include "cuda/core/cuda_check.cuh"

namespace dfpbf {

namespace {

constexpr int kThreads = 256;

__global__ void render_attributes_kernel(const Vec3* x, const Vec3* v, uint32_t n, float4* out) {
  const uint32_t i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= n) return;
  const Vec3 p = x[i];
  // The same expression as the host path (length of the velocity), for the same colours.
  out[i] = make_float4(p.x, p.y, p.z, length(v[i]));
}

}  // namespace

void launch_render_attributes(const Vec3* x, const Vec3* v, uint32_t n, float4* out, cudaStream_t stream) {
  if (n == 0) return;
  render_attributes_kernel<<<(n + kThreads - 1) / kThreads, kThreads, 0, stream>>>(x, v, n, out);
  DFPBF_CUDA_LAUNCHED("render_attributes_kernel");
}

}  // namespace dfpbf
