// A typed device allocation that frees itself; grow() keeps the contents' capacity with slack
// so that arrays whose size changes a little each step (neighbour lists) are not reallocated
// every step.
#pragma once

#include "cuda/core/cuda_check.cuh"

#include <cstddef>
#include <utility>

namespace dfpbf {

template <class T>
class DeviceBuffer {
 public:
  DeviceBuffer() = default;
  explicit DeviceBuffer(std::size_t n) { resize(n); }
  ~DeviceBuffer() { release(); }
  DeviceBuffer(const DeviceBuffer&) = delete;
  DeviceBuffer& operator=(const DeviceBuffer&) = delete;
  DeviceBuffer(DeviceBuffer&& o) noexcept { swap(o); }
  DeviceBuffer& operator=(DeviceBuffer&& o) noexcept {
    swap(o);
    return *this;
  }

  // Exactly n elements (contents not kept).
  void resize(std::size_t n) {
    if (n == size_ && ptr_) return;
    release();
    if (n > 0) DFPBF_CUDA_CHECK(cudaMalloc(reinterpret_cast<void**>(&ptr_), n * sizeof(T)));
    size_ = capacity_ = n;
  }
  // At least n elements, with 1/16 slack on growth (contents not kept). The neighbour rows are
  // most of the device memory, so a quarter of slack (as before) was tens of bytes a particle;
  // a reallocation when a row total outgrows 1/16 costs one cudaFree/cudaMalloc.
  void grow(std::size_t n) {
    if (n <= capacity_ && ptr_) {
      size_ = n;
      return;
    }
    const std::size_t cap = n + n / 16 + 64;
    release();
    DFPBF_CUDA_CHECK(cudaMalloc(reinterpret_cast<void**>(&ptr_), cap * sizeof(T)));
    capacity_ = cap;
    size_ = n;
  }
  void swap(DeviceBuffer& o) noexcept {
    std::swap(ptr_, o.ptr_);
    std::swap(size_, o.size_);
    std::swap(capacity_, o.capacity_);
  }
  T* data() { return ptr_; }
  const T* data() const { return ptr_; }
  std::size_t size() const { return size_; }
  std::size_t bytes() const { return capacity_ * sizeof(T); }

 private:
  void release() {
    if (ptr_) cudaFree(ptr_);  // never fails for a valid pointer; nothing to report in a destructor
    ptr_ = nullptr;
    size_ = capacity_ = 0;
  }
  T* ptr_ = nullptr;
  std::size_t size_ = 0, capacity_ = 0;
};

}  // namespace dfpbf
