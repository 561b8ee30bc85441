// Tests of the independent CPU reference (host/reference/) against properties that follow from
// docs/physics.md and the paper, not against numbers the reference itself produced: kernel
// normalisation, rest density of the initial lattice, the solvers lowering their own error,
// the boundary volumes of Akinci et al. 2012, and the bookkeeping of one step (Algorithm A4).
#include "engine/method_registry.h"
#include "reference/reference_solver.h"

#include <gtest/gtest.h>

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using dfpbf::InitialState;
using dfpbf::KernelKind;
using dfpbf::Scene;
using dfpbf::reference::ReferenceSolver;

constexpr double kR = 0.025;  // particle radius: s = 0.05, h = 0.1

Scene make_scene(std::string method, KernelKind kernel) {
  Scene s;
  s.name = "reference-test";
  s.particle_radius = kR;
  s.rest_density = 1000.0;
  s.gravity = glm::dvec3(0.0, 0.0, -9.81);
  s.container.min = glm::dvec3(-2.0);
  s.container.max = glm::dvec3(2.0);
  s.solver.method = method;
  s.solver.kernel = kernel;
  s.solver.omega = (method == "rpbf" || method == "rdfpbf") ? 0.1 : 0.0;
  s.time.mode = dfpbf::TimeStepMode::fixed;
  s.time.dt = 0.005;
  return s;
}

// nx * ny * nz points of spacing `spacing` starting at `origin`, x fastest.
std::vector<glm::dvec3> lattice(int nx, int ny, int nz, double spacing,
                                glm::dvec3 origin = glm::dvec3(0.0)) {
  std::vector<glm::dvec3> p;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) p.push_back(origin + spacing * glm::dvec3(i, j, k));
  return p;
}

int lattice_index(int i, int j, int k, int nx, int ny) { return i + nx * (j + ny * k); }

InitialState fluid_only(std::vector<glm::dvec3> positions) {
  InitialState st;
  st.fluid_velocities.assign(positions.size(), glm::dvec3(0.0));
  st.fluid_positions = std::move(positions);
  return st;
}

// One layer of boundary particles on the six faces of [lo, hi], spacing <= `spacing`, every
// surface lattice point once.
std::vector<glm::dvec3> box_surface(glm::dvec3 lo, glm::dvec3 hi, double spacing) {
  std::vector<glm::dvec3> p;
  int n[3];
  glm::dvec3 step;
  for (int a = 0; a < 3; ++a) {
    n[a] = static_cast<int>(std::ceil((hi[a] - lo[a]) / spacing - 1e-9));
    step[a] = (hi[a] - lo[a]) / n[a];
  }
  for (int k = 0; k <= n[2]; ++k)
    for (int j = 0; j <= n[1]; ++j)
      for (int i = 0; i <= n[0]; ++i) {
        if (i != 0 && i != n[0] && j != 0 && j != n[1] && k != 0 && k != n[2]) continue;
        p.push_back(lo + glm::dvec3(i * step.x, j * step.y, k * step.z));
      }
  return p;
}

const char* kind_name(KernelKind k) { return k == KernelKind::cubic ? "cubic" : "poly6_spiky"; }

// ---------------------------------------------------------------------------------------------
// Kernels

class ReferenceKernel : public ::testing::TestWithParam<KernelKind> {};

// Midpoint quadrature on a fine grid over the cube [-h, h]^3 that holds the support ball.
TEST_P(ReferenceKernel, IntegratesToOneOverTheBall) {
  const Scene scene = make_scene("dfpbf", GetParam());
  const ReferenceSolver ref(scene, InitialState{});
  const double h = scene.support_radius();
  const int n = 160;
  const double d = 2.0 * h / n;
  double integral = 0.0;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const glm::dvec3 x = -glm::dvec3(h) + d * (glm::dvec3(i, j, k) + 0.5);
        integral += ref.kernel(x);
      }
  integral *= d * d * d;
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
  const int n = 120;
  const double d = 2.0 * h / n;
  glm::dvec3 sum_grad(0.0);
  double sum_xgrad = 0.0;
  double max_grad = 0.0;
  int outward = 0, negative = 0, not_antisymmetric = 0, not_symmetric = 0;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        // Shifted off-centre so that x and -x are distinct sample points of the same values.
        const glm::dvec3 x = -glm::dvec3(h) + d * (glm::dvec3(i, j, k) + 0.5);
        const glm::dvec3 g = ref.kernel_gradient(x);
        const glm::dvec3 gm = ref.kernel_gradient(-x);
        sum_grad += g;
        sum_xgrad += glm::dot(x, g);
        max_grad = std::max(max_grad, glm::length(g));
        if (glm::dot(x, g) > 0.0) ++outward;
        if (ref.kernel(x) < 0.0) ++negative;
        if (glm::length(g + gm) > 1e-12 * (1.0 + glm::length(g))) ++not_antisymmetric;
        if (std::abs(ref.kernel(x) - ref.kernel(-x)) > 1e-12 * ref.kernel(glm::dvec3(0.0)))
          ++not_symmetric;
      }
  sum_grad *= d * d * d;
  sum_xgrad *= d * d * d;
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

