// The wind's Perlin noise evaluated on the GPU, for the test that the GPU gives the same bits as
// the CPU (tests/test_cuda_backend.cpp). CUDA builds only; host code sees no CUDA types here.
#pragma once

#include "cuda/core/vec3.cuh"

#include <cstdint>
#include <vector>

namespace dfpbf {

// perlin_noise(points[i], seed) for every point, computed by a kernel on device 0.
std::vector<float> perlin_noise_on_device(const std::vector<Vec3>& points, uint32_t seed);

}  // namespace dfpbf
