// The wind's Perlin noise on the GPU, for the test that the GPU gives the same bits as the CPU (the
// wind phase itself is WindPhase of cuda/phases/particle_update_phases.cuh).
#include "cuda/core/cuda_check.cuh"
#include "cuda/core/device_buffer.cuh"
#include "cuda/launch_per_particle.cuh"
#include "cuda/physics/perlin_noise.cuh"
#include "cuda/perlin_noise_device.h"

namespace dfpbf {

namespace {

struct PerlinNoisePhase {
  const Vec3* p;
  uint32_t seed;
  float* out;
  __device__ void operator()(uint32_t i) const { out[i] = perlin_noise(p[i], seed); }
};

}  // namespace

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
  ParticleLauncher(nullptr, 1).each(n, PerlinNoisePhase{p.data(), seed, values.data()}, "perlin_noise");
  DFPBF_CUDA_CHECK(cudaMemcpy(out.data(), values.data(), n * sizeof(float), cudaMemcpyDeviceToHost));
  return out;
}

}  // namespace dfpbf
