#include "engine/cuda_tuning.h"

#include <cstdlib>
#include <stdexcept>
#include <string>

namespace dfpbf {

namespace {

// "0" or "1" of a switch variable; `what0` says what 0 means, for the message.
bool switch_value(const char* name, const std::string& v, const char* what0, const char* what1) {
  if (v != "0" && v != "1")
    throw std::invalid_argument(std::string(name) + ": expected 0 (" + what0 + ") or 1 (" + what1 + "), got '" + v +
                                "'");
  return v == "1";
}

}  // namespace

CudaTuning cuda_tuning_from(const char* lanes, const char* deterministic, const char* kernel_times,
                            const char* row_scratch) {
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
  if (deterministic && *deterministic)
    t.deterministic = switch_value("DFPBF_CUDA_DETERMINISTIC", deterministic, "skip the per-cell ordering", "keep it");
  if (kernel_times && *kernel_times)
    t.kernel_times = switch_value("DFPBF_CUDA_KERNEL_TIMES", kernel_times, "no per-kernel times", "time every kernel");
  if (row_scratch && *row_scratch)
    t.row_scratch = switch_value("DFPBF_CUDA_ROW_SCRATCH", row_scratch, "walk the cells twice for the rows",
                                 "keep the count's hits for the fill");
  return t;
}

CudaTuning cuda_tuning_from_environment() {
  return cuda_tuning_from(std::getenv("DFPBF_CUDA_LANES"), std::getenv("DFPBF_CUDA_DETERMINISTIC"),
                          std::getenv("DFPBF_CUDA_KERNEL_TIMES"), std::getenv("DFPBF_CUDA_ROW_SCRATCH"));
}

}  // namespace dfpbf
