// The reference's DFSPH (Bender & Koschier 2017, [BK17]), read from docs/physics.md ("DFSPH")
// and written out again in double precision, sharing nothing with the engine's
// cuda/physics/dfsph_solver.cuh. One sub-step is [BK17] Algorithm 1 begun at its neighbour search:
// neighbours, rho and alpha at x; the divergence solver (Algorithm 2); gravity, viscosity and
// wind; the constant-density solver (Algorithm 3); x += dt v.
#include "reference/reference_solver.h"

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

namespace dfpbf::reference {

namespace {
// Each solve starts from half its summed multipliers of the step before, where it acts now.
constexpr double kWarmShare = 0.5;
}  // namespace

void ReferenceSolver::dfsph_substep(ReferenceStepReport& report, const PulseCounter::Blow& blow) {
  const SolverSettings& sv = scene_.solver;
  xp_ = x_;
  find_neighbours();
  // rho_i / rho0 = V W(0) + sum_j V W_ij + sum_b V_b W_ib (eq. 5), and alpha_i of eq. (11).
  const std::size_t n = x_.size();
  rho_.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) rho_[i] = density_ratio(i);
  compute_alpha();
  if (dfsph_sum_[0].size() != n) dfsph_sum_[0].assign(n, 0.0);
  if (dfsph_sum_[1].size() != n) dfsph_sum_[1].assign(n, 0.0);

  // Algorithm 2: until dt mean(max(C^v, 0)) <= eta_v, within the velocity iteration bounds.
  if (sv.max_velocity_iterations > 0) {
    dfsph_warm_start(false, kWarmShare);
    int k = 0;
    double err = 0.0, largest = 0.0;
    do {
      err = dfsph_iteration(false, largest);
      ++k;
    } while ((err > sv.divergence_error || k < sv.min_velocity_iterations) && k < sv.max_velocity_iterations);
    report.velocity_iterations += k;
    report.divergence_error = err;
  } else {
    report.divergence_error = 0.0;
  }

  // The non-pressure accelerations: gravity, the artificial viscosity (step 6), the wind (7).
  for (std::size_t i = 0; i < n; ++i) v_[i] += dt_ * scene_.gravity;
  apply_viscosity();
  if (blow.on) apply_wind(blow.seed, dt_ / scene_.time.dt);

  // Algorithm 3: until the mean predicted compression is <= eta (and the largest within
  // solver.max_density_error), at least two iterations. The multipliers grow with dt^2, so the
  // warm start scales the last step's by (dt / last dt)^2.
  const double ratio = dfsph_last_dt_ > 0.0 ? dt_ / dfsph_last_dt_ : 1.0;
  dfsph_warm_start(true, kWarmShare * ratio * ratio);
  dfsph_last_dt_ = dt_;
  const int min_it = std::max(2, sv.min_density_iterations), max_it = std::max(2, sv.max_density_iterations);
  const double largest_allowed = sv.max_density_error > 0.0 ? sv.max_density_error : 1e300;
  int k = 0;
  double err = 0.0, largest = 0.0;
  do {
    err = dfsph_iteration(true, largest);
    ++k;
  } while ((err > sv.density_error || largest - 1.0 > largest_allowed || k < min_it) && k < max_it);
  report.density_iterations += k;
  report.density_error = err;
  report.density_max = std::max(report.density_max, largest);
  report.density_capped = report.density_capped || (k >= max_it && err > sv.density_error);

  // x* = x + dt v within [min + r, max - r]; a particle held back there keeps the velocity it
  // moved with.
  const double r = scene_.particle_radius;
  for (std::size_t i = 0; i < n; ++i) {
    glm::dvec3 p = x_[i] + dt_ * v_[i];
    if (scene_.clamp_to_container) {
      bool held = false;
      for (int a = 0; a < 3; ++a) {
        const double c = std::min(std::max(p[a], scene_.container.min[a] + r), scene_.container.max[a] - r);
        held = held || c != p[a];
        p[a] = c;
      }
      if (held) v_[i] = (p - x_[i]) / dt_;
    }
    xp_[i] = p;
  }
}