// ---------------------------------------------------------------------------------------------
// Density

struct MethodKernel {
  std::string method;
  KernelKind kernel;
};

std::string method_kernel_name(const ::testing::TestParamInfo<MethodKernel>& info) {
  return std::string(info.param.method) + "_" + kind_name(info.param.kernel);
}

const MethodKernel kAllCombinations[] = {
    {"pbf", KernelKind::cubic},    {"rpbf", KernelKind::cubic},
    {"dfpbf", KernelKind::cubic},  {"rdfpbf", KernelKind::cubic},
    {"pbf", KernelKind::poly6_spiky}, {"rdfpbf", KernelKind::poly6_spiky},
    {"pbf_equality", KernelKind::cubic}};

class ReferenceDensity : public ::testing::TestWithParam<MethodKernel> {};

TEST_P(ReferenceDensity, RestingLatticeInteriorHasRestDensityAndZeroLambda) {
  const Scene scene = make_scene(GetParam().method, GetParam().kernel);
  const int n = 9;
  const double s = scene.lattice_spacing();
  ReferenceSolver ref(scene, fluid_only(lattice(n, n, n, s)));
  ref.find_neighbours();
  ref.compute_alpha();
  const std::vector<glm::dvec3> before = ref.predicted_positions();
  const double err = ref.density_iteration();

  const int centre = lattice_index(4, 4, 4, n, n);
  // h = 2s: the neighbours strictly closer than h are the 26 of the 3x3x3 block (distance
  // 2s itself is excluded; sqrt(4) is the first lattice distance not below 2).
  EXPECT_EQ(ref.fluid_neighbours()[centre].size(), 26u);
  EXPECT_TRUE(ref.boundary_neighbours()[centre].empty());
  EXPECT_NEAR(ref.densities()[centre], 1.0, 1e-9);
  EXPECT_NEAR(ref.lambdas()[centre], 0.0, 1e-9);
  EXPECT_LT(ref.alphas()[centre], 0.0);
  // A corner lacks most of its neighbours.
  EXPECT_LT(ref.densities()[0], 0.9);
  // Nobody is compressed, so the error is (numerically) zero and, for the inequality
  // constraint, nobody moves.
  EXPECT_LT(err, 1e-12);
  EXPECT_LE(ref.densities()[centre], 1.0 + 1e-9);
  if (GetParam().method == "dfpbf" || GetParam().method == "rdfpbf") {
    double moved = 0.0;
    for (std::size_t i = 0; i < before.size(); ++i)
      moved = std::max(moved, glm::length(ref.predicted_positions()[i] - before[i]));
    EXPECT_LT(moved, 1e-12);
  }
}

// A block of spacing 0.95 * 2r surrounded by nothing is over-dense inside; iterating the
// solver must lower err_k (Algorithm A1). The inequality constraint of DFPBF converges
// steadily; the equality constraint of PBF (every C_i, the free surface included, solved by
// Jacobi without averaging) lowers err only over the first iterations and then oscillates,
// so only those are asserted for it.
TEST_P(ReferenceDensity, CompressedBlockErrorDecreases) {
  const Scene scene = make_scene(GetParam().method, GetParam().kernel);
  const int n = 10;
  ReferenceSolver ref(scene, fluid_only(lattice(n, n, n, 0.95 * scene.lattice_spacing())));
  ref.find_neighbours();
  ref.compute_alpha();
  // Closer spacing: more neighbours than the 26 of the rest lattice.
  const int centre = lattice_index(5, 5, 5, n, n);
  EXPECT_GT(ref.fluid_neighbours()[centre].size(), 26u);
  std::vector<double> errs;
  for (int k = 0; k < 6; ++k) errs.push_back(ref.density_iteration());
  ASSERT_GT(errs[0], 1e-2);
  EXPECT_LT(errs[1], errs[0]);
  EXPECT_LT(errs[2], errs[1]);
  const bool inequality = GetParam().method == "dfpbf" || GetParam().method == "rdfpbf";
  if (inequality) {
    for (int k = 3; k < 6; ++k) EXPECT_LT(errs[k], errs[k - 1]) << "iteration " << k + 1;
    EXPECT_LT(errs.back(), 0.1 * errs.front());
  }
}

