// DFSPH's own phases (cuda/physics/dfsph_solver.cuh): the density and factor at the step's
// positions, the warm start, and one density-solver measurement. The rest of DFSPH runs phases
// the position-based methods have too (DivergenceLambdaPhase with its sum, CorrectionPhase,
// AddScaledPhase).
// Lane phases as in neighbour_row_phases.cuh.
#pragma once

#include "cuda/core/host_device.cuh"
#include "cuda/core/vec3.cuh"
#include "cuda/physics/container_clamp.cuh"
#include "cuda/physics/density_constraint.cuh"
#include "cuda/physics/dfsph_solver.cuh"
#include "cuda/physics/divergence_constraint.cuh"
#include "cuda/physics/neighbourhood.cuh"
#include "cuda/physics/time_integration.cuh"
#include "cuda/phases/phase_value.cuh"

#include <cstdint>

namespace dfpbf {

// The start of a solve: the warm start's multiplier into lambda (its correction is applied next,
// as an iteration's would be), and the solve's sum starts from it. `density` set: the density
// solver (a particle is carried where it is predicted compressed); null: the divergence solver
// (where its density grows).
struct DfsphWarmStartPhase {
  Neighbourhood nb;
  const Vec3* v;
  const float* density;
  float dt;
  float carry;  // kDfsphWarmStart, times (dt / last dt)^2 for the density solver's sums
  float* sum;
  float* lambda;
  template <class Lanes>
  DFPBF_HD void operator()(uint32_t i, const Lanes& lanes, bool writes) const {
    const float div = velocity_divergence(i, nb, v, lanes);
    if (!writes) return;
    const bool acts = density ? dfsph_compression(density[i], div, dt) > 0.0f : div > 0.0f;
    const float l = dfsph_warm_multiplier(acts, sum[i], carry);
    lambda[i] = l;
    sum[i] = l;
  }
};

// [BK17] Algorithm 3 lines 4-6, one measurement: the predicted compression from the current
// velocities, lambda_i = s_i alpha_i, added to the solve's sum. Returns s_i for the mean and
// rho*_i / rho0 for the largest.
struct DfsphDensityPhase {
  Neighbourhood nb;
  const Vec3* v;
  const float* density;
  const float* alpha;
  float dt;
  float* lambda;
  float* sum;
  template <class Lanes>
  DFPBF_HD PhaseValue operator()(uint32_t i, const Lanes& lanes, bool writes) const {
    const float div = velocity_divergence(i, nb, v, lanes);
    if (!writes) return kNoValue;
    const float s = dfsph_compression(density[i], div, dt);
    const float l = s * alpha[i];
    lambda[i] = l;
    sum[i] += l;
    return PhaseValue{s, density[i] + dt * div};
  }
};

// [BK17] Algorithm 1, the non-pressure forces: v += dt g (the viscosity and the wind have their
// own phases).
struct AcceleratePhase {
  Vec3* v;
  Vec3 gravity;
  float dt;
  DFPBF_HD void operator()(uint32_t i) const { v[i] += dt * gravity; }
};

// [BK17] Algorithm 1, x* = x + dt v (advect_position()).
struct AdvectPhase {
  Vec3* v;
  const Vec3* x;
  Vec3* xp;
  float dt;
  ContainerClamp clamp;
  DFPBF_HD void operator()(uint32_t i) const { advect_position(v[i], x[i], xp[i], dt, clamp); }
};

}  // namespace dfpbf
