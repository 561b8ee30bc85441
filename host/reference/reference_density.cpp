// The reference's constant-density solver: steps 3 and 4 of docs/physics.md (Algorithm A1,
// eqs. 5, 7, 11-13), with the reaction of the boundary's part of each position correction
// measured for boundary_force().
#include "reference/reference_methods.h"
#include "reference/reference_solver.h"
#include "scene/mesh_properties.h"

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace dfpbf::reference {

// Step 3, eq. (11): alpha_i = -1 / (|sum_j V grad W_ij + sum_b V_b grad W_ib|^2
//                                   + sum_j |V grad W_ij|^2 + eps),
// the boundary only in the first sum (boundary particles are not moved by the solver, so they
// have no gradient term of their own).
void ReferenceSolver::compute_alpha() {
  const std::size_t n = xp_.size();
  alpha_.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    glm::dvec3 sum_grad(0.0);
    double sum_sq = 0.0;
    for (int j : nf_[i]) {
      const glm::dvec3 g = volume_ * kernel_gradient(xp_[i] - xp_[j]);
      sum_grad += g;
      sum_sq += glm::dot(g, g);
    }
    for (int b : nb_[i]) sum_grad += vb_[b] * kernel_gradient(xp_[i] - xb_[b]);
    alpha_[i] = -1.0 / (glm::dot(sum_grad, sum_grad) + sum_sq + epsilon_);
  }
}

// rho_i / rho0 = V W(0) + sum_j V W_ij + sum_b V_b W_ib (eq. 5) at x*, with the step's sets.
double ReferenceSolver::density_ratio(std::size_t i) const {
  double rho = volume_ * kernel(glm::dvec3(0.0));
  for (int j : nf_[i]) rho += volume_ * kernel(xp_[i] - xp_[j]);
  for (int b : nb_[i]) rho += vb_[b] * kernel(xp_[i] - xb_[b]);
  return rho;
}

// Step 4.0, the warm start (not in the paper; docs/physics.md): this step carries
// theta times the last step's summed multipliers, none below the cap's floor, and applies their
// correction once.
void ReferenceSolver::start_density_solve() {
  const double theta = scene_.solver.warm_start;
  for (std::size_t i = 0; i < carried_.size(); ++i) {
    carried_[i] = std::max(theta * multiplier_sum_[i], warm_start_floor_);
    multiplier_sum_[i] = carried_[i];
  }
  if (theta > 0.0) apply_position_correction(carried_, false);
}

// Step 4.1-4.6: one iteration of the constant-density solver (Algorithm A1 lines 4-12).
double ReferenceSolver::density_iteration() {
  const std::size_t n = xp_.size();
  const ReferenceMethod& method = reference_method(scene_.solver.method);
  const bool equality = method.equality;
  const bool pbf_family = method.alpha_every_iteration;

  // 4.1: rho_i / rho0 = V W(0) + sum_j V W_ij + sum_b V_b W_ib (eq. 5); C_i = rho_i/rho0 - 1
  // (eq. 7). rho_ keeps rho/rho0 for the viscosity of step 6.
  rho_.assign(n, 0.0);
  std::vector<double> c(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    rho_[i] = density_ratio(i);
    c[i] = rho_[i] - 1.0;
  }

  // 4.2: the PBF family recomputes the gradient denominator at the current x* (Macklin & Mueller).
  if (pbf_family) compute_alpha();

  // 4.3: lambda_i = C_i alpha_i (eq. 11); the inequality constraint C_i <= 0 (eq. 7) of every
  // method but pbf_equality corrects only compressed particles (for PBF: C clamped at zero);
  // pbf_equality corrects every C_i.
  // 4.4: err_k = (1/N) sum_i max(C_i, 0).
  lambda_.assign(n, 0.0);
  double err_sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (equality || c[i] > 0.0) lambda_[i] = c[i] * alpha_[i];
    // Warm start (4.0): an expanded particle gives back what it still carries of the last
    // step's push, up to C_i alpha_i (> 0), which the inequality constraint alone never would.
    if (!equality && c[i] < 0.0 && carried_[i] < 0.0) {
      const double given = std::min(c[i] * alpha_[i], -carried_[i]);
      carried_[i] += given;
      lambda_[i] += given;
    }
    multiplier_sum_[i] += lambda_[i];
    err_sum += std::max(c[i], 0.0);
  }
  const double err = n > 0 ? err_sum / static_cast<double>(n) : 0.0;

  apply_position_correction(lambda_, pbf_family && scene_.solver.scorr_k > 0.0);
  return err;
}

