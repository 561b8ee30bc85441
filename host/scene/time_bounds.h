// Bounds on the time stepping that no sensible scene comes near, checked once every value of a
// scene is valid (docs/scenes.md, "What the loader checks"): a step the engine's single precision
// and the single boundary layer can take, and a run that ends.
#pragma once

#include "scene/scene.h"
#include "scene/scene_problem.h"

#include <vector>

namespace dfpbf {

// The longest time.dt accepted, s: 2000 times the paper's 0.005 s. A particle step resolves
// motion over a fraction of a particle radius, which at any radius and any speed worth
// simulating is far below a second; above this Δt only feeds overflow (Δt = 1e308 is infinite
// in the engine's floats) or a step that skips the whole flow.
constexpr double kMaxTimeStep = 10.0;

// The most steps a run may plan: a billion steps of the smallest scene take days, and a count
// above it is a typing slip or a fuzzed value (duration 1e300) that would otherwise run forever.
constexpr double kMaxPlannedSteps = 1e9;

// The bounds the scene breaks, in the order a user would fix them:
// - time.dt > kMaxTimeStep;
// - a first step in which a particle falling from rest would cross the container's largest
//   extent, |g| Δt^2 / 2 > E (Δt the engine's first step: time.dt, or the CFL step where the
//   blocks start moving): the water would pass the single boundary layer, and every scene of
//   sense falls a small part of a particle radius in one step (1.2e-4 m at the paper's 5 ms);
// - more than kMaxPlannedSteps steps: time.steps, else time.duration / time.dt, and in cfl mode
//   also time.duration / time.dt_min, the most a CFL run can take.
std::vector<SceneProblem> time_bound_problems(const Scene& scene);

}  // namespace dfpbf
