// The renderer's per-particle attributes from the engine's device state: x, y, z, |v| as one
// float4 a particle, the layout of the GL vertex buffer (render/point_renderer.h), written by
// one kernel into a device pointer (CUDA-GL sharing maps the GL buffer to one).
#pragma once

#include "cuda/core/vec3.cuh"

#include <cuda_runtime.h>

#include <cstddef>
#include <cstdint>

namespace dfpbf {

// Queues the kernel on `stream` (no synchronisation); every CUDA call checked (CudaError).
void launch_render_attributes(const Vec3* x, const Vec3* v, uint32_t n, float4* out, cudaStream_t stream);

// The backend's write_render_attributes: refuses a buffer of fewer than n slots (naming both),
// then writes and waits for the stream, so the renderer may read the buffer.
void write_render_attributes_now(const Vec3* x, const Vec3* v, uint32_t n, void* out, std::size_t capacity,
                                 cudaStream_t stream);

}  // namespace dfpbf
