#include "engine/cuda_tuning.h"

#include <cstdlib>
#include <stdexcept>
#include <string>

namespace dfpbf {

CudaTuning cuda_tuning_from(const char* lanes, const char* deterministic) {
  CudaTuning t;
  if (lanes && *lanes) {
    const std::string v = lanes;
    bool known = false;
    for (int l : {1, 2, 4, 8, 16})
      if (v == std::to_string(l)) {
        t.lanes = l;
        known = true;
      }
    if (!known)
      throw std::invalid_argument("DFPBF_CUDA_LANES: expected 1, 2, 4, 8 or 16 (threads a particle), got '" + v + "'");
  }
  if (deterministic && *deterministic) {
    const std::string v = deterministic;
    if (v != "0" && v != "1")
      throw std::invalid_argument("DFPBF_CUDA_DETERMINISTIC: expected 0 (skip the per-cell ordering) or 1 (keep it), got '" +
                                  v + "'");
    t.deterministic = v == "1";
  }
  return t;
}

CudaTuning cuda_tuning_from_environment() {
  return cuda_tuning_from(std::getenv("DFPBF_CUDA_LANES"), std::getenv("DFPBF_CUDA_DETERMINISTIC"));
}

}  // namespace dfpbf
