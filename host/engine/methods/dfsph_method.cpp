#include "engine/methods/dfsph_method.h"

#include "cuda/physics/dfsph_solver.cuh"
#include "engine/methods/step_phases.h"

#include <algorithm>

namespace dfpbf {

namespace {

// [BK17] Algorithm 1, begun where its loop has the neighbour sets (so a step starts from x and v
// alone, as the driver's other methods do): neighbours, rho and alpha at x; the divergence solver
// (Algorithm 2); gravity, viscosity and the wind; the constant-density solver (Algorithm 3);
// x += dt v. The step size is the driver's (time.mode = cfl is [BK17]'s CFL step).
class DfsphMethod final : public TimeStepMethod {
 public:
  explicit DfsphMethod(const Scene& scene)
      : solver_(scene.solver), epsilon_(density_params(scene, true, false, false).epsilon),
        omega_(static_cast<float>(scene.solver.omega)) {}

  void substep(SubstepContext& c) override {
    Backend& b = c.backend;
    const float dt = static_cast<float>(c.dt);
    {
      // predict with dt = 0 is x* = x: the solvers work at the step's positions.
      PhaseScope t(b, Phase::predict);
      b.predict(0.0f);
    }
    ParticleFault outside;
    {
      PhaseScope t(b, Phase::grid);
      outside = b.build_neighbourhoods();
    }
    if (outside.found) c.fail(outside, "left the domain (outside the container grown by two support radii)");
    {
      PhaseScope t(b, Phase::alpha);
      b.compute_density_and_alpha(epsilon_);
    }
    solve_divergence(c, dt);
    {
      PhaseScope t(b, Phase::predict);
      b.accelerate(dt);
    }
    {
      PhaseScope t(b, Phase::viscosity);
      if (solver_.viscosity > 0.0) b.apply_viscosity(dt, static_cast<float>(solver_.viscosity));
    }
    {
      PhaseScope t(b, Phase::wind);
      if (c.wind) b.apply_wind(*c.wind);
    }
    solve_density(c, dt);
    {
      PhaseScope t(b, Phase::velocity);
      b.advect(dt);
    }
    finish_substep(c);
  }

 private:
  // Algorithm 2 under solver.divergence_error (dt times the mean density change rate over rho0,
  // SPlisHSPlasH's measure) and the velocity iteration bounds; 0 iterations switch it off.
  void solve_divergence(SubstepContext& c, float dt) {
    PhaseScope t(c.backend, Phase::divergence);
    if (solver_.max_velocity_iterations <= 0) return;
    c.backend.dfsph_start(DfsphSolver::divergence, dt, kDfsphWarmStart, omega_);
    const StopRule rule{solver_.divergence_error, solver_.min_velocity_iterations, solver_.max_velocity_iterations};
    const SolveResult v = c.backend.dfsph_solve(DfsphSolver::divergence, dt, omega_, rule);
    c.report.velocity_iterations += v.iterations;
    c.report.divergence_error = v.error;
  }

  // Algorithm 3 under solver.density_error (the mean predicted compression), at least two
  // iterations as in [BK17] and SPlisHSPlasH, and the second criterion on the largest. Its
  // multipliers grow with dt^2 (lambda = s alpha, s ~ dt^2 g / h for a resting column), so the warm
  // start scales the last step's by (dt / last dt)^2 under the CFL step.
  void solve_density(SubstepContext& c, float dt) {
    PhaseScope t(c.backend, Phase::density);
    const float ratio = last_dt_ > 0.0f ? dt / last_dt_ : 1.0f;
    c.backend.dfsph_start(DfsphSolver::density, dt, kDfsphWarmStart * ratio * ratio, omega_);
    last_dt_ = dt;
    const StopRule rule{solver_.density_error, std::max(2, solver_.min_density_iterations),
                        std::max(2, solver_.max_density_iterations),
                        solver_.max_density_error > 0.0 ? solver_.max_density_error : 1e300};
    const SolveResult d = c.backend.dfsph_solve(DfsphSolver::density, dt, omega_, rule);
    StepReport& r = c.report;
    r.density_iterations += d.iterations;
    r.density_error = d.error;
    r.density_max = std::max(r.density_max, d.max_density);
    r.density_capped = r.density_capped || (d.iterations >= rule.max_iterations && d.error > solver_.density_error);
  }

  SolverSettings solver_;
  float epsilon_;
  float omega_;
  float last_dt_ = 0.0f;
};

}  // namespace

std::unique_ptr<TimeStepMethod> make_dfsph_method(const Scene& scene) { return std::make_unique<DfsphMethod>(scene); }

}  // namespace dfpbf
