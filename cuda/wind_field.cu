// The wind phase's kernel (Algorithm A3 lines 4-8) and the noise-only kernel of the CPU-equals-GPU
// test. Both are thin wrappers around the per-particle functions of cuda/physics/.
#include "cuda/core/cuda_check.cuh"
#include "cuda/core/device_buffer.cuh"
#include "cuda/physics/perlin_noise.cuh"
#include "cuda/wind_kernel.cuh"
#include "engine/wind_noise_device.h"

namespace dfpbf {

namespace {

constexpr unsigned kWindThreads = 256;

__global__ void wind_kernel(Vec3* v, const Vec3* xp, const float* density_ratio, uint32_t n, WindStep wind) {
  const uint32_t i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < n) v[i] += wind_velocity_change(xp[i], density_ratio[i], wind);
}

__global__ void perlin_noise_kernel(const Vec3* p, uint32_t n, uint32_t seed, float* out) {
  const uint32_t i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < n) out[i] = perlin_noise(p[i], seed);
}

}  // namespace

void launch_wind_kernel(Vec3* v, const Vec3* xp, const float* density_ratio, uint32_t n, const WindStep& wind,
                        cudaStream_t stream) {
  if (n == 0) return;
  wind_kernel<<<(n + kWindThreads - 1) / kWindThreads, kWindThreads, 0, stream>>>(v, xp, density_ratio, n, wind);
  DFPBF_CUDA_LAUNCHED("wind_kernel");
}

std::vector<float> perlin_noise_on_device(const std::vector<Vec3>& points, uint32_t seed) {
  const uint32_t n = static_cast<uint32_t>(points.size());
  std::vector<float> out(n);
  if (n == 0) return out;
  DFPBF_CUDA_CHECK(cudaSetDevice(0));
  DeviceBuffer<Vec3> p;
  DeviceBuffer<float> values;
  p.resize(n);
  values.resize(n);
  DFPBF_CUDA_CHECK(cudaMemcpy(p.data(), points.data(), n * sizeof(Vec3), cudaMemcpyHostToDevice));
  perlin_noise_kernel<<<(n + kWindThreads - 1) / kWindThreads, kWindThreads>>>(p.data(), n, seed, values.data());
  DFPBF_CUDA_LAUNCHED("perlin_noise_kernel");
  DFPBF_CUDA_CHECK(cudaMemcpy(out.data(), values.data(), n * sizeof(float), cudaMemcpyDeviceToHost));
  return out;
}

}  // namespace dfpbf