void ReferenceSolver::apply_position_correction(const std::vector<double>& lambda, bool use_scorr) {
  const std::size_t n = xp_.size();
  // 4.5: dx_i = sum_j V (lambda_i + lambda_j + s_ij) grad W_ij + sum_b V_b lambda_i grad W_ib
  // (eq. 12), with Macklin's s_corr = -k (W_ij / W(dq h))^n / (D0 + eps) for the PBF family when
  // k > 0 (in the units of lambda). All from the same positions (Jacobi) ...
  const double scorr_k = scene_.solver.scorr_k * lattice_alpha_magnitude_;
  const double w_dq = kernel(glm::dvec3(scene_.solver.scorr_dq * h_, 0.0, 0.0));
  if (use_scorr && !(w_dq > 0.0)) {
    throw std::runtime_error("reference solver: solver.scorr_dq puts W(dq h) at zero; s_corr "
                             "needs 0 <= dq < 1");
  }
  std::vector<glm::dvec3> dx(n, glm::dvec3(0.0));
  std::vector<BoundaryPush> pushed(n);
  for (std::size_t i = 0; i < n; ++i) {
    glm::dvec3 d(0.0);
    for (int j : nf_[i]) {
      const glm::dvec3 xij = xp_[i] - xp_[j];
      double s = 0.0;
      if (use_scorr) s = -scorr_k * std::pow(kernel(xij) / w_dq, scene_.solver.scorr_n);
      d += volume_ * (lambda[i] + lambda[j] + s) * kernel_gradient(xij);
    }
    pushed[i] = boundary_push(i, lambda[i], d);
    dx[i] = d;
  }
  // 4.6: ... then all applied with the relaxation of eq. (13): x*_i += (1 + omega) dx_i, each
  // shortened to at most max_correction particle radii (the trust region, docs/physics.md).
  // The boundary's reaction: -m times the boundary part of the move, over dt, is its impulse.
  const double relax = 1.0 + scene_.solver.omega;
  const double bound = scene_.solver.max_correction * scene_.particle_radius;
  for (std::size_t i = 0; i < n; ++i) {
    glm::dvec3 step = relax * dx[i];
    double shortened = 1.0;
    const double len = glm::length(step);
    if (bound > 0.0 && len > bound) {
      shortened = bound / len;
      step *= shortened;
      ++bounded_corrections_;
    }
    xp_[i] += step;
    add_boundary_reaction(pushed[i], relax * shortened / dt_);
  }
  // Collision response with the container (docs/physics.md step 4.6): each coordinate kept
  // within [min + r, max - r].
  if (scene_.clamp_to_container) {
    const double r = scene_.particle_radius;
    for (std::size_t i = 0; i < n; ++i) {
      for (int a = 0; a < 3; ++a) {
        const double lo = scene_.container.min[a] + r, hi = scene_.container.max[a] - r;
        xp_[i][a] = std::min(std::max(xp_[i][a], lo), hi);
      }
    }
  }
}

