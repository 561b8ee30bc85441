// The wind phase on the GPU (cuda/wind_field.cu): one thread per fluid particle around
// wind_velocity_change (cuda/physics/wind_field.cuh), which the CPU backend runs too.
#pragma once

#include "cuda/physics/wind_field.cuh"

#include <cuda_runtime.h>

#include <cstdint>

namespace dfpbf {

// v_i += Delta v_wind(x*_i, rho_i / rho0) for the n fluid particles, on `stream`.
void launch_wind_kernel(Vec3* v, const Vec3* xp, const float* density_ratio, uint32_t n, const WindStep& wind,
                        cudaStream_t stream);

}  // namespace dfpbf
