// The fluid's impulse and moment on one body summed over the fluid particles on the device
// (docs/physics.md, "Forces on bodies"): each block sums its particles' values along a fixed tree
// in double, one block sums the block results the same way and adds them to the body's
// accumulators, which stay on the device until take() reads them once a step. The same input
// gives the same bits on every run (no atomics on floating-point values), and a step costs two
// small launches a body and one copy instead of copying every particle's value to the host.
#pragma once

#include "cuda/core/device_buffer.cuh"
#include "cuda/core/vec3.cuh"

#include <cuda_runtime.h>

#include <cstdint>
#include <vector>

namespace dfpbf {

class BodyImpulseSum {
 public:
  // `bodies` accumulators of 6 doubles (impulse x, y, z, moment x, y, z), zeroed.
  void reset(uint32_t bodies, cudaStream_t stream);
  // accumulator[body] += sum over i < n of (impulse[i], moment[i]).
  void add(uint32_t body, const Vec3* impulse, const Vec3* moment, uint32_t n, cudaStream_t stream);
  // The accumulators (6 doubles a body), then zeroes them; waits for the stream.
  std::vector<double> take(cudaStream_t stream);
  std::size_t bytes() const { return partial_.bytes() + sums_.bytes(); }

 private:
  uint32_t bodies_ = 0;
  DeviceBuffer<double> partial_, sums_;
};

}  // namespace dfpbf
