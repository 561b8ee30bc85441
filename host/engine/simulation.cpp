#include "engine/simulation.h"

#include "engine/lattice_volume.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

namespace dfpbf {

namespace {
Vec3 to_vec3(const glm::dvec3& v) {
  return Vec3{static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z)};
}
}  // namespace

EngineConfig make_engine_config(const Scene& scene) {
  EngineConfig c{};
  const KernelType type = scene.solver.kernel == KernelKind::cubic ? KernelType::cubic : KernelType::poly6_spiky;
  c.kernel = make_sph_kernel(type, static_cast<float>(scene.support_radius()));
  c.particle_radius = static_cast<float>(scene.particle_radius);
  c.fluid_volume = lattice_fluid_volume(c.kernel, static_cast<float>(scene.lattice_spacing()));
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
  const Vec3 inset{c.particle_radius, c.particle_radius, c.particle_radius};
  c.clamp = ContainerClamp{scene.clamp_to_container, c.container_min + inset, c.container_max - inset};
  const float d0 = lattice_constraint_denominator(c.kernel, static_cast<float>(scene.lattice_spacing()), c.fluid_volume);
  c.epsilon = static_cast<float>(scene.solver.epsilon) * d0;
  c.inequality = !uses_equality_constraint(scene.solver.method);
  c.recompute_alpha = recomputes_alpha(scene.solver.method);
  // s_corr in the units of lambda (docs/physics.md step 4.5), for the PBF family only.
  c.scorr_k = recomputes_alpha(scene.solver.method) ? static_cast<float>(scene.solver.scorr_k) / (d0 + c.epsilon) : 0.0f;
  c.scorr_n = static_cast<float>(scene.solver.scorr_n);
  c.scorr_dq = static_cast<float>(scene.solver.scorr_dq);
  c.warm_start = static_cast<float>(scene.solver.warm_start);
  c.max_correction = static_cast<float>(scene.solver.max_correction * scene.particle_radius);
  return c;
}

std::string describe_first_bound(const Simulation& sim) {
  const BoundReport* b = sim.first_bound();
  if (!b) return "";
  const Scene& scene = sim.scene();
  const EngineConfig c = make_engine_config(scene);
  const float d0 = lattice_constraint_denominator(c.kernel, static_cast<float>(scene.lattice_spacing()), c.fluid_volume);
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

Simulation::Simulation(const Scene& scene, std::unique_ptr<Backend> backend)
    : scene_(scene), backend_(std::move(backend)), wind_(scene) {
  velocity_max_ = backend_->max_speed();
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
  const double dt_sub = r.dt / r.substeps;
  for (int k = 0; k < r.substeps; ++k) substep(dt_sub, wind, r);
  ++step_;
  r.ms = backend_->take_phase_times();
  r.ms_total = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - wall_start).count();
  return r;
}

void Simulation::substep(double dt_double, const std::optional<WindStep>& wind, StepReport& r) {
  const SolverSettings& s = scene_.solver;
  const float omega = static_cast<float>(s.omega);
  Backend& b = *backend_;
  const float dt = static_cast<float>(dt_double);

  // Algorithm A4 lines 1-3.
  b.phase_begin(Phase::predict);
  b.predict(dt);
  b.phase_end(Phase::predict);

  // Lines 4-5: neighbour sets at x*, fixed for the step.
  b.phase_begin(Phase::grid);
  const ParticleFault outside = b.build_neighbourhoods();
  b.phase_end(Phase::grid);
  if (outside.found) fail(outside, "left the domain (outside the container grown by two support radii)");

  b.phase_begin(Phase::alpha);
  b.compute_alpha();
  b.phase_end(Phase::alpha);

  // Line 6: the constant-density solver, Algorithm A1. The correction of the iteration whose
  // measurement meets eta is still applied, as in the algorithm.
  b.phase_begin(Phase::density);
  b.start_density_solve(omega);
  const SolveResult d =
      b.density_solve(omega, StopRule{s.density_error, s.min_density_iterations, s.max_density_iterations,
                                      s.max_density_error > 0.0 ? s.max_density_error : 1e300});
  b.phase_end(Phase::density);
  r.density_iterations += d.iterations;
  r.density_error = d.error;
  r.density_max = std::max(r.density_max, d.max_density);
  r.density_capped = r.density_capped || (d.iterations >= s.max_density_iterations && d.error > s.density_error);

  // Line 8.
  b.phase_begin(Phase::velocity);
  b.update_velocities(dt);
  b.phase_end(Phase::velocity);

  // Line 9.
  b.phase_begin(Phase::viscosity);
  if (s.viscosity > 0.0) b.apply_viscosity(dt, static_cast<float>(s.viscosity));
  b.phase_end(Phase::viscosity);

  // Line 10: the wind (Algorithm A3), inside its pulse windows only; a scene without wind never
  // calls the backend here, so its run is the same as before the wind existed. Delta v is A3's
  // change per step of time.dt, scaled to this (sub-)step, so that the wind does the same per
  // simulated second however the step is split (docs/physics.md step 7).
  b.phase_begin(Phase::wind);
  if (wind) {
    WindStep w = *wind;
    const double scale = dt_double / scene_.time.dt;
    if (scale != 1.0) w.air_to_water = static_cast<float>(static_cast<double>(w.air_to_water) * scale);
    b.apply_wind(w);
  }
  b.phase_end(Phase::wind);

  // Line 11: the divergence-free solver, Algorithm A2.
  b.phase_begin(Phase::divergence);
  if (uses_divergence_solver(s.method) && s.max_velocity_iterations > 0) {
    const SolveResult v =
        b.velocity_solve(dt, omega, StopRule{s.divergence_error, s.min_velocity_iterations, s.max_velocity_iterations});
    r.velocity_iterations += v.iterations;
    r.divergence_error = v.error;
  }
  b.phase_end(Phase::divergence);

  b.phase_begin(Phase::finish);
  const FinishResult f = b.finish_step();
  b.phase_end(Phase::finish);
  if (f.fault.found) fail(f.fault, "left the domain (outside the container grown by one support radius)");
  // The particle's details only for the first report, which the run logs.
  const BoundReport bound = b.take_bound_report(first_bound_.count == 0);
  r.bounded_corrections += bound.count;
  if (bound.count > 0 && first_bound_.count == 0) {
    first_bound_ = bound;
    first_bound_step_ = step_ + 1;
  }

  velocity_max_ = f.velocity_max;
  r.velocity_max = f.velocity_max;
  time_ += dt_double;
  r.time = time_;
}

}  // namespace dfpbf
