// The coarse correction of the density solve (solver.coarse_correction, coarse_pressure.cuh,
// docs/physics.md "The coarse correction"): its pressure problem on a column of cells has the
// hydrostatic answer, the cells' sums do not jump when a particle crosses a cell face, a tall
// column needs far fewer density iterations and still follows a run to a hundred times smaller
// eta, the engine matches the independent reference on scenes nobody
// tuned for, the loader refuses it where it does not apply, and the CUDA backend agrees with the
// CPU backend (skipped without a GPU).
#include "cuda_test_support.h"
#include "engine_test_support.h"
#include "mechanical_energy.h"
#include "random_scene.h"
#include "reference/reference_solver.h"
#include "scene_test_support.h"
#include "whole_run_support.h"

#include "cuda/phases/coarse_phases.cuh"
#include "engine/parallel_for.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

using namespace dfpbf;

namespace {

// A column four times as tall as it is wide, collapsing into the other half of its box: about
// 3k particles, 40 layers (the Chebyshev tests' column).
Scene tall_column(bool coarse) {
  Scene s = test::box_scene({1.0, 0.5, 2.4}, {0.0, 0.0, 0.0}, {0.5, 0.5, 2.0}, 0.025, "rdfpbf");
  s.solver.viscosity = 1e-3;
  s.solver.coarse_correction = coarse;
  return s;
}

}  // namespace

// One column of cells standing on a wall cell: fluid from z = 0.1 to 0.7 (cells 1-6, 8 particles
// a cell, evenly spaced on the column's axis) under air, the particles between z = 0.1 and 0.2
// compressed by 1/8. By their trilinear shares cell 1 holds 3/4 of that source and cell 2 1/8
// (the wall's 1/8 is the wall's); the cells at the ends are 7/8 full, the air cell above 1/8, so
// the surface lies sqrt(2/8) = 1/2 a cell above cell 6's centre. The flux through a face is the
// source below it: p_6 = F / 2 (F = 7/8), p_k = p_k+1 + F_k, and the move -grad p is F_1 / H next
// to the wall (the wall's value extrapolated) and F / H from cell 2's centre to the surface.
TEST(CoarseCorrection, PressureOfAColumnOfCellsIsHydrostatic) {
  GridGeometry g{};
  g.origin = Vec3{0.0f, 0.0f, 0.0f};
  g.cell_size = 0.1f;
  g.inv_cell_size = 10.0f;
  g.nx = g.ny = 1;
  g.nz = 10;
  const uint32_t cells = g.cell_count();
  const int per_cell = 8;
  std::vector<uint32_t> fluid_start(cells + 1, 0), boundary_start(cells + 1, 0);
  for (uint32_t c = 0; c < cells; ++c) fluid_start[c + 1] = fluid_start[c] + (c >= 1 && c <= 6 ? per_cell : 0);
  for (uint32_t c = 0; c < cells; ++c) boundary_start[c + 1] = boundary_start[c] + (c == 0 ? 4 : 0);
  std::vector<Vec3> x(fluid_start[cells]);
  for (uint32_t i = 0; i < x.size(); ++i)
    x[i] = Vec3{0.05f, 0.05f, 0.1f + (static_cast<float>(i) + 0.5f) * 0.1f / per_cell};
  const std::vector<uint32_t> body(4, 1);  // a body's particles in the lowest cell
  std::vector<float> fill(cells);
  CoarseGrid grid{g, fluid_start.data(), boundary_start.data(), body.data(), Vec3{-1.0f, -1.0f, -1.0f},
                  Vec3{1.0f, 1.0f, 2.0f}, static_cast<float>(per_cell)};
  grid.x = x.data();
  grid.fill = fill.data();
  std::vector<float> density(fluid_start[cells], 1.0f);
  for (uint32_t i = fluid_start[1]; i < fluid_start[2]; ++i) density[i] = 1.0f + 1.0f / per_cell;
  std::vector<uint8_t> type(cells);
  std::vector<float> source(cells), diagonal(cells), pressure(cells, 0.0f), ghost(cells);
  parallel_for(cells,
               CoarseSourcePhase{grid, density.data(), fill.data(), type.data(), source.data(), pressure.data()});
  EXPECT_EQ(type[0], kSolidCell);
  EXPECT_EQ(type[1], kFluidCell);
  EXPECT_EQ(type[6], kFluidCell);
  EXPECT_EQ(type[7], kAirCell);
  EXPECT_NEAR(fill[3], 1.0f, 1e-5f);
  EXPECT_NEAR(fill[6], 0.875f, 1e-5f);
  EXPECT_NEAR(fill[7], 0.125f, 1e-5f);
  EXPECT_NEAR(source[1], 0.75f, 1e-5f);
  EXPECT_NEAR(source[2], 0.125f, 1e-5f);
  EXPECT_NEAR(source[3], 0.0f, 1e-6f);
  parallel_for(cells, CoarseDiagonalPhase{grid, type.data(), diagonal.data()});
  std::vector<uint32_t> colour_cells[2];
  for (uint32_t c = 0; c < cells; ++c)
    if (type[c] == kFluidCell) colour_cells[coarse_colour(g, c, 1) ? 1 : 0].push_back(c);
  for (int sweep = 0; sweep < 400; ++sweep)
    for (const auto& list : colour_cells)
      parallel_for(static_cast<uint32_t>(list.size()), CoarseSweepPhase{grid, type.data(), source.data(),
                                                                        diagonal.data(), pressure.data(), 1.5f,
                                                                        list.data()});
  const float f1 = 0.75f, f = 0.875f;
  for (uint32_t k = 1; k <= 6; ++k) {
    const float expected = 0.5f * f + (6.0f - k) * f - (k == 1 ? f - f1 : 0.0f);
    EXPECT_NEAR(pressure[k], expected, 0.01f) << "cell " << k;
  }
  parallel_for(cells, CoarseGhostPhase{grid, type.data(), pressure.data(), ghost.data()});
  for (const float z : {0.11f, 0.14f, 0.2f, 0.3f, 0.5f, 0.64f, 0.69f}) {
    const Vec3 d = coarse_displacement(g, ghost.data(), Vec3{0.05f, 0.05f, z});
    EXPECT_NEAR(d.z, (z < 0.25f ? f1 : f) * 10.0f, 0.02f) << "at z = " << z;
    EXPECT_NEAR(d.x, 0.0f, 1e-4f);
  }
}

