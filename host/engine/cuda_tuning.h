// The CUDA backend's environment settings, read on the host so that their checks are tested
// where there is no GPU (README, "Environment"):
//   DFPBF_CUDA_LANES          threads of a warp sharing one particle's neighbour row: 1, 2, 4, 8, 16
//   DFPBF_CUDA_DETERMINISTIC  0 skips the grid sort's per-cell ordering (to measure its cost), 1 keeps it
//   DFPBF_CUDA_KERNEL_TIMES   1 times every kernel on its own (`dfpbf bench` prints them), 0 does not
//   DFPBF_CUDA_ROW_SCRATCH    1 keeps the neighbour count's hits for the fill to copy (one walk of
//                             the cells a step instead of two; same rows), 0 walks twice
#pragma once

namespace dfpbf {

struct CudaTuning {
  int lanes = 4;              // measured best at 73k and 1M on the H100 (bench/RESULTS.md)
  bool deterministic = true;  // bit-identical runs; costs < 1 % of a step
  bool kernel_times = false;  // an event pair around every launch (cuda/kernel_timer.cuh)
  // Off until it is measured faster on the GPU machine: it writes 448 bytes a particle more
  // (grid_phases.cuh, RowScratch) to save the fill's walk of the cells.
  bool row_scratch = false;
};

// From the variables' values (nullptr or "" = unset, the default). Throws
// std::invalid_argument naming the variable, the values allowed and the value given.
CudaTuning cuda_tuning_from(const char* lanes, const char* deterministic, const char* kernel_times = nullptr,
                            const char* row_scratch = nullptr);

// From the process environment.
CudaTuning cuda_tuning_from_environment();

}  // namespace dfpbf
