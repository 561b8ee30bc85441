// Tests of the reference's density and divergence solvers (host/reference/reference_density.cpp,
// reference_velocity.cpp) against properties that follow from docs/physics.md and the paper: rest
// density of the initial lattice, the solvers lowering their own error, the direction of the
// corrections, C^v as the negative SPH divergence.
#include "reference_test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace {

using namespace dfpbf::test::reference_tests;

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

// An n^3 resting lattice moving with v = -k (x - centre), its neighbour sets and alpha found.
ReferenceSolver converging_lattice(const Scene& scene, int n, glm::dvec3 centre, double k) {
  InitialState st = fluid_only(lattice(n, n, n, scene.lattice_spacing()));
  for (std::size_t i = 0; i < st.fluid_positions.size(); ++i)
    st.fluid_velocities[i] = -k * (st.fluid_positions[i] - centre);
  ReferenceSolver ref(scene, st);
  ref.set_dt(scene.time.dt);
  ref.find_neighbours();
  ref.compute_alpha();
  return ref;
}

TEST_P(ReferenceDivergence, ConvergingFieldErrorDecreases) {
  const Scene scene = make_scene("rdfpbf", GetParam());
  const int n = 10;
  const double s = scene.lattice_spacing();
  ReferenceSolver ref = converging_lattice(scene, n, 0.5 * (n - 1) * s * glm::dvec3(1.0), 2.0);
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
  const double k = 1.5;
  ReferenceSolver ref = converging_lattice(scene, n, glm::dvec3(0.1, -0.2, 0.3), k);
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

}  // namespace