// 4.7, the body clamp (docs/physics.md), by brute force in double over each body's mesh where
// the body is now: the nearest point q of the surface to x*_i (every triangle) and the side by
// the generalised winding number (mesh_properties.h), not the engine's grid and pseudo-normals.
// Where x*_i lies within 2r of the surface and inside the mesh or less than 0.05 r outside it, it
// moves out along n (from q to x*_i outside, from x*_i to q inside) to 0.05 r beyond q, x_i with
// it, so that its velocity (x*_i - x_i) / dt loses only its approach to the surface relative to
// the body at q, dv = -min(0, (v_i - u(q)) . n) n; the body takes the reaction -m dv at x*_i.
// Bodies in scene order, each seeing the moves of those before, and each measuring again after
// its push, three times at most (near a concave edge a push out of one face can end inside or
// near the other).
void ReferenceSolver::clamp_to_bodies() {
  if (!scene_.clamp_to_container || body_meshes_.empty()) return;
  const double r = scene_.particle_radius, margin = 0.05 * r, band = 2.0 * r;
  const double m = scene_.rest_density * volume_;
  for (std::size_t k = 0; k < body_meshes_.size(); ++k) {
    TriangleMesh posed = body_meshes_[k];
    posed.vertices = rigid_.posed_vertices(k);
    const MeshBounds box = mesh_bounds(posed);
    const ReferenceBodyState& body = rigid_.states()[k];
    const std::size_t id = k + 1;
    for (std::size_t i = 0; i < xp_.size(); ++i)
    for (int pass = 0; pass < 3; ++pass) {
      const glm::dvec3 p = xp_[i];
      if (glm::any(glm::lessThan(p, box.min - glm::dvec3(band))) || glm::any(glm::greaterThan(p, box.max + glm::dvec3(band))))
        break;
      const glm::dvec3 q = nearest_point_on_mesh(posed, p);
      const double d = glm::length(p - q);
      if (d > band) break;
      const bool inside = inside_mesh(posed, p);
      const double s = inside ? -d : d;
      if (s >= margin) break;
      if (!(d > 1e-12)) break;  // on the surface to rounding: no direction (the engine uses its normal)
      const glm::dvec3 n = (inside ? q - p : p - q) / d;
      const glm::dvec3 dx = (margin - s) * n;
      const glm::dvec3 u = body.velocity + glm::cross(body.angular_velocity, q - body.centre);
      const double approach = glm::dot((xp_[i] - x_[i]) / dt_ - u, n);
      const glm::dvec3 dv = approach < 0.0 ? -approach * n : glm::dvec3(0.0);
      xp_[i] += dx;
      x_[i] += dx - dt_ * dv;
      const glm::dvec3 j = -m * dv;
      impulse_ += j;
      angular_impulse_ += glm::cross(xp_[i], j);
      body_impulse_[id] += j;
      body_angular_impulse_[id] += glm::cross(xp_[i], j);
    }
  }
}

ReferenceSolver::BoundaryPush ReferenceSolver::boundary_push(std::size_t i, double lambda,
                                                             glm::dvec3& sum) const {
  BoundaryPush p;
  for (int b : nb_[i]) {
    const glm::dvec3 term = vb_[b] * lambda * kernel_gradient(xp_[i] - xb_[b]);
    sum += term;
    p.push += term;
    p.moment += glm::cross(xb_[b], term);
    // The body's share: its terms in the same order. A neighbour set sorted by index (step 2)
    // meets each body in one run; one given from outside may not, and then adds a body twice.
    const std::uint32_t body = body_of_[b];
    if (p.bodies.empty() || p.bodies.back().body != body) {
      p.bodies.push_back(BodyPush{body, glm::dvec3(0.0), glm::dvec3(0.0)});
    }
    p.bodies.back().push += term;
    p.bodies.back().moment += glm::cross(xb_[b], term);
  }
  return p;
}

// What moved fluid particle i by `scale` times push (a velocity change when scale has no 1/dt)
// pushes the boundary back with momentum -m scale push, m = rho0 V.
void ReferenceSolver::add_boundary_reaction(const BoundaryPush& p, double scale) {
  const double m = scene_.rest_density * volume_;
  impulse_ -= m * scale * p.push;
  angular_impulse_ -= m * scale * p.moment;
  for (const BodyPush& part : p.bodies) {
    body_impulse_[part.body] -= m * scale * part.push;
    body_angular_impulse_[part.body] -= m * scale * part.moment;
  }
}

}  // namespace dfpbf::reference
