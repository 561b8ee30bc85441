#include "engine/methods/step_phases.h"

#include "engine/lattice_volume.h"
#include "engine/simulation.h"

#include <algorithm>

namespace dfpbf {

DensityParams density_params(const Scene& scene, bool inequality, bool recompute_alpha, bool tensile_correction) {
  const SolverSettings& s = scene.solver;
  const EngineConfig config = make_engine_config(scene);
  const float d0 = config.lattice_d0;
  DensityParams p{};
  p.omega = static_cast<float>(s.omega);
  p.epsilon = static_cast<float>(s.epsilon) * d0;
  p.inequality = inequality;
  p.recompute_alpha = recompute_alpha;
  p.scorr = TensileCorrection{0.0f, 1.0f, 0.0f};
  const float k = tensile_correction ? static_cast<float>(s.scorr_k) / (d0 + p.epsilon) : 0.0f;
  if (k > 0.0f) {
    const float dq = static_cast<float>(s.scorr_dq) * config.kernel.h;
    p.scorr = TensileCorrection{k, static_cast<float>(s.scorr_n), 1.0f / config.kernel.w(dq * dq)};
  }
  return p;
}

void predict_and_find_neighbours(SubstepContext& c) {
  const float dt = static_cast<float>(c.dt);
  {
    PhaseScope t(c.backend, Phase::predict);
    c.backend.predict(dt);
  }
  ParticleFault outside;
  {
    PhaseScope t(c.backend, Phase::grid);
    outside = c.backend.build_neighbourhoods();
  }
  if (outside.found) c.fail(outside, "left the domain (outside the container grown by two support radii)");
}

// The correction of the iteration whose measurement meets eta is still applied, as in A1.
void solve_density(SubstepContext& c, const SolverSettings& s, const DensityParams& p) {
  PhaseScope t(c.backend, Phase::density);
  c.backend.start_density_solve(p.omega);
  if (s.coarse_correction) c.backend.coarse_density_correction();
  const StopRule rule{s.density_error, s.min_density_iterations, s.max_density_iterations,
                      s.max_density_error > 0.0 ? s.max_density_error : 1e300};
  const SolveResult d = c.backend.density_solve(p, rule);
  // The density solve's reaction on the bodies with grad W_ib where the solve left x* (the body
  // clamp moves some of them next, and a particle pushed back out of a body would turn its
  // gradient around); the velocity solve's and the clamp's come in finish_substep.
  c.backend.accumulate_body_impulses(static_cast<float>(c.dt));
  c.backend.clamp_to_bodies(static_cast<float>(c.dt));
  StepReport& r = c.report;
  r.density_iterations += d.iterations;
  r.density_error = d.error;
  r.density_max = std::max(r.density_max, d.max_density);
  r.density_capped = r.density_capped || (d.iterations >= s.max_density_iterations && d.error > s.density_error);
}

// The wind (Algorithm A3) blows inside its pulse windows only; a scene without wind never calls
// the backend here.
void update_velocities(SubstepContext& c, const SolverSettings& s) {
  const float dt = static_cast<float>(c.dt);
  {
    PhaseScope t(c.backend, Phase::velocity);
    c.backend.update_velocities(dt);
  }
  {
    PhaseScope t(c.backend, Phase::viscosity);
    if (s.viscosity > 0.0) c.backend.apply_viscosity(dt, static_cast<float>(s.viscosity));
  }
  PhaseScope t(c.backend, Phase::wind);
  if (c.wind) c.backend.apply_wind(*c.wind);
}

void solve_divergence(SubstepContext& c, const SolverSettings& s) {
  PhaseScope t(c.backend, Phase::divergence);
  if (s.max_velocity_iterations <= 0) return;
  const SolveResult v = c.backend.velocity_solve(static_cast<float>(c.dt), static_cast<float>(s.omega),
                                                 StopRule{s.divergence_error, s.min_velocity_iterations,
                                                          s.max_velocity_iterations});
  c.report.velocity_iterations += v.iterations;
  c.report.divergence_error = v.error;
}

void finish_substep(SubstepContext& c) {
  FinishResult f;
  c.backend.accumulate_body_impulses(static_cast<float>(c.dt));
  {
    PhaseScope t(c.backend, Phase::finish);
    f = c.backend.finish_step();
  }
  if (f.fault.found) c.fail(f.fault, "left the domain (outside the container grown by one support radius)");
  c.report.velocity_max = f.velocity_max;
}

}  // namespace dfpbf
