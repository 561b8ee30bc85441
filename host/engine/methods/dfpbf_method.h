// Divergence-free position based fluids, the paper's method (Algorithm A4): the inequality
// density constraint (Algorithm A1) with alpha once a step, then the divergence-free velocity
// constraint (Algorithm A2). dfpbf and rdfpbf differ only in their default omega.
#pragma once

#include "engine/time_step_method.h"

#include <memory>

namespace dfpbf {

std::unique_ptr<TimeStepMethod> make_dfpbf_method(const Scene& scene);

}  // namespace dfpbf
