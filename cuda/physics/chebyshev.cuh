// Chebyshev semi-iterative acceleration of a Jacobi solve (Wang, "A Chebyshev semi-iterative
// approach for accelerating projective and position-based dynamics", SIGGRAPH Asia 2015), on the
// density solver's positions (docs/physics.md, "Chebyshev acceleration"): after iteration k's
// relaxed Jacobi update x^ of x*, x*_{k+1} = w_{k+1} (x^ - x*_{k-1}) + x*_{k-1}. Relaxed Jacobi
// carries a correction about one particle layer an iteration; the extrapolation carries it further.
#pragma once

#include "cuda/core/host_device.cuh"
#include "cuda/core/vec3.cuh"
#include "cuda/physics/container_clamp.cuh"

namespace dfpbf {

// Wang's weights for iteration k (0-based) of a solve: 1 for the first `delay` iterations, then
// 2 / (2 - rho^2), then 4 / (4 - rho^2 w_k) from the last weight w_k (Wang 2015).
DFPBF_HD inline float chebyshev_weight(int k, int delay, float rho, float last_weight) {
  if (k < delay) return 1.0f;
  if (k == delay) return 2.0f / (2.0f - rho * rho);
  return 4.0f / (4.0f - rho * rho * last_weight);
}

// Where the weights of a solve stand; all zeros (as start_density_solve() leaves it) is a fresh
// solve. count: iterations since the sequence (re)started; weight: the last one; last_error: the
// mean error the last iteration measured.
struct ChebyshevSchedule {
  int count;
  float weight;
  double last_error;
};

// The weight of the next iteration, whose measurement (before its correction) gave mean error
// `error`. With `restart`, an error above the last iteration's starts the sequence again from
// plain Jacobi iterations: the adaptive restart of accelerated methods (O'Donoghue & Candes 2015),
// here because the density solve is not the linear problem the weights assume (the inequality's
// active set changes, the trust region shortens corrections), and the extrapolation then
// amplifies what it should damp; without it the 1M tall column blew up at its second step
// (bench/RESULTS.md, "Issue 19").
DFPBF_HD inline float chebyshev_advance(ChebyshevSchedule& s, double error, int delay, float rho, bool restart) {
  if (restart && s.count > 0 && error > s.last_error) s.count = 0;
  s.weight = chebyshev_weight(s.count++, delay, rho, s.weight);
  s.last_error = error;
  return s.weight;
}

// One particle's extrapolation: `updated` is x^ (this iteration's update), `before_last` x*_{k-1}.
// A weight of exactly 1 leaves x^ as it is (no rounding). Kept inside the container as every
// correction is.
DFPBF_HD inline Vec3 chebyshev_position(Vec3 updated, Vec3 before_last, float weight, const ContainerClamp& clamp) {
  if (weight == 1.0f) return updated;
  return clamp_to_container(weight * (updated - before_last) + before_last, clamp);
}

}  // namespace dfpbf
