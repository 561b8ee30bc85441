// DFSPH (Bender & Koschier, "Divergence-free SPH for incompressible and viscous fluids", TVCG
// 2017, [BK17]; SCA 2015 before it), written in the engine's units so that it shares the
// constraint gradients of section 2.3 (docs/physics.md, "DFSPH"). With m_j = rho0 V_j:
//   [BK17] eq. (11), the factor:  alpha_i = rho_i / (|sum_j m_j grad W_ij|^2 + sum_j |m_j grad W_ij|^2)
//   the stiffness over density:   kappa_i / rho_i = s_i / (dt^2 rho0 D_i),  D_i the denominator in V
// so the velocity change -dt sum_j m_j (kappa_i / rho_i + kappa_j / rho_j) grad W_ij of its
// Algorithms 2 and 3 is (1 / dt) sum_j V_j (lambda_i + lambda_j) grad W_ij with lambda_i = s_i a_i,
// a_i the engine's alpha_factor() (negative, eq. 11 of our paper): the position correction of
// eq. (12) (constraint_correction()) divided by dt. s_i is the density solver's predicted
// compression, the divergence solver's density change rate over rho0.
#pragma once

#include "cuda/core/host_device.cuh"

namespace dfpbf {

// Each solve starts from this share of the last step's summed multipliers where the particle is
// compressed now ([BK17]'s warm start; the half is SPlisHSPlasH's, its reference implementation).
constexpr float kDfsphWarmStart = 0.5f;

// [BK17] section 3.3: rho*_i / rho0 = rho_i / rho0 + dt sum_j V_j (v_i - v_j) . grad W_ij, and the
// density solver acts on compression only (the predicted density clamped at rest, as in
// SPlisHSPlasH): returns max(rho*_i / rho0 - 1, 0). `divergence` is velocity_divergence().
DFPBF_HD inline float dfsph_compression(float density_ratio, float divergence, float dt) {
  const float s = density_ratio + dt * divergence - 1.0f;
  return s > 0.0f ? s : 0.0f;
}

// The warm start's multiplier: the carried share of the last sum where the solver would act on
// the particle now, else nothing (a particle that is no longer compressed is not pushed).
DFPBF_HD inline float dfsph_warm_multiplier(bool acts, float last_sum, float carry) {
  return acts ? carry * last_sum : 0.0f;
}

// The velocity change of a correction dv = sum_j V (lambda_i + lambda_j) grad W_ij: (1 / dt) dv
// for the density solver's multipliers, dv for the divergence solver's (see the top), times
// 1 + omega (0 is DFSPH; other values relax it as eq. 13 and 21 do ours).
DFPBF_HD inline float dfsph_velocity_scale(bool density_solver, float dt, float omega) {
  return (1.0f + omega) * (density_solver ? 1.0f / dt : 1.0f);
}

}  // namespace dfpbf
