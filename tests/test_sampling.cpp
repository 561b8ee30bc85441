// Fluid lattices and box surfaces (host/scene/sampling.h): the paper's counts and geometry from the
// shipped scenes, one lattice a spacing from every wall for blocks of any size and place
// (overlapping ones too), and a box surface covered once and without holes.
#include "scene/sampling.h"
#include "scene/scene_loader.h"
#include "random_scene.h"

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

// The sorted distinct values of one coordinate.
std::vector<double> distinct(const std::vector<dvec3>& pts, int axis) {
  std::set<double> v;
  for (const dvec3& p : pts) v.insert(p[axis]);
  return {v.begin(), v.end()};
}

dfpbf::Scene scene_with(Box container, std::vector<Box> blocks, double r) {
  dfpbf::Scene s;
  s.particle_radius = r;
  s.container = container;
  for (const Box& b : blocks) s.fluid_blocks.push_back({b, dvec3(0.0)});
  return s;
}

std::vector<dvec3> fluid_of(const dfpbf::Scene& s) { return dfpbf::sample_scene(s).fluid_positions; }

// The paper's scenes as shipped: the particle counts the paper gives (to its 0.1k), and the water
// the right way up: the paper writes sizes with y up, so the block's paper y size is our height
// (the lattice's top layer sits within a spacing of it) and its paper z size our depth.
TEST(SamplingFluid, ShippedPaperScenesHaveThePapersCountsAndGeometry) {
  struct Case {
    const char* file;
    double thousands;  // the paper's count
    double height;     // the paper's y size of the block: the water's height
    double depth;      // the paper's z size: our y extent
  };
  for (const Case& c : {Case{"dam_break_19k", 19.3, 0.3, 2.0}, Case{"dam_break_35k", 34.8, 0.5, 2.0},
                        Case{"dam_break_58k", 58.0, 0.8, 2.0}, Case{"dam_break_73k", 73.4, 1.0, 2.0},
                        Case{"dam_break_67k", 67.1, 1.5, 2.0}}) {
    const dfpbf::Scene scene = dfpbf::load_scene(std::string(DFPBF_SOURCE_DIR) + "/scenes/" + c.file + ".json");
    const std::vector<dvec3> pts = fluid_of(scene);
    // within one unit of the paper's last digit (34,749 is its 34.8k, 57,915 its 58.0k)
    EXPECT_NEAR(pts.size() / 1000.0, c.thousands, 0.1 + 1e-9) << c.file << ": " << pts.size();
    const double s = scene.lattice_spacing();
    const std::vector<double> z = distinct(pts, 2), y = distinct(pts, 1);
    EXPECT_NEAR(z.front(), scene.container.min.z + s, 1e-9) << c.file;  // first layer one spacing up
    EXPECT_GT(z.back() + s, c.height - 1e-9) << c.file;
    EXPECT_LT(z.back() + 0.5 * s, c.height + 1e-9) << c.file;
    EXPECT_NEAR(y.back() - y.front() + 2.0 * s, c.depth, s + 1e-9) << c.file;
  }
  // Figure 9: 57.9k in the paper; a 5 x 1 x 2 block holds 73.4k at r = 0.025, so the wind scenes
  // take r = 1/37 (docs/scenes.md): 3 % more. The pool is 1 m deep and the wind horizontal.
  for (const char* name : {"wind_block_none", "wind_block_x18_z05", "wind_block_x15_z8", "wind_block_x10"}) {
    const dfpbf::Scene wind = dfpbf::load_scene(std::string(DFPBF_SOURCE_DIR) + "/scenes/" + name + ".json");
    const std::vector<dvec3> pts = fluid_of(wind);
    EXPECT_NEAR(pts.size() / 57900.0, 1.0, 0.035) << name << ": " << pts.size();
    EXPECT_LT(distinct(pts, 2).back(), 1.0) << name;
    EXPECT_EQ(wind.wind.velocity.z, 0.0) << name;
  }
}

// A block meant as a whole number of spacings, on the floor of a box whose walls are whole spacings
// away: the lattice keeps exactly one spacing at every face (the paper's 99 x 39 x 9).
TEST(SamplingFluid, WholeSpacingsLeaveOneSpacingAtEachFace) {
  const std::vector<dvec3> pts = fluid_of(scene_with(box({0, 0, 0}, {6, 4, 3}), {box({0.5, 1, 0}, {5.5, 3, 0.5})}, 0.025));
  EXPECT_EQ(pts.size(), 99u * 39 * 9);
  const std::vector<double> x = distinct(pts, 0), z = distinct(pts, 2);
  EXPECT_NEAR(x.front(), 0.55, 1e-12);
  EXPECT_NEAR(x.back(), 5.45, 1e-12);
  EXPECT_NEAR(z.front(), 0.05, 1e-12);
  EXPECT_NEAR(z.back(), 0.45, 1e-12);
  ASSERT_GE(pts.size(), 2u);  // x fastest, then y, then z
  EXPECT_NEAR(pts[1].x - pts[0].x, 0.05, 1e-12);
  EXPECT_EQ(pts[1].y, pts[0].y);
  EXPECT_EQ(pts[1].z, pts[0].z);
}

