// Position based fluids (Macklin & Mueller 2013) as the field runs it: the PBF family's phase
// order (no velocity solver, the gradient denominator recomputed every iteration).
#pragma once

#include "engine/time_step_method.h"

#include <memory>

namespace dfpbf {

// pbf and rpbf: the density constraint clamped at zero, C = max(rho/rho0 - 1, 0)
// (SPlisHSPlasH's TimeStepPBF); rpbf differs only in its default omega.
std::unique_ptr<TimeStepMethod> make_pbf_method(const Scene& scene);
// pbf_equality: Macklin & Mueller's equality constraint, acting on expanded particles too.
std::unique_ptr<TimeStepMethod> make_pbf_equality_method(const Scene& scene);

}  // namespace dfpbf