// Macklin's s_corr (PBF/RPBF with scorr_k > 0) is a pure repulsion: s_ij < 0 and grad W_ij
// points from i toward j, so it moves a corner particle of a resting block outward compared
// with the same iteration without it.
TEST(ReferenceDensityScorr, RepelsOutward) {
  Scene scene = make_scene("pbf", KernelKind::cubic);
  const int n = 6;
  const InitialState st = fluid_only(lattice(n, n, n, scene.lattice_spacing()));
  glm::dvec3 moved[2];
  for (int with = 0; with < 2; ++with) {
    scene.solver.scorr_k = with ? 0.1 : 0.0;
    ReferenceSolver ref(scene, st);
    ref.find_neighbours();
    ref.compute_alpha();
    ref.density_iteration();
    moved[with] = ref.predicted_positions()[0] - st.fluid_positions[0];
  }
  const glm::dvec3 extra = moved[1] - moved[0];
  // Corner 0 is at the minimum corner: outward is -x, -y, -z.
  EXPECT_LT(extra.x, 0.0);
  EXPECT_LT(extra.y, 0.0);
  EXPECT_LT(extra.z, 0.0);
  // Without s_corr PBF's constraint, clamped at zero, leaves the under-dense corner alone ...
  EXPECT_EQ(moved[0].x, 0.0);
  // ... and Macklin & Mueller's equality form pulls it inward.
  {
    Scene eq = make_scene("pbf_equality", KernelKind::cubic);
    ReferenceSolver ref(eq, st);
    ref.find_neighbours();
    ref.compute_alpha();
    ref.density_iteration();
    EXPECT_GT(ref.predicted_positions()[0].x - st.fluid_positions[0].x, 0.0);
  }
  // s_corr only for the PBF family: DFPBF ignores scorr_k.
  Scene df = make_scene("dfpbf", KernelKind::cubic);
  df.solver.scorr_k = 0.1;
  ReferenceSolver ref(df, st);
  ref.find_neighbours();
  ref.compute_alpha();
  ref.density_iteration();
  EXPECT_EQ(ref.predicted_positions()[0], st.fluid_positions[0]);
}

INSTANTIATE_TEST_SUITE_P(Methods, ReferenceDensity, ::testing::ValuesIn(kAllCombinations),
                         method_kernel_name);

// Positive-error particles get negative lambda (alpha < 0) and are pushed away from their
// neighbours: two particles closer than the rest spacing, in a compressed cluster, separate.
TEST(ReferenceDensityDirection, CorrectionSeparatesCompressedParticles) {
  const Scene scene = make_scene("dfpbf", KernelKind::cubic);
  ReferenceSolver ref(scene, fluid_only(lattice(4, 4, 4, 0.6 * scene.lattice_spacing())));
  ref.find_neighbours();
  ref.compute_alpha();
  const auto before = ref.predicted_positions();
  ref.density_iteration();
  const auto& after = ref.predicted_positions();
  for (std::size_t i = 0; i < after.size(); ++i) EXPECT_LT(ref.lambdas()[i], 0.0) << i;
  // The opposite corners of the cluster move apart.
  const double d0 = glm::length(before.front() - before.back());
  const double d1 = glm::length(after.front() - after.back());
  EXPECT_GT(d1, d0);
}

// ---------------------------------------------------------------------------------------------
// Divergence solver

class ReferenceDivergence : public ::testing::TestWithParam<KernelKind> {};

TEST_P(ReferenceDivergence, ConvergingFieldErrorDecreases) {
  const Scene scene = make_scene("rdfpbf", GetParam());
  const int n = 10;
  const double s = scene.lattice_spacing();
  InitialState st = fluid_only(lattice(n, n, n, s));
  const glm::dvec3 centre = 0.5 * (n - 1) * s * glm::dvec3(1.0);
  const double k = 2.0;
  for (std::size_t i = 0; i < st.fluid_positions.size(); ++i)
    st.fluid_velocities[i] = -k * (st.fluid_positions[i] - centre);
  ReferenceSolver ref(scene, st);
  ref.set_dt(scene.time.dt);
  ref.find_neighbours();
  ref.compute_alpha();
  std::vector<double> errs;
  for (int it = 0; it < 6; ++it) errs.push_back(ref.velocity_iteration());
  ASSERT_GT(errs[0], 0.0);
  for (int it = 1; it < 6; ++it) EXPECT_LT(errs[it], errs[it - 1]) << "iteration " << it + 1;
  EXPECT_LT(errs.back(), 0.5 * errs.front());
}

