// The reference's velocity phases: steps 5-8 of docs/physics.md (the velocity update, the
// artificial viscosity of eq. 6, the wind of Algorithm A3, and the divergence-free solver of
// Algorithm A2, eqs. 14 and 19-21), with the reaction of the boundary's part of each velocity
// correction measured for boundary_force().
#include "reference/reference_solver.h"

#include <glm/glm.hpp>

#include <stdexcept>
#include <string>
#include <vector>

namespace dfpbf::reference {

// Step 5 (Algorithm A4 line 8): v_i = (x*_i - x_i) / dt.
void ReferenceSolver::update_velocities() {
  for (std::size_t i = 0; i < xp_.size(); ++i) v_[i] = (xp_[i] - x_[i]) / dt_;
}

// Step 6, artificial viscosity of eq. (6), Jacobi over the velocities of step 5, fluid
// neighbours only:
//   v_i += dt nu 2(d+2) sum_j V (rho0/rho_j) (v_i - v_j) (x_ij . grad W_ij) / (|x_ij|^2 + 0.01 h^2)
// with d = 3, x_ij = x*_i - x*_j and rho_j from the last density iteration (rho_ is rho/rho0,
// so rho0/rho_j = 1/rho_[j]).
void ReferenceSolver::apply_viscosity() {
  const double nu = scene_.solver.viscosity;
  if (nu == 0.0) return;
  const std::size_t n = xp_.size();
  const double d = 3.0;
  const double factor = dt_ * nu * 2.0 * (d + 2.0);
  const std::vector<glm::dvec3> v_old = v_;
  for (std::size_t i = 0; i < n; ++i) {
    glm::dvec3 lap(0.0);
    for (int j : nf_[i]) {
      if (!(rho_[j] > 0.0)) {
        throw std::logic_error("reference solver: apply_viscosity needs the densities of a "
                               "density iteration");
      }
      const glm::dvec3 xij = xp_[i] - xp_[j];
      const double num = glm::dot(xij, kernel_gradient(xij));
      const double den = glm::dot(xij, xij) + 0.01 * h_ * h_;
      lap += volume_ / rho_[j] * (v_old[i] - v_old[j]) * (num / den);
    }
    v_[i] = v_old[i] + factor * lap;
  }
}

// Step 7, the wind (Algorithm A3 lines 4-8): v_i += Delta v_wind at x*_i (reference_wind.h),
// with rho_i from the last density iteration.
void ReferenceSolver::apply_wind(uint32_t seed, double scale) {
  for (std::size_t i = 0; i < xp_.size(); ++i) {
    if (!(rho_[i] > 0.0)) {
      throw std::logic_error("reference solver: apply_wind needs the densities of a density iteration");
    }
    v_[i] += scale * wind_velocity_change(scene_.wind, scene_.rest_density, xp_[i], rho_[i], seed);
  }
}

// Step 8.1-8.5: one iteration of the divergence-free solver (Algorithm A2).
double ReferenceSolver::velocity_iteration() {
  const std::size_t n = xp_.size();
  if (ub_.size() != xb_.size()) {
    throw std::logic_error("reference solver: " + std::to_string(ub_.size()) +
                           " boundary velocities for " + std::to_string(xb_.size()) +
                           " boundary particles");
  }

  // 8.1: C^v_i = sum_j V (v_i - v_j) . grad W_ij + sum_b V_b (v_i - v_b) . grad W_ib (eq. 14
  // with the boundary's velocity; the container's is 0). Positive C^v means the neighbourhood
  // is being compressed.
  cv_.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    double cv = 0.0;
    for (int j : nf_[i]) cv += volume_ * glm::dot(v_[i] - v_[j], kernel_gradient(xp_[i] - xp_[j]));
    for (int b : nb_[i]) cv += vb_[b] * glm::dot(v_[i] - ub_[b], kernel_gradient(xp_[i] - xb_[b]));
    cv_[i] = cv;
  }

  // 8.2: lambda^v_i = C^v_i alpha_i where C^v_i > 0, else 0 (eq. 19, alpha of step 3 reused).
  // 8.3: err^v_k = dt (1/N) sum_i max(C^v_i, 0).
  // lambda_ holds lambda^v from here on (the density lambdas are not needed after step 4).
  lambda_.assign(n, 0.0);
  double err_sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (cv_[i] > 0.0) {
      lambda_[i] = cv_[i] * alpha_[i];
      err_sum += cv_[i];
    }
  }
  const double err = n > 0 ? dt_ * err_sum / static_cast<double>(n) : 0.0;

  // 8.4: dv_i = sum_j V (lambda^v_i + lambda^v_j) grad W_ij + sum_b V_b lambda^v_i grad W_ib
  // (eq. 20), Jacobi; 8.5: v_i += (1 + omega) dv_i (eq. 21). The boundary's part, times
  // (1 + omega), is the velocity change whose reaction the boundary takes.
  const double relax = 1.0 + scene_.solver.omega;
  std::vector<glm::dvec3> dv(n, glm::dvec3(0.0));
  for (std::size_t i = 0; i < n; ++i) {
    glm::dvec3 d(0.0);
    for (int j : nf_[i]) d += volume_ * (lambda_[i] + lambda_[j]) * kernel_gradient(xp_[i] - xp_[j]);
    add_boundary_reaction(boundary_push(i, lambda_[i], d), relax);
    dv[i] = d;
  }
  for (std::size_t i = 0; i < n; ++i) v_[i] += relax * dv[i];
  return err;
}

}  // namespace dfpbf::reference