// The cause of the drift between engine and reference that the shares removed: with membership a
// particle crossing a cell face by a hair moved its whole count and source from one cell to the
// next. With shares the cells' fill and source move with the particle, continuously: a particle
// moved 2e-5 cells across a face (and sorted again) changes no cell's sums by more than that.
TEST(CoarseCorrection, CellSumsAreContinuousAcrossCellFaces) {
  GridGeometry g{};
  g.origin = Vec3{0.0f, 0.0f, 0.0f};
  g.cell_size = 0.1f;
  g.inv_cell_size = 10.0f;
  g.nx = g.ny = g.nz = 5;
  const uint32_t cells = g.cell_count();
  test::SceneDice rng(7);
  std::vector<Vec3> start(120);
  std::vector<float> density(start.size());
  for (std::size_t i = 0; i < start.size(); ++i) {
    start[i] = Vec3{static_cast<float>(rng.uniform(0.12, 0.38)), static_cast<float>(rng.uniform(0.12, 0.38)),
                    static_cast<float>(rng.uniform(0.12, 0.38))};
    density[i] = static_cast<float>(rng.uniform(0.99, 1.02));
  }
  const std::vector<uint32_t> boundary_start(cells + 1, 0);
  // Fill and source of every cell with the particles sorted into the cells they lie in.
  const auto sums = [&](const std::vector<Vec3>& x) {
    std::vector<uint32_t> order(x.size()), fluid_start(cells + 1, 0);
    for (uint32_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(),
                     [&](uint32_t a, uint32_t b) { return g.key_of(x[a]) < g.key_of(x[b]); });
    std::vector<Vec3> sorted(x.size());
    std::vector<float> rho(x.size());
    for (uint32_t k = 0; k < order.size(); ++k) {
      sorted[k] = x[order[k]];
      rho[k] = density[order[k]];
      ++fluid_start[g.key_of(sorted[k]) + 1];
    }
    for (uint32_t c = 0; c < cells; ++c) fluid_start[c + 1] += fluid_start[c];
    std::vector<float> fill(cells), source(cells), pressure(cells, 0.0f);
    std::vector<uint8_t> type(cells);
    CoarseGrid grid{g, fluid_start.data(), boundary_start.data(), nullptr, Vec3{-1.0f, -1.0f, -1.0f},
                    Vec3{2.0f, 2.0f, 2.0f}, 8.0f};
    grid.x = sorted.data();
    grid.fill = fill.data();
    parallel_for(cells,
                 CoarseSourcePhase{grid, rho.data(), fill.data(), type.data(), source.data(), pressure.data()});
    return std::make_pair(fill, source);
  };
  for (const int axis : {0, 1, 2}) {
    std::vector<Vec3> before = start, after = start;
    float* b = &before[0].x + axis;
    float* a = &after[0].x + axis;
    *b = 0.2f - 1e-6f;  // particle 0 just below the face between cells 1 and 2 on this axis
    *a = 0.2f + 1e-6f;  // and just above it
    ASSERT_NE(g.key_of(before[0]), g.key_of(after[0]));
    const auto [fill_b, source_b] = sums(before);
    const auto [fill_a, source_a] = sums(after);
    double fill_jump = 0.0, source_jump = 0.0, fill_total = 0.0;
    for (uint32_t c = 0; c < cells; ++c) {
      fill_jump = std::max(fill_jump, static_cast<double>(std::fabs(fill_a[c] - fill_b[c])));
      source_jump = std::max(source_jump, static_cast<double>(std::fabs(source_a[c] - source_b[c])));
      fill_total += fill_b[c];
    }
    EXPECT_GT(fill_total, 10.0) << "the particles fill cells";
    // A particle's whole count in a cell is 1 / 8 of the fill; its share moves by ~2e-5 of that.
    EXPECT_LT(fill_jump, 1e-5) << "axis " << axis;
    EXPECT_LT(source_jump, 1e-5) << "axis " << axis;
  }
}

