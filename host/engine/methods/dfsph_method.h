// Divergence-free SPH (Bender & Koschier 2015/2017), the paper's other comparison method
// (its Figure 8): a divergence solver and a constant-density solver on the velocities, each with
// its own stop rule and warm start (dfsph_method.cpp, docs/physics.md "DFSPH").
#pragma once

#include "engine/time_step_method.h"

#include <memory>

namespace dfpbf {

std::unique_ptr<TimeStepMethod> make_dfsph_method(const Scene& scene);

}  // namespace dfpbf
