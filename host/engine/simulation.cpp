#include "engine/simulation.h"

#include "cuda/physics/chebyshev.cuh"
#include "engine/counting_sort_grid_cpu.h"
#include "engine/lattice_volume.h"
#include "engine/point_conversion.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

namespace dfpbf {

EngineConfig make_engine_config(const Scene& scene) {
  EngineConfig c{};
  const KernelType type = scene.solver.kernel == KernelKind::cubic ? KernelType::cubic : KernelType::poly6_spiky;
  c.kernel = make_sph_kernel(type, static_cast<float>(scene.support_radius()));
  c.particle_radius = static_cast<float>(scene.particle_radius);
  c.fluid_volume = lattice_fluid_volume(c.kernel, static_cast<float>(scene.lattice_spacing()));
  c.lattice_d0 = lattice_constraint_denominator(c.kernel, static_cast<float>(scene.lattice_spacing()), c.fluid_volume);
  c.boundary_volume_scale =
      scene.boundary_volume_calibrated
          ? calibrated_boundary_volume_scale(c.kernel, static_cast<float>(scene.lattice_spacing()),
                                             static_cast<float>(scene.boundary_spacing * scene.particle_radius),
                                             c.fluid_volume)
          : static_cast<float>(scene.boundary_volume_scale);
  c.gravity = to_vec3(scene.gravity);
  c.container_min = to_vec3(scene.container.min);
  c.container_max = to_vec3(scene.container.max);
  c.domain_margin = c.kernel.h;
  c.grid = make_solver_grid(c.container_min, c.container_max, c.kernel.h);
  c.particle_mass = static_cast<float>(scene.rest_density) * c.fluid_volume;
  const Vec3 inset{c.particle_radius, c.particle_radius, c.particle_radius};
  c.clamp = ContainerClamp{scene.clamp_to_container, c.container_min + inset, c.container_max - inset};
  c.warm_start = static_cast<float>(scene.solver.warm_start);
  // A multiplier of -C / D0 corrects a compression C in a particle inside the resting lattice.
  const double cap = scene.solver.warm_start_cap;
  c.warm_start_floor = cap > 0.0 ? static_cast<float>(-cap / c.lattice_d0) : -std::numeric_limits<float>::infinity();
  c.max_correction = static_cast<float>(scene.solver.max_correction * scene.particle_radius);
  if (scene.solver.coarse_correction) {
    c.coarse_sweeps = scene.solver.coarse_sweeps;
    c.coarse_omega = static_cast<float>(scene.solver.coarse_omega);
  }
  if (scene.solver.acceleration == "chebyshev") {
    c.chebyshev_rho = static_cast<float>(scene.solver.chebyshev_rho);
    c.chebyshev_delay = scene.solver.chebyshev_delay;
    c.chebyshev_restart = scene.solver.chebyshev_restart;
    c.chebyshev_hold_error = scene.solver.chebyshev_adaptive_start
                                 ? static_cast<float>(kChebyshevHoldFactor * scene.solver.density_error)
                                 : 0.0f;
  }
  c.collect_body_forces = scene.has_dynamic_bodies();
  // 0.05 r: body_clamp.cuh says why.
  c.body_clamp_margin = scene.clamp_to_container && !scene.bodies.empty() ? 0.05f * c.particle_radius : 0.0f;
  return c;
}

std::string describe_first_bound(const Simulation& sim) {
  const BoundReport* b = sim.first_bound();
  if (!b) return "";
  const Scene& scene = sim.scene();
  const EngineConfig c = make_engine_config(scene);
  const float d0 = c.lattice_d0;
  const double p[3] = {b->position.x, b->position.y, b->position.z};
  double wall = 1e300;
  int axis = 0;
  bool at_max = false;
  for (int a = 0; a < 3; ++a) {
    const double lo = p[a] - scene.container.min[a], hi = scene.container.max[a] - p[a];
    if (lo < wall) wall = lo, axis = a, at_max = false;
    if (hi < wall) wall = hi, axis = a, at_max = true;
  }
  char buf[600];
  std::snprintf(buf, sizeof buf,
                "step %ld: the density solver's trust region (solver.max_correction = %g r) shortened %u "
                "corrections; the first, fluid particle %u at (%.4g, %.4g, %.4g) m: rho/rho0 = %.4f, alpha D0 = %.3f "
                "(-1 inside the resting lattice), %u fluid + %u boundary neighbours, %.2f r from the %s %c wall",
                sim.first_bound_step(), scene.solver.max_correction, b->count, b->id, p[0], p[1], p[2],
                b->density_ratio, b->alpha * d0, b->fluid_neighbours, b->boundary_neighbours,
                wall / scene.particle_radius, at_max ? "max" : "min", "xyz"[axis]);
  return buf;
}

namespace {
std::unique_ptr<TimeStepMethod> make_method(const Scene& scene, const MethodRegistry& methods) {
  const MethodEntry* entry = methods.find(scene.solver.method);
  if (!entry) {
    std::string known;
    for (const std::string& n : methods.names()) known += (known.empty() ? "" : ", ") + n;
    throw std::invalid_argument(scene.source_path + ": solver.method: no method \"" + scene.solver.method +
                                "\" (there are " + known + ")");
  }
  return entry->make(scene);
}
}  // namespace

Simulation::Simulation(const Scene& scene, std::unique_ptr<Backend> backend, const MethodRegistry& methods)
    : scene_(scene), backend_(std::move(backend)), method_(make_method(scene, methods)), wind_(scene),
      config_(make_engine_config(scene)) {
  velocity_max_ = backend_->max_speed();
}

void Simulation::set_boundary_motion(std::unique_ptr<BoundaryMotion> motion, BoundaryInput boundary) {
  motion_ = std::move(motion);
  boundary_ = std::move(boundary);
}

void Simulation::attach_bodies(const InitialState& initial) {
  if (initial.bodies.size() != scene_.bodies.size())
    throw std::invalid_argument("attach_bodies: the state has " + std::to_string(initial.bodies.size()) +
                                " bodies and the scene " + std::to_string(scene_.bodies.size()));
  bodies_ = std::make_unique<RigidBodies>(scene_, initial);
}

long Simulation::planned_steps() const {
  if (scene_.time.steps > 0) return scene_.time.steps;
  if (scene_.time.mode == TimeStepMode::cfl) return -1;
  return static_cast<long>(std::ceil(scene_.time.duration / scene_.time.dt - 1e-9));
}

bool Simulation::done() const {
  const long planned = planned_steps();
  if (planned >= 0) return step_ >= planned;
  return time_ >= scene_.time.duration - 1e-12;
}

double Simulation::choose_dt() {
  const TimeSettings& t = scene_.time;
  if (t.mode == TimeStepMode::fixed || velocity_max_ <= 0.0) return t.dt;
  const double cfl = t.cfl_factor * 0.4 * scene_.lattice_spacing() / velocity_max_;
  return std::clamp(cfl, t.dt_min, t.dt);
}

// docs/physics.md step 0: enough equal sub-steps that the fastest particle moves at most
// max_courant lattice spacings in one.
int Simulation::choose_substeps(double dt) const {
  const TimeSettings& t = scene_.time;
  if (!(t.max_courant > 0.0)) return 1;
  const double moves = velocity_max_ * dt / (t.max_courant * scene_.lattice_spacing());
  const double n = std::isfinite(moves) ? std::ceil(moves) : static_cast<double>(t.max_substeps);
  return static_cast<int>(std::clamp(n, 1.0, static_cast<double>(t.max_substeps)));
}

void Simulation::fail(const ParticleFault& f, const char* where) const {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "step %ld (t = %.4f s): fluid particle %u %s: position (%.6g, %.6g, %.6g) m, velocity (%.6g, %.6g, %.6g) m/s",
                step_ + 1, time_, f.id,
                f.not_finite ? "became NaN or infinite" : where,
                f.position.x, f.position.y, f.position.z, f.velocity.x, f.velocity.y, f.velocity.z);
  throw SimulationError(buf);
}

