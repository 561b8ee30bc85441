// The reference's set-up: the particles of InitialState, the fluid volume and the constants
// measured on the resting lattice, and the boundary volumes (docs/physics.md, "Notation and
// constants" and "Boundary volume (Akinci et al. 2012, scaled)").
#include "reference/reference_neighbours.h"
#include "reference/reference_solver.h"

#include <glm/glm.hpp>

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace dfpbf::reference {

ReferenceSolver::ReferenceSolver(const Scene& scene, const InitialState& initial)
    : scene_(scene),
      h_(scene.support_radius()),
      dt_(scene.time.dt),
      x_(initial.fluid_positions),
      v_(initial.fluid_velocities),
      xb_(initial.boundary_positions),
      rigid_(scene, initial),
      wind_pulses_(scene.wind) {
  if (!(scene.particle_radius > 0.0)) {
    throw std::runtime_error("reference solver: particle_radius must be positive");
  }
  // A state without velocities starts at rest; any other mismatch is a caller's mistake.
  if (v_.empty()) v_.assign(x_.size(), glm::dvec3(0.0));
  if (v_.size() != x_.size()) {
    throw std::runtime_error("reference solver: " + std::to_string(x_.size()) +
                             " fluid positions but " + std::to_string(v_.size()) + " velocities");
  }
  init_particle_arrays();
  init_boundary_bodies(initial);
  init_lattice_constants();
  init_boundary_volumes();
}

// The body of every boundary particle (all the container's where the state names none), the
// per-body force sums, and a dynamic body's particles carrying its initial motion (docs/physics.md
// "Rigid bodies", step 5; xb_ stays the sampled positions until the first step moves them).
void ReferenceSolver::init_boundary_bodies(const InitialState& initial) {
  body_of_ = initial.boundary_bodies;
  if (body_of_.empty()) body_of_.assign(xb_.size(), 0u);
  if (body_of_.size() != xb_.size()) {
    throw std::runtime_error("reference solver: " + std::to_string(body_of_.size()) + " boundary body ids for " +
                             std::to_string(xb_.size()) + " boundary particles");
  }
  const std::size_t bodies = 1 + initial.bodies.size();
  for (std::uint32_t id : body_of_) {
    if (id >= bodies) {
      throw std::runtime_error("reference solver: boundary body id " + std::to_string(id) + " but only " +
                               std::to_string(bodies) + " bodies (the container included)");
    }
  }
  for (std::vector<glm::dvec3>* per_body : {&body_impulse_, &body_angular_impulse_, &body_force_, &body_torque_}) {
    per_body->assign(bodies, glm::dvec3(0.0));
  }
  std::vector<glm::dvec3> moved = xb_;
  rigid_.place_particles(moved, ub_);
  body_meshes_.clear();
  for (const BodySample& b : initial.bodies) body_meshes_.push_back(b.mesh);
}

// Every per-particle quantity starts at zero, the neighbour sets empty; the predicted positions
// are the positions, so the phases can be driven directly before any step(). The container's
// boundary particles are at rest.
void ReferenceSolver::init_particle_arrays() {
  const std::size_t n = x_.size();
  xp_ = x_;
  for (std::vector<double>* per_particle : {&rho_, &alpha_, &lambda_, &carried_, &multiplier_sum_, &cv_}) {
    *per_particle = std::vector<double>(n, 0.0);
  }
  nf_ = std::vector<std::vector<int>>(n);
  nb_ = std::vector<std::vector<int>>(n);
  ub_ = std::vector<glm::dvec3>(xb_.size(), glm::dvec3(0.0));
}

// Fluid volume: V = 1 / sum_k W(x_k) over the infinite cubic lattice of spacing s = 2r, the
// origin included, so a particle inside the initial lattice has rho = rho0 (eq. 5). Lattice
// points farther than h contribute W = 0, so a cube of half-width ceil(h/s) + 1 spacings
// covers every point that matters.
void ReferenceSolver::init_lattice_constants() {
  const double s = scene_.lattice_spacing();
  const int m = static_cast<int>(std::ceil(h_ / s)) + 1;
  double sum = 0.0;
  for (int k = -m; k <= m; ++k) {
    for (int j = -m; j <= m; ++j) {
      for (int i = -m; i <= m; ++i) sum += kernel(glm::dvec3(i * s, j * s, k * s));
    }
  }
  volume_ = 1.0 / sum;
  // epsilon is given in units of D0 = sum_k |V grad W(x_k)|^2 over the same lattice.
  double d0 = 0.0;
  for (int k = -m; k <= m; ++k) {
    for (int j = -m; j <= m; ++j) {
      for (int i = -m; i <= m; ++i) {
        const glm::dvec3 g = volume_ * kernel_gradient(glm::dvec3(i * s, j * s, k * s));
        d0 += glm::dot(g, g);
      }
    }
  }
  epsilon_ = scene_.solver.epsilon * d0;
  // s_corr in the units of lambda: Macklin's term times |alpha| of a particle inside the
  // resting lattice, whose first gradient sum vanishes by symmetry (docs/physics.md 4.5).
  lattice_alpha_magnitude_ = 1.0 / (d0 + epsilon_);
  // The warm start's largest carried push (docs/physics.md step 4.0): the multiplier -C / D0 that
  // corrects a compression C = solver.warm_start_cap in a particle inside the resting lattice.
  warm_start_floor_ = scene_.solver.warm_start_cap > 0.0 ? -scene_.solver.warm_start_cap / d0 : -1e300;
}

// Boundary volume scale gamma: the scene's number, or calibrated (docs/physics.md, "Boundary
// volume (Akinci et al. 2012, scaled)"). Then the volumes V_b = gamma / sum_k W(x_b - x_k) over
// boundary particles k of b's own body, b itself included (docs/physics.md "Rigid bodies",
// "Volumes"): a rigid body's layer keeps its volumes as it moves, so this is done once.
void ReferenceSolver::init_boundary_volumes() {
  if (scene_.boundary_volume_calibrated) {
    gamma_ = calibrate_boundary_volume_scale();
  } else {
    gamma_ = scene_.boundary_volume_scale;
    if (!std::isfinite(gamma_)) {
      throw std::runtime_error("reference solver: boundary_volume_scale must be finite");
    }
  }
  vb_.assign(xb_.size(), 0.0);
  const Bins bins(xb_, h_);
  for (std::size_t b = 0; b < xb_.size(); ++b) {
    double sum = 0.0;
    for (int k : bins.within(xb_[b]))
      if (body_of_[k] == body_of_[b]) sum += kernel(xb_[b] - xb_[k]);
    vb_[b] = gamma_ / sum;  // sum >= W(0) > 0 because b is its own neighbour
  }
}

// The calibrated gamma, literally as docs/physics.md defines it. An infinite flat wall is the
// square grid (i b, j b, 0), b = boundary_spacing * r, with the plain (gamma = 1) volume
// V_b0 = 1 / sum_{i,j} W(i b, j b, 0). A test particle at p = (0, 0, s), s = 2r, sits in the
// bottom layer of the resting half-lattice (i s, j s, s + k s), k >= 0, p included. gamma makes
// its density exactly rho0:
//   V sum_fluid W(p - x) + gamma V_b0 sum_wall W(p - x) = 1.
// Only points within h of the evaluation point contribute (W = 0 beyond), so each sum runs over
// a range of ceil(h / spacing) + 1 spacings around it.
double ReferenceSolver::calibrate_boundary_volume_scale() const {
  const double b = scene_.boundary_spacing * scene_.particle_radius;
  if (!(b > 0.0) || !std::isfinite(b)) {
    throw std::runtime_error("reference solver: boundary_spacing must be positive for the "
                             "calibrated boundary volume");
  }
  const double s = scene_.lattice_spacing();
  const glm::dvec3 p(0.0, 0.0, s);

  // Wall: sum of W around a wall sample (its plain volume), and sum of W seen from p.
  const int mb = static_cast<int>(std::ceil(h_ / b)) + 1;
  double wall_self = 0.0, wall_at_p = 0.0;
  for (int j = -mb; j <= mb; ++j) {
    for (int i = -mb; i <= mb; ++i) {
      const glm::dvec3 x(i * b, j * b, 0.0);
      wall_self += kernel(x);
      wall_at_p += kernel(p - x);
    }
  }
  const double vb0 = 1.0 / wall_self;

  // Fluid half-lattice k >= 0 seen from p (p itself included, W(0)).
  const int ms = static_cast<int>(std::ceil(h_ / s)) + 1;
  double fluid_at_p = 0.0;
  for (int k = 0; k <= ms; ++k) {
    for (int j = -ms; j <= ms; ++j) {
      for (int i = -ms; i <= ms; ++i) fluid_at_p += kernel(p - glm::dvec3(i * s, j * s, s + k * s));
    }
  }

  if (!(wall_at_p > 0.0)) {
    throw std::runtime_error("reference solver: the calibration wall is out of reach of the "
                             "test particle");
  }
  const double gamma = (1.0 - volume_ * fluid_at_p) / (vb0 * wall_at_p);
  if (!std::isfinite(gamma) || !(gamma > 0.0)) {
    throw std::runtime_error("reference solver: calibrated boundary volume scale is not "
                             "positive (" + std::to_string(gamma) + ")");
  }
  return gamma;
}

}  // namespace dfpbf::reference