// In the interior of a lattice, C^v of eq. (14) is the negative SPH divergence: a field
// v = -k (x - c) with div v = -3k gives C^v = +3k (the first-order consistency of the
// discrete gradient on a full lattice, up to the lattice sum error).
TEST_P(ReferenceDivergence, InteriorConstraintIsMinusDivergence) {
  const Scene scene = make_scene("dfpbf", GetParam());
  const int n = 9;
  const double s = scene.lattice_spacing();
  InitialState st = fluid_only(lattice(n, n, n, s));
  const glm::dvec3 centre(0.1, -0.2, 0.3);
  const double k = 1.5;
  for (std::size_t i = 0; i < st.fluid_positions.size(); ++i)
    st.fluid_velocities[i] = -k * (st.fluid_positions[i] - centre);
  ReferenceSolver ref(scene, st);
  ref.set_dt(scene.time.dt);
  ref.find_neighbours();
  ref.compute_alpha();
  ref.velocity_iteration();
  const int mid = lattice_index(4, 4, 4, n, n);
  EXPECT_NEAR(ref.divergence()[mid], 3.0 * k, 0.15 * 3.0 * k);
  EXPECT_LT(ref.lambdas()[mid], 0.0);
}

INSTANTIATE_TEST_SUITE_P(Kinds, ReferenceDivergence,
                         ::testing::Values(KernelKind::cubic, KernelKind::poly6_spiky),
                         [](const ::testing::TestParamInfo<KernelKind>& info) {
                           return std::string(kind_name(info.param));
                         });

// ---------------------------------------------------------------------------------------------
// Boundary volumes

TEST(ReferenceBoundary, FlatLayerVolumesEqualInsideLargerAtEdges) {
  Scene scene = make_scene("dfpbf", KernelKind::cubic);
  scene.boundary_volume_calibrated = false;  // plain Akinci et al. 2012: V_b = 1 / sum_k W_bk
  scene.boundary_volume_scale = 1.0;
  const int n = 41;
  InitialState st;
  st.boundary_positions = lattice(n, n, 1, scene.particle_radius);  // spacing r
  ReferenceSolver ref(scene, st);
  const auto& vb = ref.boundary_volumes();
  ASSERT_EQ(vb.size(), static_cast<std::size_t>(n * n));
  // h = 4r: a particle at least 4 spacings from every edge sees a full neighbourhood.
  const double inner = vb[lattice_index(20, 20, 0, n, n)];
  EXPECT_GT(inner, 0.0);
  for (int j = 4; j <= n - 5; ++j)
    for (int i = 4; i <= n - 5; ++i)
      EXPECT_NEAR(vb[lattice_index(i, j, 0, n, n)], inner, 1e-12 * inner) << i << "," << j;
  for (int i = 0; i < n; ++i) {
    EXPECT_GT(vb[lattice_index(i, 0, 0, n, n)], inner * (1.0 + 1e-6)) << i;
    EXPECT_GT(vb[lattice_index(0, i, 0, n, n)], inner * (1.0 + 1e-6)) << i;
    EXPECT_GT(vb[lattice_index(n - 1, i, 0, n, n)], inner * (1.0 + 1e-6)) << i;
  }
  // Fewer neighbours, larger volume: corner > edge middle > interior.
  EXPECT_GT(vb[lattice_index(0, 0, 0, n, n)], vb[lattice_index(20, 0, 0, n, n)]);
  // The layer is denser than the fluid lattice (spacing r against 2r), so a sample's volume is
  // well below the fluid volume.
  EXPECT_LT(inner, ref.fluid_volume());
}

// docs/physics.md "Boundary volume (Akinci et al. 2012, scaled)": a resting lattice block one
// spacing above a large flat wall. With the calibrated gamma the middle particle of the bottom
// layer (directly above a wall sample, far from every edge of block and wall) is at rest
// density; with plain Akinci volumes (gamma = 1) the single wall layer outweighs the missing
// fluid and it starts compressed -- the reason the calibration exists.
struct WallBlock {
  InitialState state;
  int nx = 0, ny = 0, mid = 0;  // mid: the middle particle of the bottom fluid layer
};

WallBlock block_on_wall(const Scene& scene) {
  const double s = scene.lattice_spacing();
  const double b = scene.boundary_spacing * scene.particle_radius;
  // 2 m x 2 m wall at z = 0, samples on the grid (i b, j b, 0), -1 <= x, y <= 1.
  const int nw = static_cast<int>(std::lround(2.0 / b)) + 1;
  WallBlock wb;
  // 0.5 m x 0.5 m x 0.3 m block (11 x 11 x 7 points of spacing s), centred over the wall, its
  // bottom layer one spacing above it; every fluid column stands on a wall sample.
  wb.nx = wb.ny = 11;
  wb.state = fluid_only(lattice(wb.nx, wb.ny, 7, s, glm::dvec3(-0.25, -0.25, s)));
  wb.state.boundary_positions = lattice(nw, nw, 1, b, glm::dvec3(-1.0, -1.0, 0.0));
  wb.mid = lattice_index(5, 5, 0, wb.nx, wb.ny);
  return wb;
}

double bottom_middle_density(const Scene& scene) {
  const WallBlock wb = block_on_wall(scene);
  EXPECT_LT(glm::length(wb.state.fluid_positions[wb.mid] -
                        glm::dvec3(0.0, 0.0, scene.lattice_spacing())), 1e-12);
  ReferenceSolver ref(scene, wb.state);
  ref.find_neighbours();
  ref.compute_alpha();
  ref.density_iteration();
  EXPECT_FALSE(ref.boundary_neighbours()[wb.mid].empty());
  return ref.densities()[wb.mid];
}

