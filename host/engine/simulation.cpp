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
  c.epsilon = static_cast<float>(scene.solver.epsilon) *
              lattice_constraint_denominator(c.kernel, static_cast<float>(scene.lattice_spacing()), c.fluid_volume);
  c.inequality = !uses_equality_constraint(scene.solver.method);
  c.recompute_alpha = uses_equality_constraint(scene.solver.method);
  c.scorr_k = static_cast<float>(scene.solver.scorr_k);
  c.scorr_n = static_cast<float>(scene.solver.scorr_n);
  c.scorr_dq = static_cast<float>(scene.solver.scorr_dq);
  c.warm_start = static_cast<float>(scene.solver.warm_start);
  return c;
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
  const SolverSettings& s = scene_.solver;
  const float omega = static_cast<float>(s.omega);
  Backend& b = *backend_;
  StepReport r;
  r.step = step_ + 1;
  r.dt = choose_dt();
  const float dt = static_cast<float>(r.dt);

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
      b.density_solve(omega, StopRule{s.density_error, s.min_density_iterations, s.max_density_iterations});
  b.phase_end(Phase::density);
  r.density_iterations = d.iterations;
  r.density_error = d.error;
  r.density_max = d.max_density;

  // Line 8.
  b.phase_begin(Phase::velocity);
  b.update_velocities(dt);
  b.phase_end(Phase::velocity);

  // Line 9.
  b.phase_begin(Phase::viscosity);
  if (s.viscosity > 0.0) b.apply_viscosity(dt, static_cast<float>(s.viscosity));
  b.phase_end(Phase::viscosity);

  // Line 10: the wind (Algorithm A3), inside its pulse windows only; a scene without wind never
  // calls the backend here, so its run is the same as before the wind existed.
  b.phase_begin(Phase::wind);
  const std::optional<WindStep> wind = wind_.at(step_, time_, r.dt);
  if (wind) b.apply_wind(*wind);
  b.phase_end(Phase::wind);
  r.wind = wind.has_value();

  // Line 11: the divergence-free solver, Algorithm A2.
  b.phase_begin(Phase::divergence);
  if (uses_divergence_solver(s.method) && s.max_velocity_iterations > 0) {
    const SolveResult v =
        b.velocity_solve(dt, omega, StopRule{s.divergence_error, s.min_velocity_iterations, s.max_velocity_iterations});
    r.velocity_iterations = v.iterations;
    r.divergence_error = v.error;
  }
  b.phase_end(Phase::divergence);

  b.phase_begin(Phase::finish);
  const FinishResult f = b.finish_step();
  b.phase_end(Phase::finish);
  if (f.fault.found) fail(f.fault, "left the domain (outside the container grown by one support radius)");

  velocity_max_ = f.velocity_max;
  r.velocity_max = f.velocity_max;
  ++step_;
  time_ += r.dt;
  r.time = time_;
  r.ms = b.take_phase_times();
  r.ms_total = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - wall_start).count();
  return r;
}

}  // namespace dfpbf
