// The independent CPU reference: docs/physics.md read literally, in double precision, with
// plain loops. Nothing here is shared with the engine (host/engine/, cuda/): the kernels, the
// lattice volume, the neighbour search and every sum are written out again on purpose, so that
// a mistake in one is not silently repeated in the other.
#include "reference/reference_solver.h"

#include "reference/reference_methods.h"

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

namespace dfpbf::reference {
namespace {

constexpr double kPi = 3.14159265358979323846;

// ---------------------------------------------------------------------------------------------
// Kernels (docs/physics.md "Notation and constants").

// Cubic spline, q = |x|/h, sigma = 8/(pi h^3).
double cubic_w(const glm::dvec3& x, double h) {
  const double q = glm::length(x) / h;
  const double sigma = 8.0 / (kPi * h * h * h);
  if (q <= 0.5) return sigma * (6.0 * q * q * q - 6.0 * q * q + 1.0);
  if (q <= 1.0) {
    const double a = 1.0 - q;
    return 2.0 * sigma * a * a * a;
  }
  return 0.0;
}

// grad W = (x/|x|) (1/h) dW/dq; grad W(0) = 0 (the direction is undefined there and both
// branches of dW/dq vanish at q = 0 anyway).
glm::dvec3 cubic_grad(const glm::dvec3& x, double h) {
  const double r = glm::length(x);
  if (r <= 0.0) return glm::dvec3(0.0);
  const double q = r / h;
  const double sigma = 8.0 / (kPi * h * h * h);
  double dwdq = 0.0;
  if (q <= 0.5) {
    dwdq = 6.0 * sigma * (3.0 * q * q - 2.0 * q);
  } else if (q <= 1.0) {
    const double a = 1.0 - q;
    dwdq = -6.0 * sigma * a * a;
  } else {
    return glm::dvec3(0.0);
  }
  return (x / r) * (dwdq / h);
}

// Poly6: W = 315/(64 pi h^9) (h^2 - |x|^2)^3 for |x| <= h.
double poly6_w(const glm::dvec3& x, double h) {
  const double r2 = glm::dot(x, x);
  const double h2 = h * h;
  if (r2 >= h2) return 0.0;
  const double a = h2 - r2;
  const double h9 = h2 * h2 * h2 * h2 * h;
  return 315.0 / (64.0 * kPi * h9) * a * a * a;
}

// Spiky gradient: -45/(pi h^6) (h - |x|)^2 x/|x| for 0 < |x| <= h; 0 at the origin.
glm::dvec3 spiky_grad(const glm::dvec3& x, double h) {
  const double r = glm::length(x);
  if (r <= 0.0 || r >= h) return glm::dvec3(0.0);
  const double a = h - r;
  const double h6 = h * h * h * h * h * h;
  return (x / r) * (-45.0 / (kPi * h6) * a * a);
}

// ---------------------------------------------------------------------------------------------
// Neighbour search: a uniform binning into cells of edge h, keyed by the integer cell
// coordinates floor(x/h). Any pair closer than h lies in the same or adjacent cells, so the
// 27 cells around a point hold every candidate.

struct CellKey {
  std::int64_t x, y, z;
  bool operator==(const CellKey& o) const { return x == o.x && y == o.y && z == o.z; }
};

struct CellKeyHash {
  std::size_t operator()(const CellKey& k) const {
    // Large odd multipliers mix the three coordinates; collisions only cost speed.
    const std::uint64_t a = static_cast<std::uint64_t>(k.x) * 73856093ULL;
    const std::uint64_t b = static_cast<std::uint64_t>(k.y) * 19349663ULL;
    const std::uint64_t c = static_cast<std::uint64_t>(k.z) * 83492791ULL;
    return static_cast<std::size_t>(a ^ b ^ c);
  }
};

CellKey cell_of(const glm::dvec3& p, double h) {
  return CellKey{static_cast<std::int64_t>(std::floor(p.x / h)),
                 static_cast<std::int64_t>(std::floor(p.y / h)),
                 static_cast<std::int64_t>(std::floor(p.z / h))};
}

class Bins {
 public:
  Bins(const std::vector<glm::dvec3>& points, double h) : points_(points), h_(h) {
    for (int i = 0; i < static_cast<int>(points.size()); ++i) {
      cells_[cell_of(points[i], h)].push_back(i);
    }
  }