TEST(ReferenceBoundary, CalibratedWallGivesRestDensityPlainAkinciCompresses) {
  for (KernelKind k : {KernelKind::cubic, KernelKind::poly6_spiky}) {
    Scene scene = make_scene("dfpbf", k);
    scene.boundary_spacing = 1.0;  // b = r
    ASSERT_TRUE(scene.boundary_volume_calibrated);  // the default
    const double rho = bottom_middle_density(scene);
    EXPECT_NEAR(rho, 1.0, 1e-3) << kind_name(k);
    // The calibration is exact for this configuration, not just close.
    EXPECT_NEAR(rho, 1.0, 1e-9) << kind_name(k);
  }
  Scene plain = make_scene("dfpbf", KernelKind::cubic);
  plain.boundary_spacing = 1.0;
  plain.boundary_volume_calibrated = false;
  plain.boundary_volume_scale = 1.0;
  EXPECT_GT(bottom_middle_density(plain), 1.03);
}

// The same with a coarser wall, b = 2r (the calibration depends on b).
TEST(ReferenceBoundary, CalibratedCoarseWallGivesRestDensity) {
  Scene scene = make_scene("dfpbf", KernelKind::cubic);
  scene.boundary_spacing = 2.0;
  EXPECT_NEAR(bottom_middle_density(scene), 1.0, 1e-3);
}

// gamma < 1 (one plain wall layer weighs more than the missing fluid) but not absurdly small,
// for both the default spacing b = r and b = 2r. docs/physics.md quotes gamma ~ 0.68 for b = r
// (r = 0.025, cubic); the definition evaluates to 0.699 there (0.701 for b = 2r), hence the
// loose tolerance -- the exact check is the rest density above.
TEST(ReferenceBoundary, CalibratedScaleInRange) {
  for (double spacing : {1.0, 2.0}) {
    Scene scene = make_scene("dfpbf", KernelKind::cubic);
    scene.boundary_spacing = spacing;
    const ReferenceSolver ref(scene, InitialState{});
    const double gamma = ref.boundary_volume_scale();
    EXPECT_GT(gamma, 0.3) << "b = " << spacing << " r";
    EXPECT_LT(gamma, 1.0) << "b = " << spacing << " r";
    if (spacing == 1.0) {
      EXPECT_NEAR(gamma, 0.68, 0.03);
    }
  }
}

// Not calibrated: gamma is the scene's number and multiplies every V_b exactly; the calibrated
// volumes are the plain ones times the calibrated gamma.
TEST(ReferenceBoundary, ScaleMultipliesEveryVolume) {
  Scene scene = make_scene("dfpbf", KernelKind::cubic);
  scene.container.min = glm::dvec3(0.0);
  scene.container.max = glm::dvec3(0.6, 0.4, 0.5);
  InitialState st;
  st.boundary_positions = box_surface(scene.container.min, scene.container.max,
                                      scene.boundary_spacing * scene.particle_radius);
  scene.boundary_volume_calibrated = false;
  scene.boundary_volume_scale = 1.0;
  const ReferenceSolver one(scene, st);
  scene.boundary_volume_scale = 0.5;
  const ReferenceSolver half(scene, st);
  scene.boundary_volume_calibrated = true;
  const ReferenceSolver calibrated(scene, st);
  EXPECT_EQ(one.boundary_volume_scale(), 1.0);
  EXPECT_EQ(half.boundary_volume_scale(), 0.5);
  const double gamma = calibrated.boundary_volume_scale();
  ASSERT_EQ(one.boundary_volumes().size(), st.boundary_positions.size());
  ASSERT_EQ(half.boundary_volumes().size(), st.boundary_positions.size());
  ASSERT_EQ(calibrated.boundary_volumes().size(), st.boundary_positions.size());
  for (std::size_t b = 0; b < st.boundary_positions.size(); ++b) {
    const double v1 = one.boundary_volumes()[b];
    EXPECT_GT(v1, 0.0) << b;
    EXPECT_EQ(half.boundary_volumes()[b], 0.5 * v1) << b;
    EXPECT_NEAR(calibrated.boundary_volumes()[b], gamma * v1, 1e-15 * v1) << b;
  }
}

// ---------------------------------------------------------------------------------------------
// Viscosity