// The column's density iterations with the coarse correction (steps 41-80) against the paper's
// solver, and both against the paper's solver at eta / 100 after 40 steps. This column is five
// cells wide, where the correction does least (the 73.4k tall column, 50 cells long, takes 5.5
// iterations against 10.6). Measured at commit time (cf17008): 41.6 plain, 28.1 with the
// correction; position gaps to the tight run 1.2 and 4.7 mm rms (0.05 and 0.19 r); kinetic energy
// 0.12 % under and 0.22 % over the tight run's.
TEST(CoarseCorrection, TallColumnNeedsFewerIterationsAndFollowsATightSolve) {
  Scene tight = tall_column(false);
  tight.solver.density_error = 1e-6;
  tight.solver.max_density_iterations = 3000;
  const InitialState st = sample_scene(tight);
  Simulation plain(tall_column(false), test::make_cpu_backend(tall_column(false), st));
  Simulation coarse(tall_column(true), test::make_cpu_backend(tall_column(true), st));
  Simulation exact(tight, test::make_cpu_backend(tight, st));
  double plain_iterations = 0.0, coarse_iterations = 0.0, largest = 0.0;
  for (int k = 0; k < 80; ++k) {
    if (k == 40) {
      const auto rms_gap = [&](Simulation& s) {
        const auto x = test::positions_by_id(s.backend()), y = test::positions_by_id(exact.backend());
        double sum = 0.0;
        for (std::size_t i = 0; i < x.size(); ++i) sum += glm::dot(x[i] - y[i], x[i] - y[i]);
        return std::sqrt(sum / static_cast<double>(x.size()));
      };
      const double gap_plain = rms_gap(plain), gap_coarse = rms_gap(coarse);
      const double ke = test::kinetic_energy(exact.backend()), ke_coarse = test::kinetic_energy(coarse.backend());
      RecordProperty("gap_plain_m", std::to_string(gap_plain));
      RecordProperty("gap_coarse_m", std::to_string(gap_coarse));
      RecordProperty("kinetic_energy_ratio", std::to_string(ke_coarse / ke));
      EXPECT_LT(gap_coarse, 0.3 * tight.particle_radius) << "plain: " << gap_plain << " m";
      EXPECT_NEAR(ke_coarse / ke, 1.0, 0.01);
    }
    const StepReport a = plain.step(), b = coarse.step();
    EXPECT_FALSE(b.density_capped) << "step " << b.step;
    if (k < 40) {
      exact.step();
      continue;
    }
    plain_iterations += a.density_iterations / 40.0;
    coarse_iterations += b.density_iterations / 40.0;
    largest = std::max(largest, b.density_max);
  }
  RecordProperty("plain_iterations", std::to_string(plain_iterations));
  RecordProperty("coarse_iterations", std::to_string(coarse_iterations));
  EXPECT_LT(coarse_iterations, 0.75 * plain_iterations) << "plain " << plain_iterations << ", coarse "
                                                       << coarse_iterations;
  EXPECT_LT(largest, 1.01);
}

