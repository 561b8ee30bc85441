// The one per-particle launch of the CPU backend (the GPU's is cuda/launch_per_particle.cuh):
// OpenMP loops around the phase functors of cuda/phases/, so a phase is written once for both.
//   parallel_for(n, phase)          phase(i)
//   parallel_for_lanes(n, phase)    phase(i, SingleLane, true): one thread walks the whole row
//   parallel_reduce[_lanes](n, ...) the same for a phase that returns a PhaseValue, reduced in a
//                                   fixed order whatever the number of threads (block_reduction.h)
#pragma once

#include "cuda/physics/neighbour_lanes.cuh"
#include "cuda/phases/phase_value.cuh"
#include "engine/block_reduction.h"

#include <cstdint>

namespace dfpbf {

template <class Phase>
void parallel_for(uint32_t n, const Phase& phase) {
  const long count = static_cast<long>(n);
#pragma omp parallel for schedule(static)
  for (long i = 0; i < count; ++i) phase(static_cast<uint32_t>(i));
}

template <class Phase>
void parallel_for_lanes(uint32_t n, const Phase& phase) {
  parallel_for(n, [&](uint32_t i) { phase(i, SingleLane{}, true); });
}

template <class Phase>
SumMax parallel_reduce(uint32_t n, const Phase& phase) {
  return ordered_sum_max(n, [&](std::size_t i) {
    const PhaseValue v = phase(static_cast<uint32_t>(i));
    return SumMax{v.sum, v.max};
  });
}

template <class Phase>
SumMax parallel_reduce_lanes(uint32_t n, const Phase& phase) {
  return parallel_reduce(n, [&](uint32_t i) { return phase(i, SingleLane{}, true); });
}

}  // namespace dfpbf
