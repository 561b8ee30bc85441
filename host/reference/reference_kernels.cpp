// The reference's kernels (docs/physics.md "Notation and constants"), read literally in double
// precision and written apart from the engine's (cuda/physics/sph_kernel.cuh): a mistake in one
// is not repeated in the other.
#include "reference/reference_solver.h"

#include <glm/glm.hpp>

namespace dfpbf::reference {

namespace {

constexpr double kPi = 3.14159265358979323846;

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

}  // namespace

// The scene's pair: the cubic spline for both, or Poly6 W with the Spiky gradient.
double ReferenceSolver::kernel(const glm::dvec3& r) const {
  return scene_.solver.kernel == KernelKind::cubic ? cubic_w(r, h_) : poly6_w(r, h_);
}

glm::dvec3 ReferenceSolver::kernel_gradient(const glm::dvec3& r) const {
  return scene_.solver.kernel == KernelKind::cubic ? cubic_grad(r, h_) : spiky_grad(r, h_);
}

}  // namespace dfpbf::reference