  // Indices k with |p - points[k]| < h (strict, as in the definition of N_i and B_i), sorted
  // ascending so that every sum over a neighbour set runs in one well-defined order.
  std::vector<int> within(const glm::dvec3& p) const {
    std::vector<int> out;
    const CellKey c = cell_of(p, h_);
    for (std::int64_t dz = -1; dz <= 1; ++dz) {
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        for (std::int64_t dx = -1; dx <= 1; ++dx) {
          const auto it = cells_.find(CellKey{c.x + dx, c.y + dy, c.z + dz});
          if (it == cells_.end()) continue;
          for (int k : it->second) {
            const glm::dvec3 d = p - points_[k];
            if (glm::dot(d, d) < h_ * h_) out.push_back(k);
          }
        }
      }
    }
    std::sort(out.begin(), out.end());
    return out;
  }

 private:
  const std::vector<glm::dvec3>& points_;
  double h_;
  std::unordered_map<CellKey, std::vector<int>, CellKeyHash> cells_;
};

bool finite(const glm::dvec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

std::string format_vec(const glm::dvec3& v) {
  std::ostringstream s;
  s.precision(9);
  s << "(" << v.x << ", " << v.y << ", " << v.z << ")";
  return s.str();
}

}  // namespace

// -----------------------------------------------------------------------------------------------

double ReferenceSolver::kernel(const glm::dvec3& r) const {
  return scene_.solver.kernel == KernelKind::cubic ? cubic_w(r, h_) : poly6_w(r, h_);
}

glm::dvec3 ReferenceSolver::kernel_gradient(const glm::dvec3& r) const {
  return scene_.solver.kernel == KernelKind::cubic ? cubic_grad(r, h_) : spiky_grad(r, h_);
}

ReferenceSolver::ReferenceSolver(const Scene& scene, const InitialState& initial)
    : scene_(scene),
      h_(scene.support_radius()),
      dt_(scene.time.dt),
      x_(initial.fluid_positions),
      v_(initial.fluid_velocities),
      xb_(initial.boundary_positions),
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
  const std::size_t n = x_.size();
  xp_ = x_;  // so the phases can be driven directly before any step()
  rho_.assign(n, 0.0);
  alpha_.assign(n, 0.0);
  lambda_.assign(n, 0.0);
  carried_.assign(n, 0.0);
  multiplier_sum_.assign(n, 0.0);
  cv_.assign(n, 0.0);
  nf_.assign(n, {});
  nb_.assign(n, {});

  // Fluid volume: V = 1 / sum_k W(x_k) over the infinite cubic lattice of spacing s = 2r, the
  // origin included, so a particle inside the initial lattice has rho = rho0 (eq. 5). Lattice
  // points farther than h contribute W = 0, so a cube of half-width ceil(h/s) + 1 spacings
  // covers every point that matters.
  {
    const double s = scene.lattice_spacing();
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
    epsilon_ = scene.solver.epsilon * d0;
    // s_corr in the units of lambda: Macklin's term times |alpha| of a particle inside the
    // resting lattice, whose first gradient sum vanishes by symmetry (docs/physics.md 4.5).
    lattice_alpha_magnitude_ = 1.0 / (d0 + epsilon_);
  }

  // Boundary volume scale gamma: the scene's number, or calibrated (docs/physics.md, "Boundary
  // volume (Akinci et al. 2012, scaled)").
  if (scene.boundary_volume_calibrated) {
    gamma_ = calibrate_boundary_volume_scale();
  } else {
    gamma_ = scene.boundary_volume_scale;
    if (!std::isfinite(gamma_)) {
      throw std::runtime_error("reference solver: boundary_volume_scale must be finite");
    }
  }

