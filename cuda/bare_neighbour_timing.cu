#include "cuda/bare_neighbour_timing.cuh"

#include "cuda/core/cuda_check.cuh"
#include "cuda/phases/grid_phases.cuh"

#include <algorithm>
#include <vector>

namespace dfpbf {

double median_bare_neighbour_pass_ms(const GridView& fluid, const SphKernel& kernel, float* out, uint32_t n,
                                     int repeats, const ParticleLauncher& launch, cudaStream_t stream) {
  if (n == 0 || repeats <= 0) return 0.0;
  std::vector<double> times;
  cudaEvent_t a, b;
  DFPBF_CUDA_CHECK(cudaEventCreate(&a));
  DFPBF_CUDA_CHECK(cudaEventCreate(&b));
  for (int r = 0; r < repeats + 2; ++r) {  // two warm-up launches
    DFPBF_CUDA_CHECK(cudaEventRecord(a, stream));
    launch.each(n, BareNeighbourPhase{fluid, kernel, out}, "bare_pass");
    DFPBF_CUDA_CHECK(cudaEventRecord(b, stream));
    DFPBF_CUDA_CHECK(cudaEventSynchronize(b));
    float ms = 0.0f;
    DFPBF_CUDA_CHECK(cudaEventElapsedTime(&ms, a, b));
    if (r >= 2) times.push_back(ms);
  }
  DFPBF_CUDA_CHECK(cudaEventDestroy(a));
  DFPBF_CUDA_CHECK(cudaEventDestroy(b));
  std::sort(times.begin(), times.end());
  return times[times.size() / 2];
}

}  // namespace dfpbf