// C^v_i = sum_j V (v_i - v_j) . grad W_ij + sum_b V_b (v_i - v_b) . grad W_ib: the density change
// rate over rho0 ([BK17] section 3.3 without the factor rho0).
double ReferenceSolver::dfsph_density_rate(std::size_t i) const {
  double cv = 0.0;
  for (int j : nf_[i]) cv += volume_ * glm::dot(v_[i] - v_[j], kernel_gradient(xp_[i] - xp_[j]));
  for (int b : nb_[i]) cv += vb_[b] * glm::dot(v_[i] - ub_[b], kernel_gradient(xp_[i] - xb_[b]));
  return cv;
}

// s_i, what a solver corrects: the predicted compression max(rho_i + dt C^v_i - 1, 0) (density),
// or max(C^v_i, 0) (divergence).
double ReferenceSolver::dfsph_source(bool density, std::size_t i) const {
  const double cv = dfsph_density_rate(i);
  return density ? std::max(rho_[i] + dt_ * cv - 1.0, 0.0) : std::max(cv, 0.0);
}

void ReferenceSolver::dfsph_warm_start(bool density, double share) {
  std::vector<double>& sum = dfsph_sum_[density ? 1 : 0];
  const std::size_t n = x_.size();
  std::vector<double> lambda(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    lambda[i] = dfsph_source(density, i) > 0.0 ? share * sum[i] : 0.0;
    sum[i] = lambda[i];
  }
  dfsph_correct_velocities(lambda, density);
}

// One Jacobi iteration: every s_i from the same velocities, lambda_i = s_i alpha_i (summed for the
// next step's warm start), then the correction. Returns the mean error and puts the largest
// predicted rho* / rho0 (density) or 1 into `largest`.
double ReferenceSolver::dfsph_iteration(bool density, double& largest) {
  std::vector<double>& sum = dfsph_sum_[density ? 1 : 0];
  const std::size_t n = x_.size();
  lambda_.assign(n, 0.0);
  double total = 0.0;
  largest = density ? 0.0 : 1.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double cv = dfsph_density_rate(i);
    const double s = density ? std::max(rho_[i] + dt_ * cv - 1.0, 0.0) : std::max(cv, 0.0);
    if (density) largest = std::max(largest, rho_[i] + dt_ * cv);
    lambda_[i] = s * alpha_[i];
    sum[i] += lambda_[i];
    total += s;
  }
  dfsph_correct_velocities(lambda_, density);
  const double mean = n > 0 ? total / static_cast<double>(n) : 0.0;
  return density ? mean : dt_ * mean;
}

// v_i += (1 + omega) f (sum_j V (lambda_i + lambda_j) grad W_ij + sum_b V_b lambda_i grad W_ib),
// f = 1 / dt for the density solver's multipliers and 1 for the divergence solver's
// (docs/physics.md, "DFSPH": -dt sum_j m_j (kappa_i / rho_i + kappa_j / rho_j) grad W_ij in the
// engine's units); the boundary takes the reaction of its part.
void ReferenceSolver::dfsph_correct_velocities(const std::vector<double>& lambda, bool density) {
  const std::size_t n = x_.size();
  const double scale = (1.0 + scene_.solver.omega) * (density ? 1.0 / dt_ : 1.0);
  std::vector<glm::dvec3> dv(n, glm::dvec3(0.0));
  for (std::size_t i = 0; i < n; ++i) {
    glm::dvec3 d(0.0);
    for (int j : nf_[i]) d += volume_ * (lambda[i] + lambda[j]) * kernel_gradient(xp_[i] - xp_[j]);
    add_boundary_reaction(boundary_push(i, lambda[i], d), scale);
    dv[i] = d;
  }
  for (std::size_t i = 0; i < n; ++i) v_[i] += scale * dv[i];
}

}  // namespace dfpbf::reference