TEST(ReferenceViscosity, UniformFlowUnchangedShearSmoothed) {
  Scene scene = make_scene("dfpbf", KernelKind::cubic);
  scene.solver.viscosity = 0.01;
  const int n = 8;
  const double s = scene.lattice_spacing();
  InitialState st = fluid_only(lattice(n, n, n, s));
  for (auto& v : st.fluid_velocities) v = glm::dvec3(0.3, -0.1, 0.2);
  {
    ReferenceSolver ref(scene, st);
    ref.set_dt(scene.time.dt);
    ref.find_neighbours();
    ref.density_iteration();
    ref.apply_viscosity();
    for (const auto& v : ref.velocities()) EXPECT_LT(glm::length(v - glm::dvec3(0.3, -0.1, 0.2)), 1e-14);
  }
  // Alternating layers in x: v = +-1 along y. Viscosity pulls every particle toward the mean.
  for (std::size_t i = 0; i < st.fluid_positions.size(); ++i) {
    const int layer = static_cast<int>(std::lround(st.fluid_positions[i].x / s));
    st.fluid_velocities[i] = glm::dvec3(0.0, (layer % 2 == 0) ? 1.0 : -1.0, 0.0);
  }
  ReferenceSolver ref(scene, st);
  ref.set_dt(scene.time.dt);
  ref.find_neighbours();
  ref.density_iteration();
  ref.apply_viscosity();
  for (std::size_t i = 0; i < st.fluid_positions.size(); ++i) {
    const double before = st.fluid_velocities[i].y;
    const double after = ref.velocities()[i].y;
    EXPECT_LT(std::abs(after), std::abs(before)) << i;
    EXPECT_GT(after * before, 0.0) << i;  // smoothed, not overshot, at this small nu dt
  }
  // nu = 0 skips the step entirely.
  scene.solver.viscosity = 0.0;
  ReferenceSolver still(scene, st);
  still.set_dt(scene.time.dt);
  still.find_neighbours();
  still.density_iteration();
  still.apply_viscosity();
  for (std::size_t i = 0; i < st.fluid_positions.size(); ++i)
    EXPECT_EQ(still.velocities()[i], st.fluid_velocities[i]);
}

Scene small_tank(std::string m) {
  Scene scene = make_scene(m, KernelKind::cubic);
  scene.container.min = glm::dvec3(0.0);
  scene.container.max = glm::dvec3(0.6, 0.4, 0.5);
  scene.boundary_spacing = 1.0;
  return scene;
}

InitialState small_tank_state(const Scene& scene) {
  const double s = scene.lattice_spacing();
  // 5 x 7 x 8 fluid particles against the -x wall, one spacing from the walls.
  InitialState st = fluid_only(lattice(5, 7, 8, s, glm::dvec3(s)));
  st.boundary_positions = box_surface(scene.container.min, scene.container.max,
                                      scene.boundary_spacing * scene.particle_radius);
  return st;
}

// ---------------------------------------------------------------------------------------------
// The stop criteria are the means of the positive parts (steps 4.4 and 8.3), with dt in err^v.

