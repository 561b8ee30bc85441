// The CUDA devices this build can see (for `dfpbf info` and --backend auto). Free of CUDA
// types: a CPU-only build answers "not built with CUDA".
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace dfpbf {

struct GpuDevice {
  int index = 0;
  std::string name;
  int compute_major = 0, compute_minor = 0;
  std::size_t total_memory = 0, free_memory = 0;
};

struct GpuQuery {
  bool built_with_cuda = false;
  std::string runtime;   // e.g. "CUDA runtime 13.0, driver 13.0"
  std::string error;     // why no device is usable, when none is
  std::vector<GpuDevice> devices;
};

GpuQuery query_gpus();

}  // namespace dfpbf
