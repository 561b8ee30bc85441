// Fluid lattices and box surfaces (host/scene/sampling.h): counts from the documented formulas,
// the paper's particle counts, spacing, centring, and a surface covered once and without holes.
#include "scene/sampling.h"
#include "scene/scene_loader.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <tuple>
#include <vector>

namespace {

using dfpbf::Box;
using glm::dvec3;

Box box(dvec3 lo, dvec3 hi) { return Box{lo, hi}; }

std::size_t fluid_count(const Box& b, double s) { return dfpbf::sample_fluid_block(b, s).size(); }

// The sorted distinct values of one coordinate.
std::vector<double> distinct(const std::vector<dvec3>& pts, int axis) {
  std::set<double> v;
  for (const dvec3& p : pts) v.insert(p[axis]);
  return {v.begin(), v.end()};
}

TEST(SamplingFluid, PaperDamBreakCounts) {
  // Section 4.1: 5 x W x 2 blocks at r = 0.025 (s = 0.05), and Figure 8's block at r = 0.02.
  EXPECT_EQ(fluid_count(box({0.5, 1.35, 0}, {5.5, 1.65, 2}), 0.05), 99u * 5 * 39);   // 19,305
  EXPECT_EQ(fluid_count(box({0.5, 1.25, 0}, {5.5, 1.75, 2}), 0.05), 99u * 9 * 39);   // 34,749
  EXPECT_EQ(fluid_count(box({0.5, 1.1, 0}, {5.5, 1.9, 2}), 0.05), 99u * 15 * 39);    // 57,915
  EXPECT_EQ(fluid_count(box({0.5, 1.0, 0}, {5.5, 2.0, 2}), 0.05), 99u * 19 * 39);    // 73,359
  EXPECT_EQ(fluid_count(box({0, 0, 0}, {1.5, 1.5, 2}), 0.04), 37u * 37 * 49);        // 67,081
  EXPECT_EQ(99u * 5 * 39, 19305u);
  EXPECT_EQ(99u * 9 * 39, 34749u);
  EXPECT_EQ(99u * 15 * 39, 57915u);
  EXPECT_EQ(99u * 19 * 39, 73359u);
  EXPECT_EQ(37u * 37 * 49, 67081u);
}

TEST(SamplingFluid, PerAxisCountFormula) {
  EXPECT_EQ(dfpbf::fluid_lattice_count(5.0, 0.05), 99);
  EXPECT_EQ(dfpbf::fluid_lattice_count(1.5, 0.04), 37);  // 37.5 spacings: ceil gives 38
  EXPECT_EQ(dfpbf::fluid_lattice_count(0.11, 0.05), 2);
  // Floating point lands just above or below a whole number of spacings; both count as it.
  EXPECT_GT(0.28 / 0.04, 7.0);
  EXPECT_EQ(dfpbf::fluid_lattice_count(0.28, 0.04), 6);
  EXPECT_LT((1.65 - 1.35) / 0.05, 6.0);
  EXPECT_EQ(dfpbf::fluid_lattice_count(1.65 - 1.35, 0.05), 5);
  // One spacing or less holds no particle.
  EXPECT_EQ(dfpbf::fluid_lattice_count(0.05, 0.05), 0);
  EXPECT_EQ(dfpbf::fluid_lattice_count(0.03, 0.05), 0);
  EXPECT_EQ(dfpbf::fluid_lattice_count(0.0, 0.05), 0);
  EXPECT_EQ(dfpbf::fluid_lattice_count(0.0501, 0.05), 1);
  EXPECT_TRUE(dfpbf::sample_fluid_block(box({0, 0, 0}, {1, 1, 0.05}), 0.05).empty());
}

TEST(SamplingFluid, LatticeSpacingAndCentring) {
  const double s = 0.04;
  const Box b = box({0.1, -0.3, 0.25}, {0.83, 0.2, 0.6});  // extents not multiples of s
  const std::vector<dvec3> pts = dfpbf::sample_fluid_block(b, s);
  const dvec3 e = b.max - b.min;
  std::size_t expected = 1;
  for (int a = 0; a < 3; ++a) {
    const int n = dfpbf::fluid_lattice_count(e[a], s);
    expected *= static_cast<std::size_t>(n);
    const std::vector<double> v = distinct(pts, a);
    ASSERT_EQ(v.size(), static_cast<std::size_t>(n)) << "axis " << a;
    for (std::size_t i = 1; i < v.size(); ++i) EXPECT_NEAR(v[i] - v[i - 1], s, 1e-12) << "axis " << a;
    // Centred: equal margins at the two faces, each more than half a spacing and at most one.
    const double lo_margin = v.front() - b.min[a];
    const double hi_margin = b.max[a] - v.back();
    EXPECT_NEAR(lo_margin, hi_margin, 1e-12) << "axis " << a;
    EXPECT_GT(lo_margin, 0.5 * s - 1e-12) << "axis " << a;
    EXPECT_LE(lo_margin, s + 1e-12) << "axis " << a;
  }
  EXPECT_EQ(pts.size(), expected);
  // x varies fastest, then y, then z (the documented order).
  ASSERT_GE(pts.size(), 2u);
  EXPECT_NEAR(pts[1].x - pts[0].x, s, 1e-12);
  EXPECT_EQ(pts[1].y, pts[0].y);
  EXPECT_EQ(pts[1].z, pts[0].z);
}

TEST(SamplingFluid, MultipleOfSpacingLeavesOneSpacingAtEachFace) {
  const std::vector<dvec3> pts = dfpbf::sample_fluid_block(box({0.5, 1.25, 0}, {5.5, 1.75, 2}), 0.05);
  const std::vector<double> x = distinct(pts, 0), z = distinct(pts, 2);
  EXPECT_NEAR(x.front(), 0.55, 1e-12);
  EXPECT_NEAR(x.back(), 5.45, 1e-12);
  EXPECT_NEAR(z.front(), 0.05, 1e-12);
  EXPECT_NEAR(z.back(), 1.95, 1e-12);
}

// (n+1)^3-style count written out independently of the library.
std::size_t surface_formula(const Box& b, double s) {
  std::size_t n[3];
  for (int a = 0; a < 3; ++a) {
    n[a] = static_cast<std::size_t>(std::max(1.0, std::ceil((b.max[a] - b.min[a]) / s - 1e-9)));
  }
  return (n[0] + 1) * (n[1] + 1) * (n[2] + 1) - (n[0] - 1) * (n[1] - 1) * (n[2] - 1);
}

const std::vector<std::pair<Box, double>>& surface_cases() {
  static const std::vector<std::pair<Box, double>> cases = {
      {box({0, 0, 0}, {1, 1, 1}), 0.25},
      {box({0, 0, 0}, {0.37, 0.2, 0.13}), 0.05},        // extents not multiples of s
      {box({-0.3, 0.1, 2.0}, {0.0, 0.45, 2.28}), 0.04},  // 0.28 / 0.04 just above 7
      {box({0, 0, 0}, {0.4, 0.4, 0.6}), 0.025},
      {box({0, 0, 0}, {0.01, 0.3, 0.2}), 0.05},          // thinner than one spacing: 1 interval
  };
  return cases;
}

TEST(SamplingSurface, CountMatchesFormula) {
  for (const auto& [b, s] : surface_cases()) {
    const std::vector<dvec3> pts = dfpbf::sample_box_surface(b, s);
    EXPECT_EQ(pts.size(), surface_formula(b, s));
    EXPECT_EQ(pts.size(), dfpbf::box_surface_count(b, s));
  }
  // The paper's dam-break box at spacing r = 0.025: 240 x 120 x 160 intervals.
  EXPECT_EQ(dfpbf::box_surface_count(box({0, 0, 0}, {6, 3, 4}), 0.025),
            241u * 121 * 161 - 239u * 119 * 159);
}

TEST(SamplingSurface, EveryPointOnTheSurfaceOnce) {
  for (const auto& [b, s] : surface_cases()) {
    const std::vector<dvec3> pts = dfpbf::sample_box_surface(b, s);
    std::set<std::tuple<double, double, double>> seen;
    for (const dvec3& p : pts) {
      bool on_face = false;
      for (int a = 0; a < 3; ++a) {
        EXPECT_GE(p[a], b.min[a]);
        EXPECT_LE(p[a], b.max[a]);
        on_face = on_face || p[a] == b.min[a] || p[a] == b.max[a];  // exact, on purpose
      }
      EXPECT_TRUE(on_face) << p.x << " " << p.y << " " << p.z;
      EXPECT_TRUE(seen.insert({p.x, p.y, p.z}).second) << "duplicate " << p.x << " " << p.y << " " << p.z;
    }
  }
}

TEST(SamplingSurface, EqualIntervalsNoLongerThanSpacing) {
  for (const auto& [b, s] : surface_cases()) {
    const std::vector<dvec3> pts = dfpbf::sample_box_surface(b, s);
    for (int a = 0; a < 3; ++a) {
      const std::vector<double> v = distinct(pts, a);
      const int n = dfpbf::surface_interval_count(b.max[a] - b.min[a], s);
      ASSERT_EQ(v.size(), static_cast<std::size_t>(n) + 1);
      EXPECT_EQ(v.front(), b.min[a]);
      EXPECT_EQ(v.back(), b.max[a]);
      const double step = (b.max[a] - b.min[a]) / n;
      EXPECT_LE(step, s * (1 + 1e-9));
      for (std::size_t i = 1; i < v.size(); ++i) EXPECT_NEAR(v[i] - v[i - 1], step, 1e-12);
    }
  }
}

TEST(SamplingSurface, EveryPointHasANeighbourWithinSpacing) {
  for (const auto& [b, s] : surface_cases()) {
    const std::vector<dvec3> pts = dfpbf::sample_box_surface(b, s);
    // Each face point's nearest other point lies within s: no holes wider than the spacing.
    for (std::size_t i = 0; i < pts.size(); ++i) {
      double best = 1e300;
      for (std::size_t j = 0; j < pts.size(); ++j) {
        if (i == j) continue;
        const dvec3 d = pts[i] - pts[j];
        best = std::min(best, std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z));
      }
      EXPECT_LE(best, s * (1 + 1e-9)) << "point " << i;
    }
  }
}

