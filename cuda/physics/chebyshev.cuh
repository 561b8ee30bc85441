// Chebyshev semi-iterative acceleration of a Jacobi solve (Wang, "A Chebyshev semi-iterative
// approach for accelerating projective and position-based dynamics", SIGGRAPH Asia 2015), on the
// density solver's positions (docs/physics.md, "Chebyshev acceleration"): after iteration k's
// relaxed Jacobi update x^ of x*, x*_{k+1} = w_{k+1} (x^ - x*_{k-1}) + x*_{k-1}. Relaxed Jacobi
// carries a correction about one particle layer an iteration; the extrapolation carries it further.
#pragma once

#include <cstdint>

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
// solve. count: iterations since the sequence (re)started; weight: the last one; best: the
// smallest mean error since then; bounded_seen: the trust region's running count of shortened
// corrections as the last iteration left it.
struct ChebyshevSchedule {
  int count;
  float weight;
  double best;
  uint32_t bounded_seen;
  double last;  // the last iteration's mean error
  int held;     // plain iterations the adaptive start added since the (re)start
};

// An error this many times the smallest since the (re)start restarts the weights.
constexpr double kChebyshevRestartGrowth = 1.5;

// The adaptive start: where the delay is over, the weights wait (plain iterations) while the
// mean error is above hold_error (kChebyshevHoldFactor eta) or still fell to under half the last one, for at most
// kChebyshevLongestHold iterations. The weights assume the slow linear regime of a Jacobi
// iteration; a large compression being removed (blocks that overlap at the start, a drop) is not
// it, and extrapolating that removal carried particles past it: 7 of 100 random scenes gained
// energy in their first step with a fixed delay of 2, none with this rule, and the dam breaks
// keep the fixed delay's iterations (bench/RESULTS.md, "Issue 19: Chebyshev's adaptive start").
constexpr double kChebyshevHoldFactor = 10.0;
constexpr double kChebyshevFastFall = 0.5;
constexpr int kChebyshevLongestHold = 6;

// The weight of the next iteration, whose measurement (before its correction) gave mean error
// `error` and after whose correction the trust region's running count is `bounded`. With
// `restart`, the sequence starts again from plain Jacobi iterations where the error grew to
// kChebyshevRestartGrowth times its smallest since the (re)start, or where the trust region
// shortened a correction in this iteration: an adaptive restart (O'Donoghue & Candes 2015). The
// weights assume a linear iteration; the density solve is not one (the inequality's active set
// changes, the trust region shortens corrections), and where it departs far enough the
// extrapolation amplifies what it should damp. Without it the 1M tall column blew up at its
// second step; restarting at any rise of the error kept it stable but cost 50-100 % more
// iterations at 73k-298k, and the growth test alone let it blow up at step 19 (the mean error
// hides a local blow-up; the trust region sees it): bench/RESULTS.md, "Issue 19: Chebyshev".
// hold_error > 0 turns the adaptive start on (above).
DFPBF_HD inline float chebyshev_advance(ChebyshevSchedule& s, double error, uint32_t bounded, int delay, float rho,
                                        bool restart, double hold_error = 0.0) {
  const bool shortened = bounded != s.bounded_seen;
  s.bounded_seen = bounded;
  if (restart && s.count > 0 && (error > kChebyshevRestartGrowth * s.best || shortened)) s.count = 0;
  if (s.count == 0) s.held = 0;
  if (s.count == 0 || error < s.best) s.best = error;
  const double last = s.last;
  s.last = error;
  if (hold_error > 0.0 && s.count == delay && s.held < kChebyshevLongestHold &&
      (error > hold_error || error < kChebyshevFastFall * last)) {
    ++s.held;
    s.weight = 1.0f;
    return s.weight;
  }
  s.weight = chebyshev_weight(s.count++, delay, rho, s.weight);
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
