// Helpers of the GPU tests: whether a CUDA device is usable here (the tests report skipped where
// none is, never passed) and a CUDA backend for a scene.
#pragma once

#include "engine/backend_factory.h"
#include "engine/device_query.h"

#include <gtest/gtest.h>

#include <memory>
#include <string>

namespace dfpbf::test {

inline bool gpu_usable(std::string* why) {
  const GpuQuery q = query_gpus();
  if (q.devices.empty()) *why = q.error;
  return !q.devices.empty();
}

// A CUDA backend with the run's own tuning (DFPBF_CUDA_* from the environment).
inline std::unique_ptr<Backend> make_gpu(const Scene& scene, const InitialState& st) {
  return make_backend("cuda", scene, st).backend;
}

}  // namespace dfpbf::test

#define REQUIRE_GPU()                                                                \
  do {                                                                               \
    std::string why_no_gpu;                                                          \
    if (!::dfpbf::test::gpu_usable(&why_no_gpu)) GTEST_SKIP() << "no usable GPU: " << why_no_gpu; \
  } while (0)