  // Boundary volumes (Akinci et al. 2012, scaled): V_b = gamma / sum_k W(x_b - x_k) over
  // boundary particles k, b itself included. The boundary is static, so this is done once.
  {
    vb_.assign(xb_.size(), 0.0);
    const Bins bins(xb_, h_);
    for (std::size_t b = 0; b < xb_.size(); ++b) {
      double sum = 0.0;
      for (int k : bins.within(xb_[b])) sum += kernel(xb_[b] - xb_[k]);
      vb_[b] = gamma_ / sum;  // sum >= W(0) > 0 because b is its own neighbour
    }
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

// Step 2: N_i = { j != i : |x*_i - x*_j| < h }, B_i = { b : |x*_i - x_b| < h }, at the predicted
// positions (Algorithm A4 line 5). The sets then stay fixed for the rest of the step.
void ReferenceSolver::find_neighbours() {
  const std::size_t n = xp_.size();
  nf_.assign(n, {});
  nb_.assign(n, {});
  const Bins fluid(xp_, h_);
  const Bins boundary(xb_, h_);
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<int> f = fluid.within(xp_[i]);
    f.erase(std::remove(f.begin(), f.end(), static_cast<int>(i)), f.end());
    nf_[i] = std::move(f);
    nb_[i] = boundary.within(xp_[i]);
  }
}

// Step 3, eq. (11): alpha_i = -1 / (|sum_j V grad W_ij + sum_b V_b grad W_ib|^2
//                                   + sum_j |V grad W_ij|^2 + eps),
// the boundary only in the first sum (boundary particles do not move, so they have no
// gradient term of their own).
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

// Step 4.0, the warm start (not in the paper; docs/physics.md): this step carries
// theta times the last step's summed multipliers and applies their correction once.
void ReferenceSolver::start_density_solve() {
  const double theta = scene_.solver.warm_start;
  for (std::size_t i = 0; i < carried_.size(); ++i) {
    carried_[i] = theta * multiplier_sum_[i];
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
  const double w0 = kernel(glm::dvec3(0.0));
  for (std::size_t i = 0; i < n; ++i) {
    double rho = volume_ * w0;
    for (int j : nf_[i]) rho += volume_ * kernel(xp_[i] - xp_[j]);
    for (int b : nb_[i]) rho += vb_[b] * kernel(xp_[i] - xb_[b]);
    rho_[i] = rho;
    c[i] = rho - 1.0;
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
  for (std::size_t i = 0; i < n; ++i) {
    glm::dvec3 d(0.0);
    for (int j : nf_[i]) {
      const glm::dvec3 xij = xp_[i] - xp_[j];
      double s = 0.0;
      if (use_scorr) s = -scorr_k * std::pow(kernel(xij) / w_dq, scene_.solver.scorr_n);
      d += volume_ * (lambda[i] + lambda[j] + s) * kernel_gradient(xij);
    }
    for (int b : nb_[i]) d += vb_[b] * lambda[i] * kernel_gradient(xp_[i] - xb_[b]);
    dx[i] = d;
  }
  // 4.6: ... then all applied with the relaxation of eq. (13): x*_i += (1 + omega) dx_i, each
  // shortened to at most max_correction particle radii (the trust region, docs/physics.md).
  const double relax = 1.0 + scene_.solver.omega;
  const double bound = scene_.solver.max_correction * scene_.particle_radius;
  for (std::size_t i = 0; i < n; ++i) {
    glm::dvec3 step = relax * dx[i];
    const double len = glm::length(step);
    if (bound > 0.0 && len > bound) {
      step *= bound / len;
      ++bounded_corrections_;
    }
    xp_[i] += step;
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

  // 8.1: C^v_i = sum_j V (v_i - v_j) . grad W_ij + sum_b V_b v_i . grad W_ib (eq. 14; the
  // boundary is at rest). Positive C^v means the neighbourhood is being compressed.
  cv_.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    double cv = 0.0;
    for (int j : nf_[i]) cv += volume_ * glm::dot(v_[i] - v_[j], kernel_gradient(xp_[i] - xp_[j]));
    for (int b : nb_[i]) cv += vb_[b] * glm::dot(v_[i], kernel_gradient(xp_[i] - xb_[b]));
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
  // (eq. 20), Jacobi; 8.5: v_i += (1 + omega) dv_i (eq. 21).
  std::vector<glm::dvec3> dv(n, glm::dvec3(0.0));
  for (std::size_t i = 0; i < n; ++i) {
    glm::dvec3 d(0.0);
    for (int j : nf_[i]) d += volume_ * (lambda_[i] + lambda_[j]) * kernel_gradient(xp_[i] - xp_[j]);
    for (int b : nb_[i]) d += vb_[b] * lambda_[i] * kernel_gradient(xp_[i] - xb_[b]);
    dv[i] = d;
  }
  const double relax = 1.0 + scene_.solver.omega;
  for (std::size_t i = 0; i < n; ++i) v_[i] += relax * dv[i];
  return err;
}

// One whole step of Algorithm A4, docs/physics.md steps 0-9, in equal sub-steps where step 0
// asks for them.
ReferenceStepReport ReferenceSolver::step() {
  const long step_number = step_ + 1;  // 1 for the first step, as the engine counts
  const TimeSettings& ts = scene_.time;
  ReferenceStepReport report;

  // 0. Time step: fixed, or CFL dt = clamp(c 0.4 2r / max|v|, dt_min, dt); dt when at rest.
  double vmax = 0.0;
  for (const auto& v : v_) vmax = std::max(vmax, glm::length(v));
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

  dt_ = dt / n;
  for (int k = 0; k < n; ++k) substep(step_number, blow, report);
  step_ = step_number;
  return report;
}

// Steps 1-9 once, with dt_.
void ReferenceSolver::substep(long step_number, const PulseCounter::Blow& blow, ReferenceStepReport& report) {
  const std::size_t n = x_.size();
  const SolverSettings& sv = scene_.solver;

  // 1. Predict (A4 lines 1-3): v_i += dt g; x*_i = x_i + dt v_i, each coordinate kept within
  // [min + r, max - r] of the container when the clamp is on (docs/physics.md step 1).
  const double r = scene_.particle_radius;
  for (std::size_t i = 0; i < n; ++i) {
    v_[i] += dt_ * scene_.gravity;
    xp_[i] = x_[i] + dt_ * v_[i];
    if (scene_.clamp_to_container) {
      for (int a = 0; a < 3; ++a) {
        xp_[i][a] = std::min(std::max(xp_[i][a], scene_.container.min[a] + r), scene_.container.max[a] - r);
      }
    }
  }

  // 2-3. Neighbour sets at x*, alpha at x*.
  find_neighbours();
  compute_alpha();

  // 4. Density solver. The loop goes on while (err_k > eta or k < min_iter) and
  // k < max_iter; the correction of the iteration whose measurement met eta is still applied
  // (Algorithm A1 measures, corrects, then tests), so at least one iteration always runs.
  start_density_solve();
  {
    // The second criterion (not in the paper, solver.max_density_error > 0): also go on while the
    // largest rho_i / rho0 - 1 of the iteration's measurement is above it.
    const double largest = sv.max_density_error > 0.0 ? sv.max_density_error : 1e300;
    int k = 0;
    double err = 0.0, rmax = 0.0;
    do {
      err = density_iteration();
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

  // 5. Velocity from the corrected positions; 6. artificial viscosity.
  update_velocities();
  apply_viscosity();

  // 7. Wind, inside its pulse windows, scaled to this sub-step.
  if (blow.on) apply_wind(blow.seed, dt_ / scene_.time.dt);

  // 8. Divergence solver, DFPBF/rDFPBF only, same loop rule with eta_v.
  if (reference_method(sv.method).velocity_solver) {
    int k = 0;
    double err = 0.0;
    do {
      err = velocity_iteration();
      ++k;
    } while ((err > sv.divergence_error || k < sv.min_velocity_iterations) &&
             k < sv.max_velocity_iterations);
    report.velocity_iterations += k;
    report.divergence_error = err;
  } else {
    report.divergence_error = std::numeric_limits<double>::quiet_NaN();
  }

  // 9. x_i = x*_i.
  x_ = xp_;

  // Checks every sub-step: non-finite state, or a fluid particle outside the container grown by h.
  const glm::dvec3 lo = scene_.container.min - glm::dvec3(h_);
  const glm::dvec3 hi = scene_.container.max + glm::dvec3(h_);
  for (std::size_t i = 0; i < n; ++i) {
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

  double vmax = 0.0;
  for (const auto& v : v_) vmax = std::max(vmax, glm::length(v));
  report.velocity_max = vmax;
  report.bounded_corrections += bounded_corrections_;
  bounded_corrections_ = 0;
  time_ += dt_;
}

}  // namespace dfpbf::reference
