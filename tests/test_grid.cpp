// The counting-sort grid's neighbour sets equal brute force exactly: random points (negative
// coordinates included), points on cell faces, rows longer than the CPU count's scratch, more
// particles than one of its blocks, and both fluid-fluid and fluid-boundary sets; and the rows of
// the GPU lanes' path (numbered hits, the scratch rows copied) are the CPU backend's.
#include "cuda/phases/grid_phases.cuh"
#include "engine/counting_sort_grid_cpu.h"
#include "engine_test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>
#include <string>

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

// SingleLane under another name: the grid phases then take the path the GPU's lanes take (hits
// numbered by for_each_point_near_numbered, the scratch rows copied lane by lane), not the CPU's
// branch-free store.
struct NumberedLane : SingleLane {};

// The rows the count and fill phases build on the lanes' path, with no scratch and with scratch
// rows short enough that some rows fit and others are walked again.
struct LanePathRows {
  std::vector<uint32_t> fo, fi, bo, bi;
};

LanePathRows rows_on_the_lanes_path(const GridView& fluid, const GridView& boundary, uint32_t n, float h2,
                                    uint32_t fluid_capacity, uint32_t boundary_capacity) {
  LanePathRows r;
  r.fo.assign(n + 1, 0);
  r.bo.assign(n + 1, 0);
  std::vector<uint32_t> fs((std::size_t{n} + 1) * fluid_capacity), bs((std::size_t{n} + 1) * boundary_capacity);
  const RowScratch scratch =
      fluid_capacity ? RowScratch{fs.data(), bs.data(), fluid_capacity, boundary_capacity} : RowScratch{};
  const CountNeighboursPhase count{fluid, boundary, n, h2, r.fo.data(), r.bo.data(), scratch};
  for (uint32_t k = 0; k <= n; ++k) count(k, NumberedLane{}, true);
  uint32_t tf = 0, tb = 0;
  for (uint32_t k = 0; k <= n; ++k) {
    const uint32_t f = r.fo[k], b = r.bo[k];
    r.fo[k] = tf, r.bo[k] = tb;
    tf += f, tb += b;
  }
  r.fi.assign(tf, 0xffffffffu);
  r.bi.assign(tb, 0xffffffffu);
  const FillNeighboursPhase fill{fluid, boundary, h2, r.fo.data(), r.fi.data(), r.bo.data(), r.bi.data(), scratch};
  for (uint32_t k = 0; k < n; ++k) fill(k, NumberedLane{}, true);
  return r;
}

// DFPBF_CUDA_ROW_SCRATCH's path, checked where there is no GPU: the rows built on the lanes' path,
// from the count's scratch or walked again, are the CPU backend's rows entry for entry.
TEST(EngineGrid, RowsCopiedFromTheLanesScratchAreTheCpuBackendsRows) {
  const float h = 0.1f;
  const Vec3 lo{0, 0, 0}, hi{0.5f, 0.4f, 0.4f};
  std::mt19937 rng(31);
  // About 50 fluid and 25 boundary neighbours inside, fewer near the faces.
  const std::vector<Vec3> fluid = random_points(1000, lo, hi, rng);
  const std::vector<Vec3> boundary = random_points(500, lo, hi, rng);
  const EngineConfig c = grid_config(lo, hi, h);
  CpuBackend b(c, fluid, std::vector<Vec3>(fluid.size(), Vec3{0, 0, 0}), boundary);
  b.predicted_positions() = fluid;
  ASSERT_FALSE(b.build_neighbourhoods().found);
  // The backend's positions are in cell order now, so sorting them again keeps that order and
  // gives the cell starts the phases walk.
  const std::vector<Vec3> xs = b.predicted_positions();
  const std::vector<Vec3> bs = b.boundary_positions();
  CountingSortGridCpu fluid_grid, boundary_grid;
  ASSERT_EQ(fluid_grid.sort(c.grid, xs), -1);
  ASSERT_EQ(boundary_grid.sort(c.grid, bs), -1);
  for (uint32_t k = 0; k < xs.size(); ++k) ASSERT_EQ(fluid_grid.permutation()[k], k);
  for (uint32_t k = 0; k < bs.size(); ++k) ASSERT_EQ(boundary_grid.permutation()[k], k);
  const GridView fv{c.grid, xs.data(), fluid_grid.cell_start().data()};
  const GridView bv{c.grid, bs.data(), boundary_grid.cell_start().data()};
  const uint32_t n = static_cast<uint32_t>(xs.size());
  // Capacities below and above the median row, so both the copy and the second walk are taken.
  std::vector<uint32_t> lengths(n);
  for (uint32_t i = 0; i < n; ++i) lengths[i] = b.fluid_neighbour_offsets()[i + 1] - b.fluid_neighbour_offsets()[i];
  std::nth_element(lengths.begin(), lengths.begin() + n / 2, lengths.end());
  const uint32_t median = lengths[n / 2];
  ASSERT_GT(median, 4u);
  for (const uint32_t capacity : {0u, median, kRowScratchFluid}) {
    SCOPED_TRACE("scratch capacity " + std::to_string(capacity));
    const uint32_t bcap = capacity ? capacity / 2 : 0;
    const LanePathRows r = rows_on_the_lanes_path(fv, bv, n, c.kernel.h2, capacity, bcap);
    EXPECT_EQ(r.fo, b.fluid_neighbour_offsets());
    EXPECT_EQ(r.fi, b.fluid_neighbour_indices());
    EXPECT_EQ(r.bo, b.boundary_neighbour_offsets());
    EXPECT_EQ(r.bi, b.boundary_neighbour_indices());
  }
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
