// Chebyshev acceleration of the density solver (solver.acceleration = "chebyshev", chebyshev.cuh,
// docs/physics.md "Chebyshev acceleration"): a tall column needs far fewer density iterations at
// the same eta, the engine matches the independent reference on scenes nobody tuned for, the loader
// refuses it where it does not apply, and the CUDA backend agrees with the CPU backend (skipped
// without a GPU).
#include "cuda_test_support.h"
#include "engine_test_support.h"
#include "mechanical_energy.h"
#include "random_scene.h"
#include "reference/reference_solver.h"
#include "scene_test_support.h"
#include "whole_run_support.h"

#include "cuda/physics/chebyshev.cuh"

#include <gtest/gtest.h>

using namespace dfpbf;

namespace {

// A column four times as tall as it is wide, collapsing into the other half of its box: about
// 3k particles, 40 layers.
Scene tall_column(const std::string& acceleration) {
  Scene s = test::box_scene({1.0, 0.5, 2.4}, {0.0, 0.0, 0.0}, {0.5, 0.5, 2.0}, 0.025, "rdfpbf");
  s.solver.viscosity = 1e-3;
  s.solver.acceleration = acceleration;
  return s;
}

struct ColumnRun {
  double iterations = 0.0;  // a step, over steps 41-80
  double largest = 0.0;     // rho_max / rho0 over them
};

ColumnRun run_column(const std::string& acceleration) {
  const Scene s = tall_column(acceleration);
  Simulation sim = test::make_simulation(s);
  ColumnRun out;
  for (int k = 0; k < 80; ++k) {
    const StepReport r = sim.step();
    EXPECT_FALSE(r.density_capped) << acceleration << ", step " << r.step;
    EXPECT_LE(r.density_error, s.solver.density_error) << acceleration << ", step " << r.step;
    if (k < 40) continue;
    out.iterations += r.density_iterations / 40.0;
    out.largest = std::max(out.largest, r.density_max);
  }
  return out;
}

}  // namespace

// Measured at commit time: 41.6 plain, 12.2 accelerated (rho 0.95), the largest density 1.0019 and
// 1.0028 rho0.
TEST(Chebyshev, TallColumnNeedsFewerDensityIterations) {
  const ColumnRun plain = run_column("none");
  const ColumnRun fast = run_column("chebyshev");
  RecordProperty("plain_iterations", std::to_string(plain.iterations));
  RecordProperty("chebyshev_iterations", std::to_string(fast.iterations));
  EXPECT_LT(fast.iterations, 0.5 * plain.iterations) << "plain " << plain.iterations << ", chebyshev "
                                                      << fast.iterations;
  EXPECT_LT(fast.largest, 1.01);
}

// The engine (float) against the reference (double, its own weights and extrapolation) on random
// boxes, blocks and throws, accelerated: within dfpbf compare's 0.05 r for 12 steps.
TEST(Chebyshev, MatchesTheReferenceOnRandomScenes) {
  const int ran =
      test::expect_random_scenes_follow_reference([](Scene& s) { s.solver.acceleration = "chebyshev"; }, 11, 16, 12);
  EXPECT_GE(ran, 3);
}

// The schedule (chebyshev_advance): without the restart Wang's weights whatever happens; with it,
// an error above 1.5 times the smallest since the (re)start, or a correction the trust region
// shortened, starts the sequence again (delay plain iterations, then 2 / (2 - rho^2), then
// 4 / (4 - rho^2 w)); a smaller rise never does.
TEST(Chebyshev, ScheduleRestartsWhereTheErrorGrowsOrTheTrustRegionBites) {
  const float rho = 0.95f;
  const int delay = 2;
  // Iteration 3 rises 1.2x (no restart), 4 to 2x the best (restart), 8 shortens a correction.
  const double errors[] = {1.0, 0.5, 0.25, 0.3, 0.5, 0.2, 0.1, 0.05, 0.04, 0.03};
  const uint32_t bounded[] = {0, 0, 0, 0, 0, 0, 0, 0, 3, 3};
  const int since_restart[] = {0, 1, 2, 3, 0, 1, 2, 3, 0, 1};
  ChebyshevSchedule plain{}, restarted{};
  float wang = 1.0f, last = 1.0f;
  for (int k = 0; k < 10; ++k) {
    wang = chebyshev_weight(k, delay, rho, wang);
    EXPECT_EQ(chebyshev_advance(plain, errors[k], bounded[k], delay, rho, false), wang) << "iteration " << k;
    const int j = since_restart[k];
    const float expected = j < delay ? 1.0f : j == delay ? 2.0f / (2.0f - rho * rho) : 4.0f / (4.0f - rho * rho * last);
    last = chebyshev_advance(restarted, errors[k], bounded[k], delay, rho, true);
    EXPECT_FLOAT_EQ(last, expected) << "iteration " << k << ", " << j << " since the restart";
  }
  EXPECT_EQ(restarted.count, 2);
  EXPECT_DOUBLE_EQ(restarted.best, 0.03);
  EXPECT_EQ(plain.count, 10);
}

