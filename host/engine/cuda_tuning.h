// The CUDA backend's two environment settings, read on the host so that their checks are
// tested where there is no GPU (README, "Environment"):
//   DFPBF_CUDA_LANES          threads of a warp sharing one particle's neighbour row: 1, 2, 4, 8, 16
//   DFPBF_CUDA_DETERMINISTIC  0 skips the grid sort's per-cell ordering (to measure its cost), 1 keeps it
#pragma once

namespace dfpbf {

struct CudaTuning {
  int lanes = 4;              // measured best at 73k and 1M on the H100 (bench/RESULTS.md)
  bool deterministic = true;  // bit-identical runs; costs < 1 % of a step
};

// From the two variables' values (nullptr or "" = unset, the default). Throws
// std::invalid_argument naming the variable, the values allowed and the value given.
CudaTuning cuda_tuning_from(const char* lanes, const char* deterministic);

// From the process environment.
CudaTuning cuda_tuning_from_environment();

}  // namespace dfpbf
