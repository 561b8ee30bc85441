#include "cuda/render_attributes.cuh"

#include "cuda/launch_per_particle.cuh"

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

}  // namespace dfpbf
