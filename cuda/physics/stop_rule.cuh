// The stop rule of Algorithms A1 and A2, written once for the host driver and for the CUDA
// backend's on-device loop: iterate while the error is above the threshold (or fewer than the
// minimum iterations ran), never more than the maximum. The iteration whose error meets the
// threshold still applies its correction.
#pragma once

#include "cuda/core/host_device.cuh"

namespace dfpbf {

struct StopRule {
  double threshold;    // eta (density) or eta_v (divergence)
  int min_iterations;  // at least this many
  int max_iterations;  // at most this many (>= 1)
  // The density solver's second criterion (solver.max_density_error, not in the paper): go on
  // while the largest rho_i / rho0 - 1 is above this, too; huge (the default) switches it off.
  double largest_threshold = 1e300;
};

// After `done` iterations whose last mean error was `error` and largest `largest`: run another?
DFPBF_HD inline bool keep_iterating(const StopRule& rule, double error, int done, double largest = 0.0) {
  return (error > rule.threshold || largest > rule.largest_threshold || done < rule.min_iterations) &&
         done < rule.max_iterations;
}

// Exactly one iteration, whatever its error (the single-iteration entry points and tests).
DFPBF_HD inline StopRule one_iteration() { return StopRule{0.0, 1, 1}; }

}  // namespace dfpbf
