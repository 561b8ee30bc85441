// The time-step and step-count bounds (time_bounds.h).
#include "scene/time_bounds.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace dfpbf {

namespace {

std::string num(double x) {
  if (!std::isfinite(x)) return "more than 1e+308";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3g", x);
  return buf;
}

std::string max_steps() { return std::to_string(static_cast<long long>(kMaxPlannedSteps)); }

double length(const glm::dvec3& v) { return std::hypot(std::hypot(v.x, v.y), v.z); }

// The engine's first step (Simulation::choose_dt): time.dt, or in cfl mode, where the fluid
// starts moving, the CFL step clamped to [dt_min, dt].
double first_step(const Scene& scene, double speed) {
  const TimeSettings& t = scene.time;
  if (t.mode == TimeStepMode::fixed || !(speed > 0.0)) return t.dt;
  return std::clamp(t.cfl_factor * 0.4 * scene.lattice_spacing() / speed, t.dt_min, t.dt);
}

}  // namespace

std::vector<SceneProblem> time_bound_problems(const Scene& scene) {
  std::vector<SceneProblem> out;
  const TimeSettings& t = scene.time;

  if (t.dt > kMaxTimeStep) {
    out.push_back({"time.dt", "expected a step of at most " + num(kMaxTimeStep) +
                                  " s (2000 times the paper's 0.005 s; a particle step is a fraction of a "
                                  "particle radius of motion), got " + num(t.dt)});
  } else {
    // Gravity alone, from rest: a block's own velocity is left out, since throwing water at a
    // wall fast enough to escape is a valid scene whose failure the run reports (exit 3).
    double speed = 0.0;
    for (const FluidBlock& b : scene.fluid_blocks) speed = std::max(speed, length(b.velocity));
    const double g = length(scene.gravity);
    const glm::dvec3 e = scene.container.max - scene.container.min;
    const double extent = std::max({e.x, e.y, e.z});
    const double dt = first_step(scene, speed);
    const double fall = 0.5 * g * dt * dt;
    if (!(fall <= extent)) {
      const double longest = std::sqrt(2.0 * extent / g);
      out.push_back({"time.dt", "a first step of " + num(dt) + " s would let a particle fall " + num(fall) +
                                    " m under gravity " + num(g) + " m/s^2, more than the container's largest " +
                                    "extent " + num(extent) + " m: it would cross the whole box in one step; " +
                                    "expected a step of at most " + num(longest) + " s at this gravity"});
    }
  }

  if (t.steps > 0) {
    if (t.steps > kMaxPlannedSteps) {
      out.push_back({"time.steps", "expected at most " + max_steps() + " steps, got " +
                                       std::to_string(t.steps)});
    }
    return out;  // time.steps decides the run's length; duration is not used
  }
  const double fewest = std::ceil(t.duration / t.dt - 1e-9);
  if (!(fewest <= kMaxPlannedSteps)) {
    out.push_back({"time.duration", num(t.duration) + " s at time.dt = " + num(t.dt) + " s would take " +
                                        num(fewest) + " steps; expected at most " + max_steps() +
                                        " steps (a shorter duration, a longer dt, or time.steps)"});
  } else if (t.mode == TimeStepMode::cfl) {
    const double most = std::ceil(t.duration / t.dt_min - 1e-9);
    if (!(most <= kMaxPlannedSteps)) {
      out.push_back({"time.dt_min", "a CFL run of time.duration = " + num(t.duration) + " s may take up to " +
                                        "duration / dt_min = " + num(most) + " steps at dt_min = " + num(t.dt_min) +
                                        " s; expected at most " + max_steps() +
                                        " steps (a larger dt_min or a shorter duration)"});
    }
  }
  return out;
}

}  // namespace dfpbf
