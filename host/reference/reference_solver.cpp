// The independent CPU reference: docs/physics.md read literally, in double precision, with
// plain loops. Nothing here is shared with the engine (host/engine/, cuda/): the kernels, the
// lattice volume, the neighbour search and every sum are written out again on purpose, so that
// a mistake in one is not silently repeated in the other. The work is split by job:
//   reference_kernels.cpp     the kernels
//   reference_neighbours.cpp  the neighbour search (step 2)
//   reference_setup.cpp       the fluid volume, lattice constants and boundary volumes
//   reference_density.cpp     the density solver (steps 3-4)
//   reference_velocity.cpp    velocities, viscosity, wind and the velocity solver (steps 5-8)
//   reference_methods.cpp     which of them each method runs
//   reference_dfsph.cpp       DFSPH's step
//   reference_rigid_bodies.cpp  the rigid bodies' motion and contacts
// and this file, the step driver (Algorithm A4) with its checks.
#include "reference/reference_methods.h"
#include "reference/reference_solver.h"

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace dfpbf::reference {
namespace {

bool finite(const glm::dvec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

std::string format_vec(const glm::dvec3& v) {
  std::ostringstream s;
  s.precision(9);
  s << "(" << v.x << ", " << v.y << ", " << v.z << ")";
  return s.str();
}

double largest_speed(const std::vector<glm::dvec3>& v) {
  double vmax = 0.0;
  for (const auto& u : v) vmax = std::max(vmax, glm::length(u));
  return vmax;
}

}  // namespace

// One whole step of Algorithm A4, docs/physics.md steps 0-9, in equal sub-steps where step 0
// asks for them.
ReferenceStepReport ReferenceSolver::step() {
  const long step_number = step_ + 1;  // 1 for the first step, as the engine counts
  const TimeSettings& ts = scene_.time;
  ReferenceStepReport report;

  // 0. Time step: fixed, or CFL dt = clamp(c 0.4 2r / max|v|, dt_min, dt); dt when at rest.
  const double vmax = largest_speed(v_);
  double dt = ts.dt;
  if (ts.mode == TimeStepMode::cfl && vmax > 0.0) {
    const double dt_cfl = ts.cfl_factor * 0.4 * scene_.lattice_spacing() / vmax;
    // max then min: if dt_min were above dt, the upper bound dt wins.
    dt = std::min(std::max(dt_cfl, ts.dt_min), ts.dt);
  }
  report.dt = dt;
  // Sub-steps: the fastest particle moves at most max_courant spacings in one; at most
  // max_substeps.
  int n = 1;
  if (ts.max_courant > 0.0) {
    const double moves = vmax * dt / (ts.max_courant * scene_.lattice_spacing());
    const double want = std::isfinite(moves) ? std::ceil(moves) : static_cast<double>(ts.max_substeps);
    n = static_cast<int>(std::min(std::max(want, 1.0), static_cast<double>(ts.max_substeps)));
  }
  report.substeps = n;

  // 7's pulse window and noise draw are the whole step's (Algorithm A3's counters advance once a
  // step); each sub-step applies the step's Delta v scaled by dt_sub / time.dt.
  PulseCounter::Blow blow{false, 0};
  if (scene_.wind.enabled) blow = wind_pulses_.step(time_, dt);
  report.wind = blow.on;

  // The dynamic bodies move once, over the whole step, with the fluid's force of the step before
  // (docs/physics.md, "A dynamic body's step"); the step's sub-steps see them where they land.
  if (rigid_.any_dynamic()) move_bodies(dt);

  // The boundary's impulse over the sub-steps, as a mean force over the whole step, in all and
  // by body.
  impulse_ = angular_impulse_ = glm::dvec3(0.0);
  for (std::size_t b = 0; b < body_impulse_.size(); ++b) body_impulse_[b] = body_angular_impulse_[b] = glm::dvec3(0.0);
  dt_ = dt / n;
  for (int k = 0; k < n; ++k) substep(step_number, blow, report);
  force_ = impulse_ / dt;
  torque_ = angular_impulse_ / dt;
  for (std::size_t b = 0; b < body_impulse_.size(); ++b) {
    body_force_[b] = body_impulse_[b] / dt;
    body_torque_[b] = body_angular_impulse_[b] / dt;
  }
  step_ = step_number;
  return report;
}

// Steps 1-5 of every dynamic body (scene body k is body k + 1 of the boundary), with F and tau
// of the last step (zero before the first), then its particles' x_b and v_b. The volumes stay:
// each body's are its own layer's (init_boundary_volumes), which moves rigidly.
void ReferenceSolver::move_bodies(double dt) {
  const std::vector<glm::dvec3> force(body_force_.begin() + 1, body_force_.end());
  const std::vector<glm::dvec3> torque(body_torque_.begin() + 1, body_torque_.end());
  rigid_.advance(dt, force, torque);
  rigid_.place_particles(xb_, ub_);
}

// Steps 1-9 once, with dt_.
void ReferenceSolver::substep(long step_number, const PulseCounter::Blow& blow, ReferenceStepReport& report) {
  if (reference_method(scene_.solver.method).dfsph) {
    dfsph_substep(report, blow);
    x_ = xp_;
    check_state(step_number);
    report.velocity_max = largest_speed(v_);
    time_ += dt_;
    return;
  }
  predict();

  // 2-3. Neighbour sets at x*, alpha at x*.
  find_neighbours();
  compute_alpha();

  // 4. Density solver, then the body clamp (4.7).
  solve_density(report);
  clamp_to_bodies();

  // 5. Velocity from the corrected positions; 6. artificial viscosity.
  update_velocities();
  apply_viscosity();

  // 7. Wind, inside its pulse windows, scaled to this sub-step.
  if (blow.on) apply_wind(blow.seed, dt_ / scene_.time.dt);

  // 8. Divergence solver, DFPBF/rDFPBF only.
  solve_velocity(report);

  // 9. x_i = x*_i.
  x_ = xp_;

  check_state(step_number);
  report.velocity_max = largest_speed(v_);
  report.bounded_corrections += bounded_corrections_;
  bounded_corrections_ = 0;
  time_ += dt_;
}

// 1. Predict (A4 lines 1-3): v_i += dt g; x*_i = x_i + dt v_i, each coordinate kept within
// [min + r, max - r] of the container when the clamp is on (docs/physics.md step 1).
void ReferenceSolver::predict() {
  const double r = scene_.particle_radius;
  for (std::size_t i = 0; i < x_.size(); ++i) {
    v_[i] += dt_ * scene_.gravity;
    xp_[i] = x_[i] + dt_ * v_[i];
    if (scene_.clamp_to_container) {
      for (int a = 0; a < 3; ++a) {
        xp_[i][a] = std::min(std::max(xp_[i][a], scene_.container.min[a] + r), scene_.container.max[a] - r);
      }
    }
  }
}

// 4. The loop goes on while (err_k > eta or k < min_iter) and k < max_iter; the correction of
// the iteration whose measurement met eta is still applied (Algorithm A1 measures, corrects,
// then tests), so at least one iteration always runs.
void ReferenceSolver::solve_density(ReferenceStepReport& report) {
  const SolverSettings& sv = scene_.solver;
  start_density_solve();
  if (sv.coarse_correction) coarse_correction();
  // The second criterion (not in the paper, solver.max_density_error > 0): also go on while the
  // largest rho_i / rho0 - 1 of the iteration's measurement is above it.
  const double largest = sv.max_density_error > 0.0 ? sv.max_density_error : 1e300;
  int k = 0;
  double err = 0.0, rmax = 0.0;
  // Chebyshev acceleration (docs/physics.md): after iteration k's update, x* = w (x* - x*_{k-1})
  // + x*_{k-1}, w = 1 for the first `delay` iterations, then 2 / (2 - rho^2), then
  // 4 / (4 - rho^2 w_last); kept inside the container as every correction is. With the restart,
  // the count j since the sequence began starts again at 0 wherever an iteration's mean error is
  // above 1.5 times the smallest since then, or the trust region shortened one of its corrections.
  const bool chebyshev = sv.acceleration == "chebyshev";
  const double rho2 = sv.chebyshev_rho * sv.chebyshev_rho;
  double weight = 1.0, best = 0.0, last = 0.0;
  int j = 0, held = 0;
  std::vector<glm::dvec3> start, before_last;
  do {
    if (chebyshev) start = xp_;
    const long bounded_before = bounded_corrections_;
    err = density_iteration();
    if (chebyshev) {
      if (sv.chebyshev_restart && j > 0 && (err > 1.5 * best || bounded_corrections_ != bounded_before)) j = 0;
      if (j == 0) held = 0;
      if (j == 0 || err < best) best = err;
      const double previous = last;
      last = err;
      // The adaptive start: plain iterations while the error is far from eta or still falls fast.
      if (sv.chebyshev_adaptive_start && j == sv.chebyshev_delay && held < 6 &&
          (err > 10.0 * sv.density_error || err < 0.5 * previous)) {
        ++held;
      } else {
        weight = j < sv.chebyshev_delay    ? 1.0
                 : j == sv.chebyshev_delay ? 2.0 / (2.0 - rho2)
                                           : 4.0 / (4.0 - rho2 * weight);
        if (weight != 1.0) extrapolate(before_last, weight);
        ++j;
      }
      before_last = start;
    }
    ++k;
    rmax = 0.0;  // rho_ holds this iteration's measurement (4.1)
    for (double rho : rho_) rmax = std::max(rmax, rho);
  } while ((err > sv.density_error || rmax - 1.0 > largest || k < sv.min_density_iterations) &&
           k < sv.max_density_iterations);
  report.density_iterations += k;
  report.density_error = err;
  report.density_capped = report.density_capped || (k >= sv.max_density_iterations && err > sv.density_error);
  report.density_max = std::max(report.density_max, rmax);
}

void ReferenceSolver::extrapolate(const std::vector<glm::dvec3>& before_last, double weight) {
  const double r = scene_.particle_radius;
  for (std::size_t i = 0; i < xp_.size(); ++i) {
    glm::dvec3 p = weight * (xp_[i] - before_last[i]) + before_last[i];
    if (scene_.clamp_to_container)
      for (int a = 0; a < 3; ++a) p[a] = std::min(std::max(p[a], scene_.container.min[a] + r), scene_.container.max[a] - r);
    xp_[i] = p;
  }
}

// 8. The same loop rule with eta_v, for the methods that run the velocity solver.
void ReferenceSolver::solve_velocity(ReferenceStepReport& report) {
  const SolverSettings& sv = scene_.solver;
  if (!reference_method(sv.method).velocity_solver) {
    report.divergence_error = std::numeric_limits<double>::quiet_NaN();
    return;
  }
  int k = 0;
  double err = 0.0;
  do {
    err = velocity_iteration();
    ++k;
  } while ((err > sv.divergence_error || k < sv.min_velocity_iterations) &&
           k < sv.max_velocity_iterations);
  report.velocity_iterations += k;
  report.divergence_error = err;
}

// Checks every sub-step: non-finite state, or a fluid particle outside the container grown by h.
void ReferenceSolver::check_state(long step_number) const {
  const glm::dvec3 lo = scene_.container.min - glm::dvec3(h_);
  const glm::dvec3 hi = scene_.container.max + glm::dvec3(h_);
  for (std::size_t i = 0; i < x_.size(); ++i) {
    if (!finite(x_[i]) || !finite(v_[i])) {
      throw std::runtime_error("reference solver: step " + std::to_string(step_number) +
                               ": fluid particle " + std::to_string(i) +
                               " has a non-finite state: position " + format_vec(x_[i]) +
                               ", velocity " + format_vec(v_[i]));
    }
    const glm::dvec3& p = x_[i];
    if (p.x < lo.x || p.y < lo.y || p.z < lo.z || p.x > hi.x || p.y > hi.y || p.z > hi.z) {
      throw std::runtime_error("reference solver: step " + std::to_string(step_number) +
                               ": fluid particle " + std::to_string(i) +
                               " left the container (grown by h) at position " + format_vec(p));
    }
  }
}

}  // namespace dfpbf::reference
