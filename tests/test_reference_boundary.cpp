// Tests of the reference's boundary volumes (host/reference/reference_setup.cpp) against Akinci
// et al. 2012 and docs/physics.md "Boundary volume (Akinci et al. 2012, scaled)": flat layers,
// the calibrated scale, the scale multiplying every volume.
#include "reference_test_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace {

using namespace dfpbf::test::reference_tests;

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

}  // namespace