TEST(SamplingScene, BlocksVelocitiesAndBoundary) {
  dfpbf::Scene scene;
  scene.particle_radius = 0.025;
  scene.boundary_spacing = 1.5;
  scene.container = box({0, 0, 0}, {1, 1, 1});
  scene.fluid_blocks.push_back({box({0, 0, 0}, {0.3, 0.3, 0.3}), dvec3(1, 0, 0)});
  scene.fluid_blocks.push_back({box({0.5, 0.5, 0}, {0.8, 0.7, 0.4}), dvec3(0, -2, 0.5)});
  const dfpbf::InitialState st = dfpbf::sample_scene(scene);
  const std::size_t n0 = 5u * 5 * 5, n1 = 5u * 3 * 7;
  ASSERT_EQ(st.fluid_positions.size(), n0 + n1);
  ASSERT_EQ(st.fluid_velocities.size(), n0 + n1);
  for (std::size_t i = 0; i < n0 + n1; ++i) {
    EXPECT_EQ(st.fluid_velocities[i], i < n0 ? dvec3(1, 0, 0) : dvec3(0, -2, 0.5));
  }
  EXPECT_EQ(st.fluid_positions[0], dfpbf::sample_fluid_block(scene.fluid_blocks[0].box, 0.05)[0]);
  EXPECT_EQ(st.boundary_positions.size(), dfpbf::box_surface_count(scene.container, 1.5 * 0.025));
  EXPECT_EQ(st.boundary_positions.size(), surface_formula(scene.container, 0.0375));
}

}  // namespace

