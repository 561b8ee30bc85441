// DFPBF_HD marks the per-particle physics that both backends run: nvcc compiles it for host
// and device, a plain C++ compiler sees ordinary inline functions.
#pragma once

#if defined(__CUDACC__)
#define DFPBF_HD __host__ __device__
#else
#define DFPBF_HD
#endif
