// Tests of the reference's kernels and fluid volume (host/reference/reference_kernels.cpp,
// reference_setup.cpp) against properties that follow from docs/physics.md: normalisation,
// symmetry, the gradient as the derivative of its kernel, V near the lattice cell.
#include "reference_test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace {

using namespace dfpbf::test::reference_tests;

// ---------------------------------------------------------------------------------------------
// Kernels

// Calls f(x) at the midpoints of an n^3 grid over the cube [-h, h]^3 (which holds the support
// ball), z slowest; returns the volume of one grid cell.
template <typename F>
double for_each_midpoint(double h, int n, F f) {
  const double d = 2.0 * h / n;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) f(-glm::dvec3(h) + d * (glm::dvec3(i, j, k) + 0.5));
  return d * d * d;
}

class ReferenceKernel : public ::testing::TestWithParam<KernelKind> {};

// Midpoint quadrature on a fine grid over the cube [-h, h]^3 that holds the support ball.
TEST_P(ReferenceKernel, IntegratesToOneOverTheBall) {
  const Scene scene = make_scene("dfpbf", GetParam());
  const ReferenceSolver ref(scene, InitialState{});
  double integral = 0.0;
  const double cell = for_each_midpoint(scene.support_radius(), 160,
                                        [&](const glm::dvec3& x) { integral += ref.kernel(x); });
  integral *= cell;
  EXPECT_NEAR(integral, 1.0, 1e-3) << kind_name(GetParam());
}

// grad W integrates to zero (antisymmetry), never points outward, and by the divergence
// theorem (W = 0 on the sphere |x| = h) the integral of x . grad W is -3 times that of W.
// For poly6_spiky the gradient is the Spiky one, whose own W = 15/(pi h^6)(h - r)^3 is also
// normalised, so -3 holds for both kinds.
TEST_P(ReferenceKernel, GradientIntegratesToZeroAndPointsInward) {
  const Scene scene = make_scene("dfpbf", GetParam());
  const ReferenceSolver ref(scene, InitialState{});
  const double h = scene.support_radius();
  glm::dvec3 sum_grad(0.0);
  double sum_xgrad = 0.0;
  double max_grad = 0.0;
  int outward = 0, negative = 0, not_antisymmetric = 0, not_symmetric = 0;
  // The midpoints lie off-centre, so x and -x are distinct sample points of the same values.
  const double cell = for_each_midpoint(h, 120, [&](const glm::dvec3& x) {
    const glm::dvec3 g = ref.kernel_gradient(x);
    const glm::dvec3 gm = ref.kernel_gradient(-x);
    sum_grad += g;
    sum_xgrad += glm::dot(x, g);
    max_grad = std::max(max_grad, glm::length(g));
    if (glm::dot(x, g) > 0.0) ++outward;
    if (ref.kernel(x) < 0.0) ++negative;
    if (glm::length(g + gm) > 1e-12 * (1.0 + glm::length(g))) ++not_antisymmetric;
    if (std::abs(ref.kernel(x) - ref.kernel(-x)) > 1e-12 * ref.kernel(glm::dvec3(0.0))) ++not_symmetric;
  });
  sum_grad *= cell;
  sum_xgrad *= cell;
  EXPECT_LT(glm::length(sum_grad), 1e-9 / h);
  EXPECT_NEAR(sum_xgrad, -3.0, 5e-3);
  EXPECT_GT(max_grad, 0.0);
  EXPECT_EQ(outward, 0);
  EXPECT_EQ(negative, 0);
  EXPECT_EQ(not_antisymmetric, 0);
  EXPECT_EQ(not_symmetric, 0);
  EXPECT_EQ(glm::length(ref.kernel_gradient(glm::dvec3(0.0))), 0.0);
  EXPECT_EQ(ref.kernel(glm::dvec3(h * 1.001, 0.0, 0.0)), 0.0);
  EXPECT_EQ(glm::length(ref.kernel_gradient(glm::dvec3(0.0, h * 1.001, 0.0))), 0.0);
}

// The gradient is the derivative of the function it belongs to: the cubic's own W, and for
// poly6_spiky the Spiky kernel 15/(pi h^6)(h - r)^3 (docs/physics.md pairs Poly6 W with Spiky
// grad W). Central differences along a few directions.
TEST_P(ReferenceKernel, GradientMatchesFiniteDifferences) {
  const Scene scene = make_scene("dfpbf", GetParam());
  const ReferenceSolver ref(scene, InitialState{});
  const double h = scene.support_radius();
  const double pi = 3.14159265358979323846;
  auto w_of_grad = [&](const glm::dvec3& x) {
    if (GetParam() == KernelKind::cubic) return ref.kernel(x);
    const double r = glm::length(x);
    return r < h ? 15.0 / (pi * std::pow(h, 6)) * std::pow(h - r, 3) : 0.0;
  };
  const glm::dvec3 dirs[] = {glm::normalize(glm::dvec3(1, 0, 0)),
                             glm::normalize(glm::dvec3(1, 2, -1)),
                             glm::normalize(glm::dvec3(-0.3, 0.5, 0.8))};
  const double eps = 1e-6 * h;
  for (const auto& dir : dirs) {
    for (double q : {0.1, 0.3, 0.45, 0.55, 0.7, 0.9}) {
      const glm::dvec3 x = q * h * dir;
      const glm::dvec3 g = ref.kernel_gradient(x);
      for (int a = 0; a < 3; ++a) {
        glm::dvec3 e(0.0);
        e[a] = eps;
        const double fd = (w_of_grad(x + e) - w_of_grad(x - e)) / (2.0 * eps);
        EXPECT_NEAR(g[a], fd, 1e-6 * glm::length(g) + 1e-9) << kind_name(GetParam()) << " q=" << q;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Kinds, ReferenceKernel,
                         ::testing::Values(KernelKind::cubic, KernelKind::poly6_spiky),
                         [](const ::testing::TestParamInfo<KernelKind>& info) {
                           return std::string(kind_name(info.param));
                         });

// The fluid volume is the inverse lattice sum: the initial lattice is exactly at rest density
// everywhere a particle has a full neighbourhood, for both kernels (checked above), and V is
// of the order of the lattice cell s^3 (the kernel sum is a Riemann sum of its unit integral).
TEST(ReferenceVolume, FluidVolumeNearLatticeCell) {
  for (KernelKind k : {KernelKind::cubic, KernelKind::poly6_spiky}) {
    const Scene scene = make_scene("dfpbf", k);
    const ReferenceSolver ref(scene, InitialState{});
    const double cell = std::pow(scene.lattice_spacing(), 3);
    EXPECT_NEAR(ref.fluid_volume() / cell, 1.0, 0.05) << kind_name(k);
  }
}

}  // namespace
