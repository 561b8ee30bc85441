#include "cuda/render_attributes.cuh"

#include "cuda/core/cuda_check.cuh"
#include "cuda/launch_per_particle.cuh"

#include <stdexcept>
#include <string>

namespace dfpbf {

namespace {

struct RenderAttributesPhase {
  const Vec3* x;
  const Vec3* v;
  float4* out;
  __device__ void operator()(uint32_t i) const {
    const Vec3 p = x[i];
    // The same expression as the host path (length of the velocity), for the same colours.
    out[i] = make_float4(p.x, p.y, p.z, length(v[i]));
  }
};

}  // namespace

void launch_render_attributes(const Vec3* x, const Vec3* v, uint32_t n, float4* out, cudaStream_t stream) {
  ParticleLauncher(stream, 1).each(n, RenderAttributesPhase{x, v, out}, "render_attributes");
}

void write_render_attributes_now(const Vec3* x, const Vec3* v, uint32_t n, void* out, std::size_t capacity,
                                 cudaStream_t stream) {
  if (capacity < n)
    throw std::runtime_error("render attributes: " + std::to_string(capacity) + " slots for " + std::to_string(n));
  launch_render_attributes(x, v, n, static_cast<float4*>(out), stream);
  DFPBF_CUDA_CHECK(cudaStreamSynchronize(stream));
}

}  // namespace dfpbf