// The block: the box's minimum corner to (-1.1, 0.33, 0.77) at r = 0.03, no extent a whole
// number of spacings. Its first layers sit exactly one spacing from the three walls it touches.
TEST(SamplingFluid, OffLatticeBlockInACornerStartsOneSpacingFromItsWalls) {
  const dfpbf::Scene s = scene_with(box({-2, -1, -0.5}, {1, 1, 1.5}), {box({-2, -1, -0.5}, {-1.1, 0.33, 0.77})}, 0.03);
  const std::vector<dvec3> pts = fluid_of(s);
  ASSERT_FALSE(pts.empty());
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(distinct(pts, a).front(), s.container.min[a] + 0.06, 1e-12) << a;
  for (const dvec3& p : pts)  // every cell s^3 around a particle lies inside the block
    for (int a = 0; a < 3; ++a) EXPECT_LE(p[a] + 0.03, s.fluid_blocks[0].box.max[a] + 1e-9);
}

// Against the max wall only, the lattice starts from that wall.
TEST(SamplingFluid, BlockAgainstTheMaxWallStartsOneSpacingFromIt) {
  const dfpbf::Scene s = scene_with(box({0, 0, 0}, {1.013, 0.5, 0.5}), {box({0.6, 0, 0}, {1.013, 0.5, 0.3})}, 0.02);
  const std::vector<double> x = distinct(fluid_of(s), 0);
  EXPECT_NEAR(x.back(), 1.013 - 0.04, 1e-12);
}

// Overlapping blocks, blocks meeting along a face, a block inside another: the union is sampled
// once, without a seam, exactly as one block of the union's shape; a particle takes the velocity
// of the first block holding its centre.
TEST(SamplingFluid, OverlappingAndTouchingBlocksAreOneBodyOfWater) {
  const Box container = box({-0.3, -0.2, 0}, {1.7, 0.9, 1.1});
  const std::vector<dvec3> whole = fluid_of(scene_with(container, {box({-0.3, -0.2, 0}, {1.2, 0.6, 0.7})}, 0.025));
  std::set<std::tuple<double, double, double>> expected;
  for (const dvec3& p : whole) expected.insert({p.x, p.y, p.z});
  for (const std::vector<Box>& parts :
       {std::vector<Box>{box({-0.3, -0.2, 0}, {0.8, 0.6, 0.7}), box({0.5, -0.2, 0}, {1.2, 0.6, 0.7})},     // overlap
        std::vector<Box>{box({-0.3, -0.2, 0}, {0.45, 0.6, 0.7}), box({0.45, -0.2, 0}, {1.2, 0.6, 0.7})},   // touch
        std::vector<Box>{box({-0.3, -0.2, 0}, {1.2, 0.6, 0.7}), box({0.1, 0.0, 0.2}, {0.5, 0.3, 0.5})}}) {  // inside
    dfpbf::Scene s = scene_with(container, parts, 0.025);
    s.fluid_blocks[1].velocity = dvec3(0, 0, 3);
    const dfpbf::InitialState st = dfpbf::sample_scene(s);
    std::set<std::tuple<double, double, double>> got;
    for (const dvec3& p : st.fluid_positions) got.insert({p.x, p.y, p.z});
    EXPECT_EQ(got.size(), st.fluid_positions.size()) << "a point taken twice";
    EXPECT_EQ(got, expected);
    ASSERT_EQ(st.blocks.size(), 2u);
    EXPECT_EQ(st.blocks[0].particles + st.blocks[1].particles, st.fluid_positions.size());
    for (std::size_t i = 0; i < st.fluid_positions.size(); ++i) {
      const dvec3& p = st.fluid_positions[i];
      const Box& b0 = parts[0];
      const bool first = p.x <= b0.max.x + 1e-9 && p.y <= b0.max.y + 1e-9 && p.z <= b0.max.z + 1e-9;
      EXPECT_EQ(st.fluid_velocities[i], first ? dvec3(0.0) : dvec3(0, 0, 3)) << i;
    }
  }
}

