// The step driver: Algorithm A4 with the solver loops of Algorithms A1 and A2 and their stop
// rules, written once for every backend.
#pragma once

#include "engine/backend.h"
#include "engine/step_report.h"
#include "engine/wind_schedule.h"
#include "scene/sampling.h"
#include "scene/scene.h"

#include <memory>
#include <stdexcept>
#include <string>

namespace dfpbf {

// A NaN or an escaped particle: the message names the step and the particle.
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

EngineConfig make_engine_config(const Scene& scene);

class Simulation {
 public:
  Simulation(const Scene& scene, std::unique_ptr<Backend> backend);

  // One whole step; throws SimulationError on a NaN or an escaped particle.
  StepReport step();

  // Steps the scene asks for: time.steps, or enough fixed steps to cover time.duration.
  // For CFL steps the count is unknown in advance: run while time() < duration.
  bool done() const;
  long planned_steps() const;  // -1 when it depends on CFL steps
  double time() const { return time_; }
  long steps_done() const { return step_; }
  const Scene& scene() const { return scene_; }
  Backend& backend() { return *backend_; }

 private:
  double choose_dt();
  [[noreturn]] void fail(const ParticleFault& fault, const char* where) const;

  Scene scene_;
  std::unique_ptr<Backend> backend_;
  WindSchedule wind_;
  double time_ = 0.0;
  long step_ = 0;
  double velocity_max_ = 0.0;
};

}  // namespace dfpbf