// The adaptive start (chebyshev_advance with hold_error > 0): where the delay is over, plain
// iterations go on while the error is above hold_error or fell to under half the last one, at
// most kChebyshevLongestHold of them; then Wang's weights from their start. Off, the same errors
// start the weights after the delay.
TEST(Chebyshev, AdaptiveStartHoldsTheWeightsWhileTheErrorIsFarOrFallsFast) {
  const float rho = 0.95f;
  const int delay = 2;
  const double hold = 1e-3;
  // Iterations 2-3 are above hold_error, 4 fell to 0.4x (held), 5 fell to 0.8x: the weights start.
  const double errors[] = {8e-3, 5e-3, 3e-3, 1.5e-3, 6e-4, 4.8e-4, 4e-4};
  const float first = 2.0f / (2.0f - rho * rho);
  const float expected[] = {1.0f, 1.0f, 1.0f, 1.0f, 1.0f, first, 4.0f / (4.0f - rho * rho * first)};
  ChebyshevSchedule adaptive{}, fixed{};
  float wang = 1.0f;
  for (int k = 0; k < 7; ++k) {
    EXPECT_FLOAT_EQ(chebyshev_advance(adaptive, errors[k], 0, delay, rho, true, hold), expected[k])
        << "iteration " << k;
    wang = chebyshev_weight(k, delay, rho, wang);
    EXPECT_FLOAT_EQ(chebyshev_advance(fixed, errors[k], 0, delay, rho, true, 0.0), wang)
        << "iteration " << k << " without the adaptive start";
  }
  EXPECT_EQ(adaptive.held, 3);
  // An error that stays far: at most kChebyshevLongestHold plain iterations past the delay.
  ChebyshevSchedule far{};
  int plain = 0;
  for (int k = 0; k < 20; ++k) plain += chebyshev_advance(far, 1.0, 0, delay, rho, true, hold) == 1.0f;
  EXPECT_EQ(plain, delay + kChebyshevLongestHold);
}

// Blocks that overlap at the start (random scene 24: two blocks thrown into each other, 1.11 rho0
// where they overlap): with a fixed delay of 2 the extrapolation of the first solve carried the
// particles past the fix, and the first step gained 0.84 |g| s a particle; the adaptive start
// holds the weights until the compression is gone. The engine follows the reference's own
// adaptive start, and the run without it does gain (so the scene tests what it should).
TEST(Chebyshev, OverlappingBlocksGainNoEnergyInTheirFirstSteps) {
  Scene s = test::random_scene(24, test::RandomSceneLimits{});
  ASSERT_NE(s.solver.method, "dfsph");
  ASSERT_FALSE(s.wind.enabled);
  s.solver.acceleration = "chebyshev";
  SCOPED_TRACE(test::describe_random_scene(s));
  const InitialState st = sample_scene(s);
  const double unit = static_cast<double>(st.fluid_positions.size()) * glm::length(s.gravity) * s.lattice_spacing();
  Scene fixed = s;
  fixed.solver.chebyshev_adaptive_start = false;
  Simulation sim(s, test::make_cpu_backend(s, st)), without(fixed, test::make_cpu_backend(fixed, st));
  reference::ReferenceSolver ref(s, st);
  const double e0 = test::mechanical_energy(sim.backend(), s);
  double gain = -1e300, gain_without = -1e300;
  for (int k = 0; k < 5; ++k) {
    sim.step();
    without.step();
    ref.step();
    gain = std::max(gain, (test::mechanical_energy(sim.backend(), s) - e0) / unit);
    gain_without = std::max(gain_without, (test::mechanical_energy(without.backend(), s) - e0) / unit);
    ASSERT_LE(test::largest_gap(test::positions_by_id(sim.backend()), ref.positions()), 0.05 * s.particle_radius)
        << "step " << k + 1;
  }
  RecordProperty("gain", std::to_string(gain));
  RecordProperty("gain_without", std::to_string(gain_without));
  EXPECT_LT(gain, 0.02) << "|g| s a particle";
  EXPECT_GT(gain_without, 0.1) << "without the adaptive start the scene no longer gains: it does not test it";
}