// Random blocks (tests/random_scene.h): one lattice of spacing s, every particle one spacing or
// more from every wall, its cell's corners in some block, no two particles in one place, and the
// report's counts and volumes.
TEST(SamplingFluid, RandomBlocksKeepTheirSpacingWallsAndShape) {
  int sampled = 0;
  for (unsigned seed = 1; seed <= 300; ++seed) {
    const dfpbf::Scene scene = dfpbf::test::random_scene(seed);
    const double s = scene.lattice_spacing();
    dfpbf::InitialState st;
    try {
      st = dfpbf::sample_scene(scene);
    } catch (const dfpbf::SceneError&) {
      continue;  // no block holds a particle: refused (NoParticleAtAllIsRefusedNamingTheBlocks)
    }
    ++sampled;
    const std::vector<dvec3>& pts = st.fluid_positions;
    std::size_t reported = 0;
    for (const dfpbf::BlockSample& b : st.blocks) {
      reported += b.particles;
      EXPECT_NEAR(b.particle_volume, b.particles * s * s * s, 1e-12);
    }
    EXPECT_EQ(reported, pts.size()) << "seed " << seed;
    std::set<std::tuple<long, long, long>> cells;
    for (const dvec3& p : pts) {
      long key[3];
      for (int a = 0; a < 3; ++a) {
        EXPECT_GE(p[a] - scene.container.min[a], s * (1 - 1e-7)) << "seed " << seed;
        EXPECT_GE(scene.container.max[a] - p[a], s * (1 - 1e-7)) << "seed " << seed;
        const double k = (p[a] - pts[0][a]) / s;
        EXPECT_NEAR(k, std::round(k), 1e-6) << "seed " << seed << ": off the lattice";
        key[a] = std::lround(k);
      }
      EXPECT_TRUE(cells.insert({key[0], key[1], key[2]}).second) << "seed " << seed << ": two particles in one place";
      for (int c = 0; c < 8; ++c) {
        const dvec3 q = p + 0.5 * s * dvec3(c & 1 ? 1 : -1, c & 2 ? 1 : -1, c & 4 ? 1 : -1);
        bool inside = false;
        for (const dfpbf::FluidBlock& b : scene.fluid_blocks)
          inside = inside || (q.x >= b.box.min.x - 1e-9 && q.y >= b.box.min.y - 1e-9 && q.z >= b.box.min.z - 1e-9 &&
                              q.x <= b.box.max.x + 1e-9 && q.y <= b.box.max.y + 1e-9 && q.z <= b.box.max.z + 1e-9);
        EXPECT_TRUE(inside) << "seed " << seed << ": a particle's cell leaves the blocks";
      }
    }
  }
  EXPECT_GT(sampled, 250);
}

TEST(SamplingFluid, NoParticleAtAllIsRefusedNamingTheBlocks) {
  const dfpbf::Scene s = scene_with(box({0, 0, 0}, {1, 1, 1}), {box({0.2, 0.2, 0.2}, {0.23, 0.8, 0.8})}, 0.02);
  try {
    dfpbf::sample_scene(s);
    FAIL() << "expected a SceneError";
  } catch (const dfpbf::SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("fluid_blocks"), std::string::npos) << e.what();
  }
}

TEST(SamplingFluid, LogNamesEachBlocksParticlesAndVolume) {
  const dfpbf::Scene s =
      scene_with(box({0, 0, 0}, {6, 4, 3}), {box({0.5, 1, 0}, {5.5, 3, 0.5}), box({1, 1.5, 0.1}, {2, 2, 0.3})}, 0.025);
  const std::vector<std::string> lines = dfpbf::describe_fluid_sampling(dfpbf::sample_scene(s));
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_NE(lines[0].find("fluid block 0: 34,749 particles standing for 4.344 m^3 of its 5 m^3 (86.9 %)"),
            std::string::npos)
      << lines[0];
  EXPECT_NE(lines[1].find("fluid block 1: no particles"), std::string::npos) << lines[1];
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
  // One lattice a spacing from the floor and the x = 0, y = 0 walls: 0.05 .. 0.25 in the first
  // block; in the second, the cells inside it: x 0.55..0.75, y 0.55..0.65, z 0.05..0.35.
  const std::size_t n0 = 5u * 5 * 5, n1 = 5u * 3 * 7;
  ASSERT_EQ(st.fluid_positions.size(), n0 + n1);
  ASSERT_EQ(st.fluid_velocities.size(), n0 + n1);
  for (std::size_t i = 0; i < n0 + n1; ++i) {
    EXPECT_EQ(st.fluid_velocities[i], i < n0 ? dvec3(1, 0, 0) : dvec3(0, -2, 0.5));
  }
  EXPECT_NEAR(st.fluid_positions[0].x, 0.05, 1e-12);
  EXPECT_NEAR(st.fluid_positions[n0].x, 0.55, 1e-12);
  EXPECT_EQ(st.boundary_positions.size(), dfpbf::box_surface_count(scene.container, 1.5 * 0.025));
  EXPECT_EQ(st.boundary_positions.size(), surface_formula(scene.container, 0.0375));
}

}  // namespace
