#include "cuda/kernel_timer.cuh"

#include "cuda/core/cuda_check.cuh"

#include <string>

namespace dfpbf {

namespace {
constexpr std::size_t kMaxPending = 4096;
}

KernelTimer::~KernelTimer() {
  // Nothing to report from a destructor; destroying valid events cannot fail.
  cudaStreamSynchronize(stream_);
  for (const Pending& p : pending_) {
    cudaEventDestroy(p.start);
    if (p.stop) cudaEventDestroy(p.stop);
  }
  for (cudaEvent_t e : spare_) cudaEventDestroy(e);
}

cudaEvent_t KernelTimer::event() {
  if (!spare_.empty()) {
    cudaEvent_t e = spare_.back();
    spare_.pop_back();
    return e;
  }
  cudaEvent_t e = nullptr;
  DFPBF_CUDA_CHECK(cudaEventCreate(&e));
  return e;
}

void KernelTimer::begin(const char* name) {
  if (pending_.size() >= kMaxPending) collect();
  const cudaEvent_t start = event();
  DFPBF_CUDA_CHECK(cudaEventRecord(start, stream_));
  pending_.push_back(Pending{name, start, nullptr});
}

void KernelTimer::end() noexcept {
  if (pending_.empty() || pending_.back().stop) return;  // no open pair: nothing to close
  cudaEvent_t stop = nullptr;
  if (!spare_.empty()) {
    stop = spare_.back();
    spare_.pop_back();
  } else if (cudaEventCreate(&stop) != cudaSuccess) {
    return;  // the pair stays open and is dropped at take()
  }
  if (cudaEventRecord(stop, stream_) != cudaSuccess) {
    spare_.push_back(stop);
    return;
  }
  pending_.back().stop = stop;
}

void KernelTimer::collect() {
  DFPBF_CUDA_CHECK(cudaStreamSynchronize(stream_));
  for (const Pending& p : pending_) {
    spare_.push_back(p.start);
    if (!p.stop) continue;  // left open by a failed launch or record (end()): no time to add
    float ms = 0.0f;
    DFPBF_CUDA_CHECK(cudaEventElapsedTime(&ms, p.start, p.stop));
    KernelTime* t = nullptr;
    for (KernelTime& k : totals_)
      if (k.name == p.name) t = &k;
    if (!t) {
      totals_.push_back(KernelTime{p.name, 0, 0.0});
      t = &totals_.back();
    }
    t->launches += 1;
    t->ms += ms;
    spare_.push_back(p.stop);
  }
  pending_.clear();
}

std::vector<KernelTime> KernelTimer::take() {
  collect();
  std::vector<KernelTime> out;
  out.swap(totals_);
  return out;
}

}  // namespace dfpbf
