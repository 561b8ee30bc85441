// The trust region of the density solver (docs/physics.md, "A step that cannot explode"): the
// correction a particle applies in one iteration, (1 + omega) dx_i of eq. (13), is shortened to
// at most `max_length` (solver.max_correction particle radii). Eq. (12) is the Newton step of
// the linearised constraints; it is trustworthy only for a displacement small against the
// kernel's scale. A block that starts far from rest (27 % compressed at two walls) made the Jacobi
// corrections grow from 1.6 r to 25 r over seven iterations of one step, particles passed through
// each other (densities of 2.4 rho0) and the step threw them out at 60-150 m/s. In the shipped
// scenes it acts rarely: one correction in the quick-start run's 400 steps, at most 2 in a whole
// rDFPBF run of the paper's dam breaks (docs/physics.md).
#pragma once

#include "cuda/core/host_device.cuh"
#include "cuda/core/vec3.cuh"

namespace dfpbf {

// max_length <= 0 switches the bound off. `bounded` tells whether the step was shortened.
DFPBF_HD inline Vec3 bounded_correction(Vec3 step, float max_length, bool& bounded) {
  bounded = false;
  if (!(max_length > 0.0f)) return step;
  const float l2 = length_squared(step);
  if (!(l2 > max_length * max_length)) return step;
  bounded = true;
  return (max_length / sqrtf(l2)) * step;
}

}  // namespace dfpbf