// The 2 m block on the floor: at r = 1/94 it is 94 spacings and its first layer sits one spacing
// above the floor; at r = 0.010638 (1/94 cut to six digits) it is 94.003 spacings, the sampler
// fits one more layer, and the first sits half a spacing up (that run blew up on the GPU).
TEST(SamplingFluid, WarnsWhereABlockStartsCloseToAWall) {
  using namespace dfpbf;
  Scene s;
  s.container = Box{{0, 0, 0}, {6, 3, 4}};
  s.fluid_blocks = {FluidBlock{Box{{0.5, 1.0, 0.0}, {5.5, 2.0, 2.0}}, glm::dvec3(0.0)}};
  s.particle_radius = 0.010638298;  // just above 1/94
  EXPECT_TRUE(wall_gap_warnings(s).empty());
  s.particle_radius = 0.010638;
  const std::vector<std::string> w = wall_gap_warnings(s);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("fluid block 0"), std::string::npos) << w[0];
  EXPECT_NE(w[0].find("min z wall"), std::string::npos) << w[0];
  EXPECT_NE(w[0].find("0.50 lattice spacings"), std::string::npos) << w[0];
  // A block away from every wall is never warned about, whatever its extent.
  s.fluid_blocks[0].box = Box{{0.5, 1.0, 0.3}, {5.5, 2.0, 2.3}};
  EXPECT_TRUE(wall_gap_warnings(s).empty());
  // Every shipped scene starts well.
  for (const char* name : {"default", "dam_break_19k", "dam_break_35k", "dam_break_58k", "dam_break_73k",
                           "dam_break_67k", "resting_column", "wind_block_none", "wind_block_x10",
                           "wind_block_x15_z8", "wind_block_x18_z05"}) {
    const Scene shipped = load_scene(std::string(DFPBF_SOURCE_DIR) + "/scenes/" + name + ".json");
    EXPECT_TRUE(wall_gap_warnings(shipped).empty()) << name << ": " << wall_gap_warnings(shipped).front();
  }
}
