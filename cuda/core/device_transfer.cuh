// Host <-> device copies of whole arrays on a stream, waited for: set-up, test read-backs and the
// outputs asked for, never inside a step's solve.
#pragma once

#include "cuda/core/cuda_check.cuh"
#include "cuda/core/device_buffer.cuh"

#include <cstddef>
#include <vector>

namespace dfpbf {

// dst = src, resized to fit.
template <class T>
void upload(DeviceBuffer<T>& dst, const std::vector<T>& src, cudaStream_t stream) {
  dst.resize(src.size());
  if (!src.empty())
    DFPBF_CUDA_CHECK(cudaMemcpyAsync(dst.data(), src.data(), src.size() * sizeof(T), cudaMemcpyHostToDevice, stream));
  DFPBF_CUDA_CHECK(cudaStreamSynchronize(stream));
}

// dst = the first n elements of src.
template <class T>
void copy_back(const DeviceBuffer<T>& src, std::size_t n, std::vector<T>& dst, cudaStream_t stream) {
  dst.resize(n);
  if (n > 0) DFPBF_CUDA_CHECK(cudaMemcpyAsync(dst.data(), src.data(), n * sizeof(T), cudaMemcpyDeviceToHost, stream));
  DFPBF_CUDA_CHECK(cudaStreamSynchronize(stream));
}

}  // namespace dfpbf
