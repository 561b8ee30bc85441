// The seam between the step driver and a method (docs/architecture.md). The driver
// (simulation.h) owns time, the step size and its sub-steps, the wind's schedule, fault reports
// and outputs; a method owns the order of its phases within one (sub-)step and the stop rules of
// its solvers, and runs the phases on whichever backend it is given. SPlisHSPlasH's TimeStep
// subclasses are the model, without their singletons: everything a method needs arrives here.
#pragma once

#include "cuda/physics/wind_field.cuh"
#include "engine/backend.h"
#include "engine/step_report.h"
#include "scene/scene.h"

#include <functional>

namespace dfpbf {

struct SubstepContext {
  Backend& backend;
  double dt;               // this (sub-)step, s
  const WindStep* wind;    // the step's wind with its Delta v scaled to dt, or null outside a pulse
  StepReport& report;      // iterations are added, errors overwritten, density_max maximised
  // Reports a fault found by a phase (throws SimulationError naming the step and the particle);
  // `where` says what the particle did, e.g. "left the domain (...)".
  std::function<void(const ParticleFault&, const char* where)> fail;
};

class TimeStepMethod {
 public:
  virtual ~TimeStepMethod() = default;
  // One (sub-)step of c.dt: from x, v to the next x, v, on c.backend. It must end with
  // Backend::finish_step() and pass its fault to c.fail, and set c.report.velocity_max.
  virtual void substep(SubstepContext& c) = 0;
};

}  // namespace dfpbf