StepReport Simulation::step() {
  const auto wall_start = std::chrono::steady_clock::now();
  StepReport r;
  r.step = step_ + 1;
  r.dt = choose_dt();
  r.substeps = choose_substeps(r.dt);
  r.density_max = 0.0;
  // The wind's pulse window and noise draw are the whole step's (Algorithm A3 counts steps).
  const std::optional<WindStep> wind = wind_.at(step_, time_, r.dt);
  r.wind = wind.has_value();
  if (motion_ && motion_->update(time_, r.dt, body_forces_, boundary_))
    backend_->set_boundary(prepare_boundary(config_, boundary_));
  if (scene_.has_dynamic_bodies()) {
    if (!bodies_)
      throw std::logic_error(scene_.source_path + ": the scene has dynamic bodies: call attach_bodies() before step()");
    backend_->set_body_poses(bodies_->advance(r.dt, body_forces_));
  }
  const double dt_sub = r.dt / r.substeps;
  for (int k = 0; k < r.substeps; ++k) substep(dt_sub, wind, r);
  body_forces_.clear();
  for (const BodyImpulse& j : backend_->take_body_impulses()) {
    BodyForce f;
    for (int a = 0; a < 3; ++a) f.force[a] = j.impulse[a] / r.dt, f.torque[a] = j.moment[a] / r.dt;
    body_forces_.push_back(f);
  }
  ++step_;
  r.ms = backend_->take_phase_times();
  r.ms_total = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - wall_start).count();
  return r;
}

void Simulation::substep(double dt, const std::optional<WindStep>& wind, StepReport& r) {
  // Delta v is A3's change per step of time.dt, scaled to this (sub-)step, so that the wind does
  // the same per simulated second however the step is split (docs/physics.md step 7).
  std::optional<WindStep> scaled = wind;
  const double scale = dt / scene_.time.dt;
  if (scaled && scale != 1.0) scaled->air_to_water = static_cast<float>(static_cast<double>(scaled->air_to_water) * scale);
  SubstepContext c{*backend_, dt, scaled ? &*scaled : nullptr, r,
                   [this](const ParticleFault& f, const char* where) { fail(f, where); }};
  method_->substep(c);

  // The particle's details only for the first report, which the run logs.
  const BoundReport bound = backend_->take_bound_report(first_bound_.count == 0);
  r.bounded_corrections += bound.count;
  if (bound.count > 0 && first_bound_.count == 0) {
    first_bound_ = bound;
    first_bound_step_ = step_ + 1;
  }
  velocity_max_ = r.velocity_max;
  time_ += dt;
  r.time = time_;
}

}  // namespace dfpbf
