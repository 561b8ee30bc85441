// Every CUDA call is checked; a failure throws with the call, the file and the line, so that
// the program can say what went wrong instead of carrying on with garbage.
#pragma once

#include <cuda_runtime.h>

#include <stdexcept>
#include <string>

namespace dfpbf {

class CudaError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline void cuda_check(cudaError_t e, const char* what, const char* file, int line) {
  if (e != cudaSuccess) {
    throw CudaError(std::string("CUDA error: ") + cudaGetErrorString(e) + " in " + what + " (" + file + ":" +
                    std::to_string(line) + ")");
  }
}

}  // namespace dfpbf

#define DFPBF_CUDA_CHECK(call) ::dfpbf::cuda_check((call), #call, __FILE__, __LINE__)
// After a kernel launch: launch errors always; with DFPBF_CUDA_DEBUG, also a synchronise so
// that an error in the kernel itself is reported at its launch.
#if defined(DFPBF_CUDA_DEBUG)
#define DFPBF_CUDA_LAUNCHED(name)                               \
  do {                                                          \
    DFPBF_CUDA_CHECK(cudaGetLastError());                       \
    DFPBF_CUDA_CHECK(cudaDeviceSynchronize());                  \
  } while (0)
#else
#define DFPBF_CUDA_LAUNCHED(name) DFPBF_CUDA_CHECK(cudaGetLastError())
#endif
