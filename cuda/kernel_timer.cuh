// Per-kernel device times without a profiler (DFPBF_CUDA_KERNEL_TIMES=1; the GPU machine has no
// Nsight Systems): an event pair around every launch of ParticleLauncher and around the named
// regions the backend marks (the grid sort, the scans), summed by name. The events cost a few
// microseconds of host time a launch and leave gaps of about one microsecond between kernels, so
// the phase times of a timed run are a little longer than an untimed one's; the kernels' own
// times are not affected. The pairs are read when asked (take()) or, past 4096 of them, at the
// next begin(), which waits for the device there: kernel times stay right, that step's phase
// times do not.
#pragma once

#include "cuda/core/kernel_time.cuh"

#include <cuda_runtime.h>

#include <vector>

namespace dfpbf {

class KernelTimer {
 public:
  explicit KernelTimer(cudaStream_t stream) : stream_(stream) {}
  KernelTimer(const KernelTimer&) = delete;
  KernelTimer& operator=(const KernelTimer&) = delete;
  ~KernelTimer();

  // Marks the start and the end of one launch or region on the stream; `name` must outlive the
  // timer (a string literal). Regions do not nest. end() throws nothing (it runs in TimedRegion's
  // destructor, also while an exception unwinds): a pair it cannot close is dropped at take().
  void begin(const char* name);
  void end() noexcept;
  // The times since the last take(), in the order the names were first seen; waits for the device.
  std::vector<KernelTime> take();

 private:
  struct Pending {
    const char* name;
    cudaEvent_t start, stop;
  };
  cudaEvent_t event();
  void collect();

  cudaStream_t stream_;
  std::vector<Pending> pending_;
  std::vector<cudaEvent_t> spare_;
  std::vector<KernelTime> totals_;
};

// Times one region where a timer is given (none: nothing).
class TimedRegion {
 public:
  TimedRegion(KernelTimer* timer, const char* name) : timer_(timer) {
    if (timer_) timer_->begin(name);
  }
  TimedRegion(const TimedRegion&) = delete;
  TimedRegion& operator=(const TimedRegion&) = delete;
  ~TimedRegion() {
    if (timer_) timer_->end();
  }

 private:
  KernelTimer* timer_;
};

}  // namespace dfpbf
