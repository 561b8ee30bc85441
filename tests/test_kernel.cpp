// The engine's smoothing kernels: normalised, non-negative, with a gradient that integrates to
// zero and points inward (docs/physics.md, "Kernels").
#include "cuda/physics/sph_kernel.cuh"

#include <gtest/gtest.h>

#include <cmath>

using namespace dfpbf;

namespace {

struct KernelCase {
  KernelType type;
  const char* name;
};

class KernelProperties : public ::testing::TestWithParam<KernelCase> {};

TEST_P(KernelProperties, IntegratesToOneAndGradientToZero) {
  const float h = 0.1f;
  const SphKernel k = make_sph_kernel(GetParam().type, h);
  // Midpoint rule on a grid of 120^3 cells over [-h, h]^3.
  const int n = 120;
  const double cell = 2.0 * h / n;
  double integral = 0.0, gx = 0.0, gy = 0.0, gz = 0.0, gabs = 0.0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int l = 0; l < n; ++l) {
        const Vec3 x{static_cast<float>(-h + (i + 0.5) * cell), static_cast<float>(-h + (j + 0.5) * cell),
                     static_cast<float>(-h + (l + 0.5) * cell)};
        const float r2 = length_squared(x);
        integral += k.w(r2);
        const Vec3 g = k.grad(x, r2);
        gx += g.x;
        gy += g.y;
        gz += g.z;
        gabs += length(g);
      }
  const double dv = cell * cell * cell;
  EXPECT_NEAR(integral * dv, 1.0, 2e-3) << GetParam().name;
  EXPECT_LT(std::abs(gx) / gabs, 1e-5);
  EXPECT_LT(std::abs(gy) / gabs, 1e-5);
  EXPECT_LT(std::abs(gz) / gabs, 1e-5);
}

TEST_P(KernelProperties, NonNegativeCompactAndGradientPointsInward) {
  const float h = 0.1f;
  const SphKernel k = make_sph_kernel(GetParam().type, h);
  for (int i = 0; i <= 1000; ++i) {
    const float r = 1.2f * h * static_cast<float>(i) / 1000.0f;
    const Vec3 x{r * 0.6f, -r * 0.8f, 0.0f};
    const float r2 = length_squared(x);
    const float w = k.w(r2);
    EXPECT_GE(w, 0.0f) << "r = " << r;
    if (r >= h) {
      EXPECT_EQ(w, 0.0f) << "r = " << r;
    }
    const Vec3 g = k.grad(x, r2);
    // Moving outward never increases W: the gradient has no outward component.
    EXPECT_LE(dot(g, x), 1e-6f * std::max(1.0f, length(g) * r)) << "r = " << r;
    const Vec3 gm = k.grad(-x, r2);
    EXPECT_FLOAT_EQ(gm.x, -g.x);
    EXPECT_FLOAT_EQ(gm.y, -g.y);
  }
  // W falls monotonically with distance.
  float previous = k.w(0.0f);
  for (int i = 1; i <= 100; ++i) {
    const float r = h * static_cast<float>(i) / 100.0f;
    const float w = k.w(r * r);
    EXPECT_LE(w, previous);
    previous = w;
  }
}

// Only the cubic spline: Spiky is not the gradient of Poly6, by design of Mueller et al. 2003.
// alpha_and_density() takes W and its gradient from one square root; the densities it forms
// must be the same bits as density_ratio()'s, so both values must be w()'s and grad()'s exactly.
TEST_P(KernelProperties, WAndGradIsTheSameBitsAsWAndGrad) {
  const SphKernel k = make_sph_kernel(GetParam().type, 0.1f);
  uint32_t state = 12345u;
  auto next = [&] {
    state = state * 1664525u + 1013904223u;
    return (static_cast<float>(state >> 8) / 16777216.0f) * 0.24f - 0.12f;  // past the support too
  };
  int inside = 0;
  for (int n = 0; n < 20000; ++n) {
    const Vec3 x = n == 0 ? Vec3{0.0f, 0.0f, 0.0f} : Vec3{next(), next(), next()};
    const float r2 = length_squared(x);
    float w;
    Vec3 g;
    k.w_and_grad(x, r2, w, g);
    const Vec3 want = k.grad(x, r2);
    ASSERT_EQ(w, k.w(r2)) << "at r2 = " << r2;
    ASSERT_EQ(g.x, want.x);
    ASSERT_EQ(g.y, want.y);
    ASSERT_EQ(g.z, want.z);
    inside += r2 < k.h2 ? 1 : 0;
  }
  EXPECT_GT(inside, 1000);
}

TEST(EngineKernel, CubicGradientMatchesFiniteDifferenceOfW) {
  const float h = 0.1f;
  const SphKernel k = make_sph_kernel(KernelType::cubic, h);
  for (float r : {0.013f, 0.031f, 0.049f, 0.051f, 0.07f, 0.093f}) {
    const double e = 1e-4 * h;
    const double wp = k.w((r + e) * (r + e)), wm = k.w((r - e) * (r - e));
    const double fd = (wp - wm) / (2 * e);
    const Vec3 g = k.grad(Vec3{r, 0, 0}, r * r);
    EXPECT_NEAR(g.x, fd, 2e-3 * std::abs(fd) + 1e-2) << "r = " << r;
  }
}

INSTANTIATE_TEST_SUITE_P(Engine, KernelProperties,
                         ::testing::Values(KernelCase{KernelType::cubic, "cubic"},
                                           KernelCase{KernelType::poly6_spiky, "poly6_spiky"}),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace
