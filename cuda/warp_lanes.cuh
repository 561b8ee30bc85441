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

  // Only the group's own L lanes take part below, so groups of one warp may run loops of
  // different lengths (their rows differ); the group's lanes run the same number of times.
  __device__ uint32_t group_mask() const {
    const uint32_t first_lane = (threadIdx.x & 31u) & ~static_cast<uint32_t>(L - 1);
    return (L == 32 ? 0xffffffffu : ((1u << L) - 1u)) << first_lane;
  }
  // Hits of one round over L candidates (lane l takes the l-th): the hits of lanes below this
  // one, and the group's hits into *hits; so hits are numbered in candidate order.
  __device__ uint32_t hits_below(bool hit, uint32_t* hits) const {
    const uint32_t mask = group_mask();
    const uint32_t ballot = __ballot_sync(mask, hit) & mask;
    *hits = static_cast<uint32_t>(__popc(ballot));
    return static_cast<uint32_t>(__popc(ballot & ((1u << (threadIdx.x & 31u)) - 1u)));
  }
  // Lane 0's `writes` for the whole group: a group repeating the last particle writes nothing.
  __device__ bool group_writes(bool writes) const {
    return __shfl_sync(group_mask(), writes ? 1 : 0, 0, L) != 0;
  }
};

}  // namespace dfpbf
