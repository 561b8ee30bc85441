// The phases that touch one particle's own state only (no neighbour rows), as functors over
// the per-particle physics: each backend launches them with its per-particle launcher
// (host/engine/parallel_for.h, cuda/launch_per_particle.cuh).
#pragma once

#include "cuda/core/atomic_index.cuh"
#include "cuda/core/host_device.cuh"
#include "cuda/core/vec3.cuh"
#include "cuda/physics/chebyshev.cuh"
#include "cuda/physics/container_clamp.cuh"
#include "cuda/physics/correction_bound.cuh"
#include "cuda/physics/density_constraint.cuh"
#include "cuda/physics/time_integration.cuh"
#include "cuda/physics/wind_field.cuh"
#include "cuda/phases/phase_value.cuh"

#include <cstdint>

namespace dfpbf {

// A4 lines 1-3.
struct PredictPhase {
  Vec3* v;
  const Vec3* x;
  Vec3* xp;
  Vec3 gravity;
  float dt;
  ContainerClamp clamp;
  DFPBF_HD void operator()(uint32_t i) const { predict_position(v[i], x[i], xp[i], gravity, dt, clamp); }
};

// A4 line 8.
struct VelocityUpdatePhase {
  const Vec3* x;
  const Vec3* xp;
  Vec3* v;
  float inv_dt;
  DFPBF_HD void operator()(uint32_t i) const { v[i] = velocity_from_positions(x[i], xp[i], inv_dt); }
};

// out[i] = in[perm[i]]: a per-particle array follows the grid sort.
template <class T>
struct GatherPhase {
  const uint32_t* perm;
  const T* in;
  T* out;
  DFPBF_HD void operator()(uint32_t i) const { out[i] = in[perm[i]]; }
};

// The warm start's carried share (docs/physics.md): carried = theta * sum, no lower than the
// floor (carried_multiplier), and the new sum starts from it.
struct CarryMultipliersPhase {
  float* carried;
  float* multiplier_sum;
  float theta;
  float floor;
  DFPBF_HD void operator()(uint32_t i) const {
    const float c = carried_multiplier(theta, multiplier_sum[i], floor);
    carried[i] = c;
    multiplier_sum[i] = c;
  }
};

// A1 line 11: x* += (1 + omega) dx (eq. 13), within the trust region (correction_bound.cuh) and
// with the container's collision response. A shortened correction is counted and the lowest
// grid index among them kept, for the run's log. Where the fluid's force on the bodies is
// collected, lambda_sum adds up the multiplier as applied (times 1 + omega and the shortening).
struct ApplyCorrectionPhase {
  Vec3* xp;
  const Vec3* delta;
  float scale;  // 1 + omega
  ContainerClamp clamp;
  float max_correction;
  uint32_t* bound_count;
  uint32_t* bound_first;
  const float* lambda;  // with lambda_sum: null when forces are not collected
  float* lambda_sum;
  DFPBF_HD void operator()(uint32_t i) const {
    bool bounded = false;
    const Vec3 full = scale * delta[i];
    const Vec3 step = bounded_correction(full, max_correction, bounded);
    xp[i] = clamp_to_container(xp[i] + step, clamp);
    if (bounded) {
      atomic_increment(bound_count);
      atomic_lower_to(bound_first, i);
    }
    if (lambda_sum) {
      const float shortened = bounded ? sqrtf(length_squared(step) / length_squared(full)) : 1.0f;
      lambda_sum[i] += scale * shortened * lambda[i];
    }
  }
};

// target += scale * delta (the viscosity's and the velocity solver's update, eq. 21); where
// forces are collected, lambda_sum adds up the velocity multiplier as applied.
struct AddScaledPhase {
  Vec3* target;
  const Vec3* delta;
  float scale;
  const float* lambda;
  float* lambda_sum;
  DFPBF_HD void operator()(uint32_t i) const {
    target[i] += scale * delta[i];
    if (lambda_sum) lambda_sum[i] += scale * lambda[i];
  }
};

// Chebyshev acceleration (chebyshev.cuh), after an iteration's ApplyCorrectionPhase: x* from
// its update and the positions of the iteration before last; `before_last` then takes the
// positions this iteration started from (`start`), for the next. The weight is the schedule's,
// advanced (chebyshev_advance) before this runs: on the host for the CPU backend, on the device
// for the CUDA backend, whose host does not wait for the errors.
struct ChebyshevPhase {
  Vec3* xp;
  Vec3* before_last;
  const Vec3* start;
  const ChebyshevSchedule* schedule;
  ContainerClamp clamp;
  DFPBF_HD void operator()(uint32_t i) const {
    xp[i] = chebyshev_position(xp[i], before_last[i], schedule->weight, clamp);
    before_last[i] = start[i];
  }
};

// dst = src, one particle a thread (the positions an iteration starts from, for ChebyshevPhase).
struct CopyPositionsPhase {
  const Vec3* src;
  Vec3* dst;
  DFPBF_HD void operator()(uint32_t i) const { dst[i] = src[i]; }
};

// A4 line 10, the wind (Algorithm A3) at x*, with the densities of the last density iteration.
struct WindPhase {
  Vec3* v;
  const Vec3* xp;
  const float* density;
  WindStep wind;
  DFPBF_HD void operator()(uint32_t i) const { v[i] += wind_velocity_change(xp[i], density[i], wind); }
};

// Step 9's checks: the largest speed, and the first particle (lowest grid index) that is not
// finite or outside the domain [lo, hi].
struct FinishCheckPhase {
  const Vec3* x;
  const Vec3* v;
  Vec3 lo, hi;
  uint32_t* fault;
  DFPBF_HD PhaseValue operator()(uint32_t i) const {
    const Vec3 p = x[i], u = v[i];
    const bool ok = is_finite(p) && is_finite(u) && p.x >= lo.x && p.y >= lo.y && p.z >= lo.z && p.x <= hi.x &&
                    p.y <= hi.y && p.z <= hi.z;
    if (!ok) atomic_lower_to(fault, i);
    return PhaseValue{0.0, static_cast<double>(length(u))};
  }
};

}  // namespace dfpbf
