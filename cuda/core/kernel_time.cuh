// One kernel's (or named region's) device time, summed over its launches since the backend was
// last asked (Backend::take_kernel_times; the CUDA backend with DFPBF_CUDA_KERNEL_TIMES=1, timed
// by cuda/kernel_timer.cuh). Plain host data, so host code sees no CUDA types through it.
#pragma once

#include <string>

namespace dfpbf {

struct KernelTime {
  std::string name;
  long launches = 0;
  double ms = 0.0;
};

}  // namespace dfpbf
