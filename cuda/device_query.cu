// Lists the CUDA devices for `dfpbf info` and the backend choice. Every call is checked: a
// machine without a driver must give a clear message, not a crash.
#include "engine/device_query.h"

#include <cuda_runtime.h>

#include <string>

namespace dfpbf {

namespace {
std::string version_string(int v) { return std::to_string(v / 1000) + "." + std::to_string((v % 1000) / 10); }
}  // namespace

GpuQuery query_gpus() {
  GpuQuery q;
  q.built_with_cuda = true;
  int runtime = 0, driver = 0;
  // Both only read version numbers; on failure they stay 0 and the text says so.
  if (cudaRuntimeGetVersion(&runtime) != cudaSuccess) runtime = 0;
  if (cudaDriverGetVersion(&driver) != cudaSuccess) driver = 0;
  q.runtime = "CUDA runtime " + version_string(runtime) +
              (driver > 0 ? ", driver " + version_string(driver) : ", no CUDA driver");
  int count = 0;
  const cudaError_t e = cudaGetDeviceCount(&count);
  if (e != cudaSuccess) {
    q.error = std::string("no usable CUDA device: ") + cudaGetErrorString(e);
    cudaGetLastError();  // clear the sticky error so later calls start clean
    return q;
  }
  for (int i = 0; i < count; ++i) {
    cudaDeviceProp p{};
    if (cudaGetDeviceProperties(&p, i) != cudaSuccess) {
      cudaGetLastError();
      continue;
    }
    GpuDevice d;
    d.index = i;
    d.name = p.name;
    d.compute_major = p.major;
    d.compute_minor = p.minor;
    d.total_memory = p.totalGlobalMem;
    if (cudaSetDevice(i) == cudaSuccess) {
      size_t free_b = 0, total_b = 0;
      if (cudaMemGetInfo(&free_b, &total_b) == cudaSuccess) d.free_memory = free_b;
      else cudaGetLastError();
    } else {
      cudaGetLastError();
    }
    q.devices.push_back(d);
  }
  if (q.devices.empty()) q.error = "no usable CUDA device";
  return q;
}

}  // namespace dfpbf
