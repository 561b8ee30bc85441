// The step driver: Algorithm A4 with the solver loops of Algorithms A1 and A2 and their stop
// rules, written once for every backend.
#pragma once

#include "engine/backend.h"
#include "engine/boundary_set.h"
#include "engine/method_registry.h"
#include "engine/rigid_bodies.h"
#include "engine/time_step_method.h"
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

// The update hook of a moving boundary (docs/architecture.md): asked before every step. The
// rigid bodies of the scenes with bodies move their boundary particles here; the static
// container needs none.
class BoundaryMotion {
 public:
  virtual ~BoundaryMotion() = default;
  // The step from `time` to `time + dt` is about to run, and `last` holds the fluid's force on
  // each body over the step before (zeros where forces are not collected). Move `boundary`
  // (positions and velocities; same particles and bodies) and return true, or return false when
  // nothing moved.
  virtual bool update(double time, double dt, const std::vector<BodyForce>& last, BoundaryInput& boundary) = 0;
};

class Simulation {
 public:
  // The scene's method comes from `methods`; throws std::invalid_argument when it is not there.
  Simulation(const Scene& scene, std::unique_ptr<Backend> backend, const MethodRegistry& methods = builtin_methods());

  // One whole step; throws SimulationError on a NaN or an escaped particle.
  StepReport step();

  // Steps the scene asks for: time.steps, or enough fixed steps to cover time.duration.
  // For CFL steps the count is unknown in advance: run while time() < duration.
  bool done() const;
  long planned_steps() const;  // -1 when it depends on CFL steps
  double time() const { return time_; }
  long steps_done() const { return step_; }
  const Scene& scene() const { return scene_; }
  // The hook is asked before each step from now on; `boundary` is the boundary as the backend
  // holds it now (for the container: the sampled boundary positions, at rest).
  void set_boundary_motion(std::unique_ptr<BoundaryMotion> motion, BoundaryInput boundary);
  // The scene's rigid bodies (docs/physics.md, "Rigid bodies") from the state the backend was
  // made from: the dynamic ones move before every step from now on. A scene with dynamic bodies
  // must have them attached before its first step (step() refuses otherwise).
  void attach_bodies(const InitialState& initial);
  const RigidBodies* bodies() const { return bodies_.get(); }
  // The fluid's force and torque on each body over the last step (boundary_reaction.cuh), where
  // the backend collects them (EngineConfig::collect_body_forces); else empty.
  const std::vector<BodyForce>& body_forces() const { return body_forces_; }
  Backend& backend() { return *backend_; }
  // The first step in which the density solver's trust region shortened a correction, with its
  // particle (correction_bound.cuh; the run logs it once); null while it never acted.
  const BoundReport* first_bound() const { return first_bound_.count > 0 ? &first_bound_ : nullptr; }
  long first_bound_step() const { return first_bound_step_; }

 private:
  double choose_dt();
  int choose_substeps(double dt) const;
  // One (sub-)step of dt, into r, with the step's wind (its Delta v scaled to dt, step 7).
  void substep(double dt, const std::optional<WindStep>& wind, StepReport& r);
  [[noreturn]] void fail(const ParticleFault& fault, const char* where) const;

  Scene scene_;
  std::unique_ptr<Backend> backend_;
  std::unique_ptr<TimeStepMethod> method_;
  WindSchedule wind_;
  double time_ = 0.0;
  long step_ = 0;
  double velocity_max_ = 0.0;
  std::unique_ptr<BoundaryMotion> motion_;
  std::unique_ptr<RigidBodies> bodies_;
  BoundaryInput boundary_;
  EngineConfig config_;
  std::vector<BodyForce> body_forces_;
  BoundReport first_bound_;
  long first_bound_step_ = 0;
};

// One line for the run's log about the first step in which the trust region acted: the step,
// how many corrections it shortened, and the first particle's neighbourhood (its density and
// alpha against a particle inside the resting lattice, its neighbour counts, how far it is from
// the nearest wall).
std::string describe_first_bound(const Simulation& sim);

}  // namespace dfpbf
