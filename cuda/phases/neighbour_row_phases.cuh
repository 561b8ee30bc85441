// The phases that walk a particle's neighbour rows, as functors over the per-particle physics.
// A lane phase is called as phase(i, lanes, writes): on the GPU L threads share particle i
// (neighbour_lanes.cuh) and all must call it, only the one with `writes` stores; on the CPU one
// thread calls it with SingleLane and writes = true. A phase that returns a PhaseValue is
// reduced by the launcher (sum and max in a fixed order).
#pragma once

#include "cuda/core/host_device.cuh"
#include "cuda/core/vec3.cuh"
#include "cuda/physics/artificial_viscosity.cuh"
#include "cuda/physics/boundary_reaction.cuh"
#include "cuda/physics/density_constraint.cuh"
#include "cuda/physics/divergence_constraint.cuh"
#include "cuda/physics/neighbourhood.cuh"
#include "cuda/phases/phase_value.cuh"

#include <cstdint>

namespace dfpbf {

// Step 3, eq. (11), with the densities (eq. 5) at the same positions: the first density
// iteration takes them instead of walking the rows again (LambdaFromDensityPhase); also DFSPH's
// factor ([BK17] Algorithm 1 after the neighbour search).
struct AlphaDensityPhase {
  Neighbourhood nb;
  float epsilon;
  float* alpha;
  float* density;
  template <class Lanes>
  DFPBF_HD void operator()(uint32_t i, const Lanes& lanes, bool writes) const {
    const AlphaAndDensity a = alpha_and_density(i, nb, epsilon, lanes);
    if (!writes) return;
    alpha[i] = a.alpha;
    density[i] = a.density;
  }
};

// Algorithm A1 lines 4-7: the density (eq. 5), C_i, and lambda_i (eq. 11, with the warm start's
// carried share where `carried` is set); returns max(C_i, 0) for the mean and rho_i for the
// largest density.
struct DensityLambdaPhase {
  Neighbourhood nb;
  bool inequality;
  bool recompute_alpha;  // the PBF family: alpha at the current positions, every iteration
  float epsilon;
  float* alpha;
  float* lambda;
  float* density;
  float* carried;         // the warm start's buffers: null when solver.warm_start = 0
  float* multiplier_sum;
  template <class Lanes>
  DFPBF_HD PhaseValue operator()(uint32_t i, const Lanes& lanes, bool writes) const {
    const float rho = density_ratio(i, nb, lanes);
    const float a = recompute_alpha ? alpha_factor(i, nb, epsilon, lanes) : 0.0f;
    if (!writes) return kNoValue;
    if (recompute_alpha) alpha[i] = a;
    return from_density(i, rho);
  }
  // Lines 5-7 from rho_i (alpha[i] already set).
  DFPBF_HD PhaseValue from_density(uint32_t i, float rho) const {
    const float c = rho - 1.0f;
    density[i] = rho;
    float l;
    if (carried) {
      float carry = carried[i];
      l = warm_lambda(c, alpha[i], inequality, carry);
      carried[i] = carry;
      multiplier_sum[i] += l;
    } else {
      l = constraint_lambda(c, alpha[i], inequality);  // = warm_lambda with nothing carried
    }
    lambda[i] = l;
    return PhaseValue{c > 0.0f ? c : 0.0f, rho};
  }
};

// The first density iteration where density[i] already holds rho_i at the current positions
// (AlphaDensityPhase, and nothing moved since): DensityLambdaPhase without its walk.
struct LambdaFromDensityPhase {
  DensityLambdaPhase phase;  // recompute_alpha false
  DFPBF_HD PhaseValue operator()(uint32_t i) const { return phase.from_density(i, phase.density[i]); }
};

// Eq. (12), or eq. (20) with lambda^v: every correction from the same positions (Jacobi).
struct CorrectionPhase {
  Neighbourhood nb;
  const float* lambda;
  TensileCorrection scorr;
  Vec3* delta;
  template <class Lanes>
  DFPBF_HD void operator()(uint32_t i, const Lanes& lanes, bool writes) const {
    const Vec3 d = constraint_correction(i, nb, lambda, scorr, lanes);
    if (writes) delta[i] = d;
  }
};

// Step 6, eq. (6), into delta.
struct ViscosityPhase {
  Neighbourhood nb;
  const Vec3* v;
  const float* density;
  float dt, nu;
  Vec3* delta;
  template <class Lanes>
  DFPBF_HD void operator()(uint32_t i, const Lanes& lanes, bool writes) const {
    const Vec3 d = viscosity_delta(i, nb, v, density, dt, nu, lanes);
    if (writes) delta[i] = d;
  }
};

// Algorithm A2: C^v (eq. 14) and lambda^v (eq. 19) with the step's alpha; returns max(C^v, 0).
// DFSPH's divergence solver ([BK17] Algorithm 2) is the same measurement; it also sums lambda^v
// over the solve for its warm start (`lambda_sum`, null elsewhere).
struct DivergenceLambdaPhase {
  Neighbourhood nb;
  const Vec3* v;
  const float* alpha;
  float* lambda;
  float* divergence;
  float* lambda_sum = nullptr;
  template <class Lanes>
  DFPBF_HD PhaseValue operator()(uint32_t i, const Lanes& lanes, bool writes) const {
    const float cv = velocity_divergence(i, nb, v, lanes);
    if (!writes) return kNoValue;
    divergence[i] = cv;
    const float l = constraint_lambda(cv, alpha[i], true);
    lambda[i] = l;
    if (lambda_sum) lambda_sum[i] += l;
    return PhaseValue{cv > 0.0f ? cv : 0.0f, 0.0};
  }
};

// The fluid's impulse on one body from particle i's boundary terms (boundary_reaction.cuh),
// per particle, for an ordered sum.
struct BoundaryReactionPhase {
  Neighbourhood nb;
  const uint32_t* boundary_body;
  uint32_t body;
  const float* lambda_sum;           // Lambda_i
  const float* velocity_lambda_sum;  // Lambda^v_i
  float mass, inv_dt;
  Vec3* impulse;
  Vec3* moment;
  const Vec3* push = nullptr;         // the body clamp's pushes (BodyClampPhase); null: none
  const uint32_t* push_body = nullptr;
  template <class Lanes>
  DFPBF_HD void operator()(uint32_t i, const Lanes& lanes, bool writes) const {
    const float weight = mass * (lambda_sum[i] * inv_dt + velocity_lambda_sum[i]);
    ReactionImpulse r = boundary_reaction(i, nb, boundary_body, body, weight, lanes);
    if (!writes) return;
    if (push && push_body[i] == body) {
      const Vec3 j = (-mass * inv_dt) * push[i];  // push = dt dv: the momentum the clamp gave particle i
      r.impulse += j;
      r.moment += cross(nb.x[i], j);
    }
    impulse[i] = r.impulse;
    moment[i] = r.moment;
  }
};

}  // namespace dfpbf
