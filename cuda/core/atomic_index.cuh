// Counters a phase may bump from many threads at once on either backend: device atomics under
// nvcc's device pass, GCC's atomic builtins on the host (the OpenMP loops). Both results are
// independent of the order the threads arrive in (a count, a minimum), so runs still repeat.
#pragma once

#include "cuda/core/host_device.cuh"

#include <cstdint>

namespace dfpbf {

DFPBF_HD inline void atomic_increment(uint32_t* counter) {
#if defined(__CUDA_ARCH__)
  atomicAdd(counter, 1u);
#else
  __atomic_fetch_add(counter, 1u, __ATOMIC_RELAXED);
#endif
}

DFPBF_HD inline void atomic_lower_to(uint32_t* target, uint32_t value) {
#if defined(__CUDA_ARCH__)
  atomicMin(target, value);
#else
  uint32_t seen = __atomic_load_n(target, __ATOMIC_RELAXED);
  while (value < seen && !__atomic_compare_exchange_n(target, &seen, value, true, __ATOMIC_RELAXED, __ATOMIC_RELAXED)) {
  }
#endif
}

}  // namespace dfpbf
