// Who walks a particle's neighbour row. On the CPU one thread walks all of it (SingleLane). On
// the GPU a small group of L threads of one warp shares a particle: lane l takes the entries
// l, l + L, l + 2L, ... and the group sums its partial results (cuda/warp_lanes.cuh). Small
// scenes then keep enough threads in flight to hide memory latency, and neighbouring threads
// read neighbouring entries. The per-particle functions take the lanes as a parameter, so the
// physics is still written once.
#pragma once

#include "cuda/core/host_device.cuh"
#include "cuda/core/vec3.cuh"
#include "cuda/physics/neighbourhood.cuh"

#include <cstdint>

namespace dfpbf {

struct SingleLane {
  DFPBF_HD uint32_t first() const { return 0; }
  DFPBF_HD uint32_t stride() const { return 1; }
  DFPBF_HD float sum(float x) const { return x; }
  DFPBF_HD Vec3 sum(Vec3 x) const { return x; }
  // Ordered hits: how many lanes below this one hit (none), and the group's hits into *hits.
  DFPBF_HD uint32_t hits_below(bool hit, uint32_t* hits) const {
    *hits = hit ? 1u : 0u;
    return 0;
  }
  DFPBF_HD bool group_writes(bool writes) const { return writes; }
};

// This lane's share of particle i's row.
template <class Lanes, class F>
DFPBF_HD inline void for_each_neighbour(NeighbourList list, uint32_t i, const Lanes& lanes, F&& f) {
  const uint32_t end = list.offsets[i + 1];
  for (uint32_t k = list.offsets[i] + lanes.first(); k < end; k += lanes.stride()) f(list.indices[k]);
}

}  // namespace dfpbf