TEST(ReferenceErrors, MeansOfPositiveParts) {
  const Scene scene = small_tank("rdfpbf");
  InitialState st = small_tank_state(scene);
  const glm::dvec3 c(0.15, 0.2, 0.2);
  for (std::size_t i = 0; i < st.fluid_positions.size(); ++i)
    st.fluid_velocities[i] = -1.0 * (st.fluid_positions[i] - c) + glm::dvec3(0.0, 0.0, -0.5);
  ReferenceSolver ref(scene, st);
  const double dt = 0.004;
  ref.set_dt(dt);
  ref.find_neighbours();
  ref.compute_alpha();
  const double err = ref.density_iteration();
  double sum = 0.0;
  for (double r : ref.densities()) sum += std::max(r - 1.0, 0.0);
  const double n = static_cast<double>(st.fluid_positions.size());
  EXPECT_GT(err, 0.0);  // where walls meet (edges, corners) they over-count a little
  EXPECT_NEAR(err, sum / n, 1e-15);
  for (std::size_t i = 0; i < ref.lambdas().size(); ++i) {
    if (ref.densities()[i] <= 1.0) {
      EXPECT_EQ(ref.lambdas()[i], 0.0) << i;
    } else {
      EXPECT_LT(ref.lambdas()[i], 0.0) << i;
    }
  }
  const double errv = ref.velocity_iteration();
  double sumv = 0.0;
  for (double cv : ref.divergence()) sumv += std::max(cv, 0.0);
  EXPECT_GT(errv, 0.0);
  EXPECT_NEAR(errv, dt * sumv / n, 1e-15);
  for (std::size_t i = 0; i < ref.lambdas().size(); ++i) {
    if (ref.divergence()[i] <= 0.0) {
      EXPECT_EQ(ref.lambdas()[i], 0.0) << i;
    } else {
      EXPECT_LT(ref.lambdas()[i], 0.0) << i;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Whole steps

// A lone particle has no neighbours: no correction, so one step is exactly the symplectic
// Euler of gravity (steps 1, 5, 9).
TEST(ReferenceStep, LoneParticleFallsFreely) {
  for (std::string m : {"pbf", "rdfpbf"}) {
    const Scene scene = make_scene(m, KernelKind::cubic);
    InitialState st = fluid_only({glm::dvec3(0.1, 0.2, 0.3)});
    st.fluid_velocities[0] = glm::dvec3(0.5, 0.0, 0.0);
    ReferenceSolver ref(scene, st);
    const double dt = scene.time.dt;
    const auto rep = ref.step();
    const glm::dvec3 v1 = glm::dvec3(0.5, 0.0, 0.0) + dt * scene.gravity;
    const glm::dvec3 x1 = glm::dvec3(0.1, 0.2, 0.3) + dt * v1;
    EXPECT_LT(glm::length(ref.velocities()[0] - v1), 1e-12);
    EXPECT_LT(glm::length(ref.positions()[0] - x1), 1e-14);
    EXPECT_DOUBLE_EQ(rep.dt, dt);
    EXPECT_EQ(rep.density_iterations, scene.solver.min_density_iterations);
    EXPECT_EQ(rep.density_error, 0.0);
    EXPECT_NEAR(rep.velocity_max, glm::length(v1), 1e-12);
    EXPECT_EQ(ref.step_index(), 1);
    EXPECT_DOUBLE_EQ(ref.time(), dt);
  }
}

TEST(ReferenceStep, DamBreakStepsReportConsistently) {
  for (std::string m : {"dfpbf", "rdfpbf"}) {
    const Scene scene = small_tank(m);
    ReferenceSolver ref(scene, small_tank_state(scene));
    for (int k = 1; k <= 10; ++k) {
      const auto rep = ref.step();
      EXPECT_EQ(ref.step_index(), k);
      EXPECT_GE(rep.density_iterations, scene.solver.min_density_iterations);
      EXPECT_LE(rep.density_iterations, scene.solver.max_density_iterations);
      // The loop stops early only when err met eta.
      if (rep.density_iterations < scene.solver.max_density_iterations) {
        EXPECT_LE(rep.density_error, scene.solver.density_error);
      }
      EXPECT_GT(rep.density_max, 1.0);  // someone at the walls is always a little compressed
      EXPECT_LT(rep.density_max, 1.1);
      EXPECT_GE(rep.velocity_iterations, scene.solver.min_velocity_iterations);
      EXPECT_LE(rep.velocity_iterations, scene.solver.max_velocity_iterations);
      EXPECT_TRUE(std::isfinite(rep.divergence_error));
      if (rep.velocity_iterations < scene.solver.max_velocity_iterations) {
        EXPECT_LE(rep.divergence_error, scene.solver.divergence_error);
      }
      double vmax = 0.0;
      for (const auto& v : ref.velocities()) vmax = std::max(vmax, glm::length(v));
      EXPECT_DOUBLE_EQ(rep.velocity_max, vmax);
    }
    EXPECT_NEAR(ref.time(), 10 * scene.time.dt, 1e-12);
  }
}

// PBF/RPBF: no divergence solver, so NaN and 0 velocity iterations; the density loop obeys the
// same rule. A resting block in free space without gravity, with Macklin's constraint-force
// mixing epsilon = 100: the equality constraint gives every under-dense particle a lambda, and
// with the default epsilon = 1e-6 a surface particle whose only neighbours sit near the edge
// of the support (tiny grad W) gets alpha ~ -1/epsilon and is thrown metres away within two
// steps. That is the method as specified, not the bookkeeping under test here.
// PBF and RPBF as the field runs them (C clamped at zero, alpha every iteration, the default
// epsilon of 1e-6 D0) on a block resting on the floor under gravity: no velocity solver, and every
// step meets eta within a few dozen iterations with the largest density under 1.03 rho0.
TEST(ReferenceStep, PbfReportsNoDivergenceAndMeetsEta) {
  for (std::string m : {"pbf", "rpbf"}) {
    Scene scene = small_tank(m);
    scene.solver.epsilon = dfpbf::builtin_methods().find(m)->defaults.epsilon;
    scene.solver.max_density_iterations = 100;
    ReferenceSolver ref(scene, small_tank_state(scene));
    for (int k = 1; k <= 20; ++k) {
      const auto rep = ref.step();
      EXPECT_EQ(rep.velocity_iterations, 0);
      EXPECT_TRUE(std::isnan(rep.divergence_error));
      EXPECT_LE(rep.density_iterations, 40) << m << " step " << k;
      EXPECT_LE(rep.density_error, scene.solver.density_error) << m << " step " << k;
      EXPECT_LE(rep.density_max, 1.03) << m << " step " << k;
    }
  }
}

// The fluid at the bottom of the tank rests on the boundary: with the container clamp off, the
// wall particles alone keep it from falling through (no particle below the floor or past a wall in
// any step), and its centre of mass falls far less than free fall would in the same time.
TEST(ReferenceStep, BoundaryHoldsTheFluid) {
  Scene scene = small_tank("rdfpbf");
  scene.clamp_to_container = false;
  const InitialState st = small_tank_state(scene);
  ReferenceSolver ref(scene, st);
  auto mean_z = [](const std::vector<glm::dvec3>& p) {
    double z = 0.0;
    for (const auto& q : p) z += q.z;
    return z / static_cast<double>(p.size());
  };
  const double z0 = mean_z(st.fluid_positions);
  const int steps = 40;
  for (int k = 0; k < steps; ++k) {
    ref.step();
    for (const auto& p : ref.positions())
      for (int a = 0; a < 3; ++a) {
        ASSERT_GT(p[a], scene.container.min[a]) << "step " << k + 1;
        ASSERT_LT(p[a], scene.container.max[a]) << "step " << k + 1;
      }
  }
  const double t = steps * scene.time.dt;
  const double free_fall = 0.5 * 9.81 * t * t;  // 0.196 m in 0.2 s, four times the bottom gap
  EXPECT_LT(z0 - mean_z(ref.positions()), 0.5 * free_fall);
}

TEST(ReferenceStep, CflTimeStep) {
  Scene scene = make_scene("dfpbf", KernelKind::cubic);
  scene.time.mode = dfpbf::TimeStepMode::cfl;
  scene.time.cfl_factor = 0.8;
  scene.time.dt = 0.005;
  scene.time.dt_min = 1e-4;
  scene.gravity = glm::dvec3(0.0);
  const double s = scene.lattice_spacing();
  {
    // At rest: dt = time.dt.
    ReferenceSolver ref(scene, fluid_only({glm::dvec3(0.0), glm::dvec3(1.0, 0.0, 0.0)}));
    EXPECT_DOUBLE_EQ(ref.step().dt, scene.time.dt);
  }
  {
    // vmax = 10 m/s: 0.8 * 0.4 * 0.05 / 10 = 0.0016, inside [dt_min, dt].
    InitialState st = fluid_only({glm::dvec3(0.0), glm::dvec3(1.0, 0.0, 0.0)});
    st.fluid_velocities[1] = glm::dvec3(0.0, 6.0, 8.0);
    ReferenceSolver ref(scene, st);
    const auto rep = ref.step();
    EXPECT_NEAR(rep.dt, 0.8 * 0.4 * s / 10.0, 1e-15);
    EXPECT_NEAR(ref.time(), rep.dt, 1e-15);
  }
  {
    // Very fast: clamped to dt_min. Slow: clamped to dt.
    InitialState st = fluid_only({glm::dvec3(0.0)});
    st.fluid_velocities[0] = glm::dvec3(0.0, 0.0, 1000.0);
    scene.container.max = glm::dvec3(100.0);
    ReferenceSolver fast(scene, st);
    EXPECT_DOUBLE_EQ(fast.step().dt, scene.time.dt_min);
    st.fluid_velocities[0] = glm::dvec3(0.01, 0.0, 0.0);
    ReferenceSolver slow(scene, st);
    EXPECT_DOUBLE_EQ(slow.step().dt, scene.time.dt);
  }
}

TEST(ReferenceStep, EscapeStopsTheRunNamingStepAndParticle) {
  Scene scene = make_scene("rdfpbf", KernelKind::cubic);
  scene.container.min = glm::dvec3(0.0);
  scene.container.max = glm::dvec3(1.0);
  scene.gravity = glm::dvec3(0.0);
  scene.clamp_to_container = false;  // the collision response would hold the particle in
  // Particle 2 moves out through +x; one step at rest first so the step number is 2.
  InitialState st = fluid_only({glm::dvec3(0.5), glm::dvec3(0.2), glm::dvec3(1.05, 0.5, 0.5)});
  ReferenceSolver ref(scene, st);
  ref.step();  // 1.05 < 1 + h: still inside the grown container
  ref.velocities()[2] = glm::dvec3(20.0, 0.0, 0.0);
  try {
    ref.step();
    FAIL() << "expected an escape";
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("step 2"), std::string::npos) << msg;
    EXPECT_NE(msg.find("particle 2"), std::string::npos) << msg;
  }
}

TEST(ReferenceStep, NonFiniteStateStopsTheRun) {
  Scene scene = make_scene("pbf", KernelKind::cubic);
  InitialState st = fluid_only({glm::dvec3(0.0), glm::dvec3(0.5), glm::dvec3(-0.5)});
  st.fluid_velocities[1] = glm::dvec3(std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0);
  ReferenceSolver ref(scene, st);
  try {
    ref.step();
    FAIL() << "expected a NaN stop";
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("step 1"), std::string::npos) << msg;
    EXPECT_NE(msg.find("particle 1"), std::string::npos) << msg;
  }
}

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
