// L consecutive threads of a warp share one particle (cuda/physics/neighbour_lanes.cuh). Their
// partial sums are combined by a butterfly of warp shuffles: a fixed order, and since every
// step adds the same two values (a + b = b + a), every lane ends with the same bits, so the
// result does not depend on timing. All 32 threads of the warp must call sum().
#pragma once

#include "cuda/core/vec3.cuh"

#include <cstdint>

namespace dfpbf {

template <int L>
struct WarpLanes {
  static_assert(L == 1 || L == 2 || L == 4 || L == 8 || L == 16, "lanes must be a power of two up to 16");
  uint32_t lane;  // 0 .. L-1

  __device__ uint32_t first() const { return lane; }
  __device__ uint32_t stride() const { return L; }
  __device__ float sum(float x) const {
#pragma unroll
    for (int o = L / 2; o > 0; o >>= 1) x += __shfl_xor_sync(0xffffffffu, x, o);
    return x;
  }
  __device__ Vec3 sum(Vec3 v) const { return Vec3{sum(v.x), sum(v.y), sum(v.z)}; }
};

}  // namespace dfpbf
