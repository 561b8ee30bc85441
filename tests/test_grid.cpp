// The counting-sort grid's neighbour sets equal brute force exactly: random points (negative
// coordinates included), points on cell faces, rows longer than the CPU count's scratch, more
// particles than one of its blocks, and both fluid-fluid and fluid-boundary sets.
#include "engine_test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

using namespace dfpbf;

namespace {

EngineConfig grid_config(Vec3 lo, Vec3 hi, float h) {
  EngineConfig c{};
  c.kernel = make_sph_kernel(KernelType::cubic, h);
  c.particle_radius = h / 4;
  c.fluid_volume = 1.0f;
  c.boundary_volume_scale = 1.0f;
  c.container_min = lo;
  c.container_max = hi;
  c.domain_margin = h;
  c.grid = make_solver_grid(lo, hi, h);
  return c;
}

using PairSet = std::set<std::pair<uint32_t, uint32_t>>;

// n points uniform in the box [lo, hi].
std::vector<Vec3> random_points(std::size_t n, Vec3 lo, Vec3 hi, std::mt19937& rng) {
  std::uniform_real_distribution<float> ux(lo.x, hi.x), uy(lo.y, hi.y), uz(lo.z, hi.z);
  std::vector<Vec3> out(n);
  for (auto& p : out) p = Vec3{ux(rng), uy(rng), uz(rng)};
  return out;
}

void expect_neighbours_equal_brute_force(const std::vector<Vec3>& fluid, const std::vector<Vec3>& boundary,
                                         Vec3 lo, Vec3 hi, float h) {
  CpuBackend b(grid_config(lo, hi, h), fluid, std::vector<Vec3>(fluid.size(), Vec3{0, 0, 0}), boundary);
  b.predicted_positions() = fluid;
  const ParticleFault f = b.build_neighbourhoods();
  ASSERT_FALSE(f.found);
  const float h2 = h * h;
  // Brute force over the original order, with the same float distance test.
  PairSet want_fluid, want_boundary;
  for (uint32_t i = 0; i < fluid.size(); ++i) {
    for (uint32_t j = 0; j < fluid.size(); ++j)
      if (i != j && length_squared(fluid[i] - fluid[j]) < h2) want_fluid.insert({i, j});
    for (uint32_t k = 0; k < boundary.size(); ++k)
      if (length_squared(fluid[i] - boundary[k]) < h2) want_boundary.insert({i, k});
  }
  // The engine's sets, mapped back through the ids (fluid) and through positions (boundary,
  // which is sorted once and carries no id: match by exact coordinates).
  const auto& ids = b.ids();
  const auto& fo = b.fluid_neighbour_offsets();
  const auto& fi = b.fluid_neighbour_indices();
  const auto& bo = b.boundary_neighbour_offsets();
  const auto& bi = b.boundary_neighbour_indices();
  std::vector<uint32_t> boundary_original(b.boundary_positions().size());
  for (uint32_t s = 0; s < boundary_original.size(); ++s) {
    const Vec3 p = b.boundary_positions()[s];
    const auto it = std::find_if(boundary.begin(), boundary.end(),
                                 [&](const Vec3& q) { return q.x == p.x && q.y == p.y && q.z == p.z; });
    ASSERT_NE(it, boundary.end());
    boundary_original[s] = static_cast<uint32_t>(it - boundary.begin());
  }
  PairSet got_fluid, got_boundary;
  // The walk visits the 9 rows of cells in key order, which is the sorted order, so every row
  // comes out in increasing index: the order the GPU's lanes number their hits in as well.
  for (uint32_t s = 0; s < fluid.size(); ++s) {
    for (uint32_t k = fo[s] + 1; k < fo[s + 1]; ++k) ASSERT_LT(fi[k - 1], fi[k]) << "fluid row " << s;
    for (uint32_t k = bo[s] + 1; k < bo[s + 1]; ++k) ASSERT_LT(bi[k - 1], bi[k]) << "boundary row " << s;
  }
  for (uint32_t s = 0; s < fluid.size(); ++s) {
    for (uint32_t k = fo[s]; k < fo[s + 1]; ++k) {
      const bool fresh = got_fluid.insert({ids[s], ids[fi[k]]}).second;
      EXPECT_TRUE(fresh) << "duplicate neighbour";
    }
    for (uint32_t k = bo[s]; k < bo[s + 1]; ++k) got_boundary.insert({ids[s], boundary_original[bi[k]]});
  }
  EXPECT_EQ(got_fluid, want_fluid);
  EXPECT_EQ(got_boundary, want_boundary);
  EXPECT_GT(want_fluid.size(), fluid.size()) << "the test should have many neighbours";
}

TEST(EngineGrid, RandomPointsWithNegativeCoordinatesMatchBruteForce) {
  const float h = 0.1f;
  const Vec3 lo{-0.73f, -0.41f, -0.22f}, hi{0.37f, 0.29f, 0.18f};
  std::mt19937 rng(12345);
  for (int round = 0; round < 3; ++round) {
    const std::vector<Vec3> fluid = random_points(1500, lo, hi, rng);
    const std::vector<Vec3> boundary = random_points(600, lo, hi, rng);
    expect_neighbours_equal_brute_force(fluid, boundary, lo, hi, h);
  }
}

// The CPU's count keeps 48 fluid and 64 boundary hits a particle for the fill to copy; longer
// rows are walked again. Here every row is longer.
TEST(EngineGrid, RowsLongerThanTheCountsScratchMatchBruteForce) {
  const float h = 0.1f;
  const Vec3 lo{0, 0, 0}, hi{0.4f, 0.4f, 0.4f};
  std::mt19937 rng(99);
  const Vec3 c0{0.17f, 0.17f, 0.17f}, c1{0.23f, 0.23f, 0.23f};  // a cluster well inside h of itself
  const std::vector<Vec3> fluid = random_points(300, c0, c1, rng);
  const std::vector<Vec3> boundary = random_points(200, c0, c1, rng);
  expect_neighbours_equal_brute_force(fluid, boundary, lo, hi, h);
}

// The CPU builds the rows in blocks of 16,384 particles; the offsets run on across blocks.
TEST(EngineGrid, MoreParticlesThanOneRowBlockMatchBruteForce) {
  const float h = 0.05f;
  const Vec3 lo{0, 0, 0}, hi{1.0f, 0.6f, 0.5f};
  std::mt19937 rng(2024);
  const std::vector<Vec3> fluid = random_points(20000, lo, hi, rng);
  const std::vector<Vec3> boundary = random_points(3000, lo, hi, rng);
  expect_neighbours_equal_brute_force(fluid, boundary, lo, hi, h);
}

TEST(EngineGrid, PointsOnCellFacesMatchBruteForce) {
  const float h = 0.1f;
  const Vec3 lo{-0.5f, -0.5f, -0.5f}, hi{0.5f, 0.5f, 0.5f};
  const GridGeometry g = make_solver_grid(lo, hi, h);  // the backends' own grid
  std::vector<Vec3> fluid, boundary;
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-0.45f, 0.45f);
  // Points whose coordinates are exact cell faces (on one, two or three axes), and points at
  // multiples of h from the centre: distances of exactly h must be left out (|x| < h).
  for (int i = -4; i <= 4; ++i)
    for (int j = -4; j <= 4; j += 2) {
      const float fx = g.origin.x + static_cast<float>(i + 7) * g.cell_size;
      const float fy = g.origin.y + static_cast<float>(j + 7) * g.cell_size;
      fluid.push_back(Vec3{fx, fy, u(rng)});
      fluid.push_back(Vec3{fx, u(rng), u(rng)});
      fluid.push_back(Vec3{0.1f * i, 0.1f * j, 0.0f});
      boundary.push_back(Vec3{u(rng), fy, fx});
    }
  for (int i = 0; i < 400; ++i) fluid.push_back(Vec3{u(rng), u(rng), u(rng)});
  expect_neighbours_equal_brute_force(fluid, boundary, lo, hi, h);
}

TEST(EngineGrid, ParticleOutsideTheGridIsReportedWithItsId) {
  const float h = 0.1f;
  std::vector<Vec3> fluid{{0.1f, 0.1f, 0.1f}, {0.2f, 0.2f, 0.2f}, {5.0f, 0.1f, 0.1f}};
  CpuBackend b(grid_config(Vec3{0, 0, 0}, Vec3{1, 1, 1}, h), fluid, {}, {});
  b.predicted_positions() = fluid;
  const ParticleFault f = b.build_neighbourhoods();
  EXPECT_TRUE(f.found);
  EXPECT_EQ(f.id, 2u);
  EXPECT_FLOAT_EQ(f.position.x, 5.0f);
}

}  // namespace
