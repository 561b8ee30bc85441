// The renderer's per-particle attributes from the engine's device state: x, y, z, |v| as one
// float4 a particle, the layout of the GL vertex buffer (render/point_renderer.h), written by
// one kernel into a device pointer (CUDA-GL sharing maps the GL buffer to one).
#pragma once

#include "cuda/core/vec3.cuh"

#include <cuda_runtime.h>

#include <cstdint>

namespace dfpbf {

// Queues the kernel on `stream` (no synchronisation); every CUDA call checked (CudaError).
void launch_render_attributes(const Vec3* x, const Vec3* v, uint32_t n, float4* out, cudaStream_t stream);

}  // namespace dfpbf