// Where the restart fires (a second block dropped into the first: the trust region shortens
// corrections in step 1), the engine's and the reference's restarts agree: within 0.05 r for 8
// steps. The same run without the restart takes other iterations, so the restart did act.
TEST(Chebyshev, RestartMatchesTheReferenceWhereTheTrustRegionBites) {
  Scene s = tall_column("chebyshev");
  s.fluid_blocks = {FluidBlock{Box{{0.0, 0.0, 0.0}, {0.5, 0.5, 0.6}}, {0.0, 0.0, 0.0}},
                    FluidBlock{Box{{0.2, 0.0, 0.3}, {0.6, 0.5, 0.9}}, {0.0, 0.0, -1.0}}};
  s.solver.max_correction = 0.05;
  // The adaptive start holds the weights back through this drop's first steps, so the restart
  // would have nothing to do; off, the restart is what acts.
  s.solver.chebyshev_adaptive_start = false;
  const InitialState st = sample_scene(s);
  Simulation sim(s, test::make_cpu_backend(s, st));
  reference::ReferenceSolver ref(s, st);
  Scene wang = s;
  wang.solver.chebyshev_restart = false;
  Simulation unbroken(wang, test::make_cpu_backend(wang, st));
  long bounded = 0;
  double gap_to_unbroken = 0.0;
  for (int k = 0; k < 8; ++k) {
    bounded += sim.step().bounded_corrections;
    unbroken.step();
    ref.step();
    ASSERT_LE(test::largest_gap(test::positions_by_id(sim.backend()), ref.positions()), 0.05 * s.particle_radius)
        << "step " << k + 1;
    gap_to_unbroken = std::max(gap_to_unbroken, test::largest_gap(test::positions_by_id(sim.backend()),
                                                                    test::positions_by_id(unbroken.backend())));
  }
  EXPECT_GT(bounded, 0) << "the trust region never bit: the scene does not test the restart";
  EXPECT_GT(gap_to_unbroken, 1e-3 * s.particle_radius) << "the restart changed nothing";
}

// Where it does not apply, the loader says so, naming the file and the key.
TEST(Chebyshev, RefusedWithDfsphAndWithDynamicBodies) {
  nlohmann::json j = test::scene_file::base();
  j["solver"]["acceleration"] = "chebyshev";
  j["solver"]["method"] = "dfsph";
  test::scene_file::expect_json_error(j, {"scenes/x.json", "solver.acceleration", "dfsph"});
  j["solver"]["method"] = "rdfpbf";
  j["bodies"] = nlohmann::json::array({{{"name", "crate"},
                                        {"mesh", test::shipped_mesh("box.obj")},
                                        {"position", {0.75, 0.75, 0.75}},
                                        {"scale", 0.2},
                                        {"dynamic", true},
                                        {"density", 500}}});
  test::scene_file::expect_json_error(j, {"scenes/x.json", "solver.acceleration", "crate", "dynamic"});
  j["bodies"][0]["dynamic"] = false;
  j["bodies"][0].erase("density");
  EXPECT_NO_THROW(test::scene_file::parse(j));
}

// The same iterations on both backends (fixed counts: a stop decision at float rounding would
// otherwise change the weights' sequence).
TEST(CudaChebyshev, MatchesTheCpuBackend) {
  REQUIRE_GPU();
  Scene s = tall_column("chebyshev");
  s.solver.min_density_iterations = s.solver.max_density_iterations = 12;
  const InitialState st = sample_scene(s);
  Simulation gpu(s, test::make_gpu(s, st));
  Simulation cpu(s, test::make_cpu_backend(s, st));
  test::expect_runs_agree(gpu, cpu, 12, 0.05 * s.particle_radius);
}
