// The step's phase times on the GPU: one begin/end event pair a phase, read once a step in
// take(), so timing adds no synchronisation inside the step. N is the engine's phase count.
#pragma once

#include "cuda/core/cuda_check.cuh"

#include <cuda_runtime.h>

#include <array>

namespace dfpbf {

template <int N>
class PhaseEvents {
 public:
  PhaseEvents() {
    for (auto& e : begin_) DFPBF_CUDA_CHECK(cudaEventCreate(&e));
    for (auto& e : end_) DFPBF_CUDA_CHECK(cudaEventCreate(&e));
  }
  PhaseEvents(const PhaseEvents&) = delete;
  PhaseEvents& operator=(const PhaseEvents&) = delete;
  ~PhaseEvents() {
    // Nothing to report from a destructor; destroying valid events cannot fail.
    for (auto& e : begin_) cudaEventDestroy(e);
    for (auto& e : end_) cudaEventDestroy(e);
  }

  void begin(int k, cudaStream_t stream) {
    DFPBF_CUDA_CHECK(cudaEventRecord(begin_[k], stream));
    recorded_[k] = true;
  }
  void end(int k, cudaStream_t stream) { DFPBF_CUDA_CHECK(cudaEventRecord(end_[k], stream)); }

  // Milliseconds of each phase recorded since the last call (0 for the others).
  std::array<double, N> take() {
    std::array<double, N> t{};
    for (int k = 0; k < N; ++k) {
      if (!recorded_[k]) continue;
      DFPBF_CUDA_CHECK(cudaEventSynchronize(end_[k]));
      float ms = 0.0f;
      DFPBF_CUDA_CHECK(cudaEventElapsedTime(&ms, begin_[k], end_[k]));
      t[k] = ms;
      recorded_[k] = false;
    }
    return t;
  }

 private:
  std::array<cudaEvent_t, N> begin_{}, end_{};
  std::array<bool, N> recorded_{};
};

}  // namespace dfpbf