// The engine (float) against the reference (double, its own grid, sweeps, interpolation and fit)
// on random boxes, blocks and throws: within dfpbf compare's 0.05 r for 12 steps.
TEST(CoarseCorrection, MatchesTheReferenceOnRandomScenes) {
  const int ran =
      test::expect_random_scenes_follow_reference([](Scene& s) { s.solver.coarse_correction = true; }, 11, 16, 12);
  EXPECT_GE(ran, 3);
}

// The tall column against the reference for 20 steps, where the correction moves every particle
// of 40 layers each step.
TEST(CoarseCorrection, TallColumnMatchesTheReference) {
  Scene s = tall_column(true);
  s.particle_radius = 0.04;
  const InitialState st = sample_scene(s);
  Simulation sim(s, test::make_cpu_backend(s, st));
  reference::ReferenceSolver ref(s, st);
  for (int k = 0; k < 20; ++k) {
    sim.step();
    ref.step();
    ASSERT_LE(test::largest_gap(test::positions_by_id(sim.backend()), ref.positions()), 0.05 * s.particle_radius)
        << "step " << k + 1;
  }
}

// Where it does not apply, or a value is out of range, the loader says so, naming the file and
// the key.
TEST(CoarseCorrection, RefusedWithDfsphDynamicBodiesAndOutOfRangeValues) {
  nlohmann::json j = test::scene_file::base();
  j["solver"]["coarse_correction"] = true;
  j["solver"]["method"] = "dfsph";
  test::scene_file::expect_json_error(j, {"scenes/x.json", "solver.coarse_correction", "dfsph"});
  j["solver"]["method"] = "rdfpbf";
  j["bodies"] = nlohmann::json::array({{{"name", "crate"},
                                        {"mesh", test::shipped_mesh("box.obj")},
                                        {"position", {0.75, 0.75, 0.75}},
                                        {"scale", 0.2},
                                        {"dynamic", true},
                                        {"density", 500}}});
  test::scene_file::expect_json_error(j, {"scenes/x.json", "solver.coarse_correction", "crate", "dynamic"});
  j["bodies"][0]["dynamic"] = false;
  j["bodies"][0].erase("density");
  EXPECT_NO_THROW(test::scene_file::parse(j));
  j.erase("bodies");
  j["solver"]["coarse_omega"] = 2.0;
  test::scene_file::expect_json_error(j, {"scenes/x.json", "solver.coarse_omega", "(0, 2)"});
  j["solver"]["coarse_omega"] = 1.8;
  j["solver"]["coarse_sweeps"] = 0;
  test::scene_file::expect_json_error(j, {"scenes/x.json", "solver.coarse_sweeps"});
}

// The same moves on both backends (fixed iteration counts: a stop decision at float rounding would
// otherwise change the runs), and the move itself: within 0.05 r for 12 steps of the column.
TEST(CudaCoarse, MatchesTheCpuBackend) {
  REQUIRE_GPU();
  Scene s = tall_column(true);
  s.solver.min_density_iterations = s.solver.max_density_iterations = 6;
  const InitialState st = sample_scene(s);
  Simulation gpu(s, test::make_gpu(s, st));
  Simulation cpu(s, test::make_cpu_backend(s, st));
  test::expect_runs_agree(gpu, cpu, 12, 0.05 * s.particle_radius);
}
