// DFSPH (Bender & Koschier 2017; methods/dfsph_method.cpp, docs/physics.md "DFSPH"): its solvers
// meet their stop rules on a dam break, a column at rest stays at rest, the engine matches the
// independent reference on scenes nobody tuned for, the warm start saves iterations, a scene with
// rigid bodies is refused, and the CUDA backend agrees with the CPU backend (skipped without a
// GPU).
#include "cuda_test_support.h"
#include "engine_test_support.h"
#include "random_scene.h"
#include "reference/reference_solver.h"
#include "scene_test_support.h"
#include "whole_run_support.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace dfpbf;

namespace {

Scene small_dam_break() {
  Scene s = test::box_scene({1.2, 0.3, 0.8}, {0.0, 0.0, 0.0}, {0.45, 0.3, 0.5}, 0.015, "dfsph");
  s.solver.viscosity = 1e-4;
  return s;
}

double largest_difference(Backend& b, reference::ReferenceSolver& ref) {
  return test::largest_gap(test::positions_by_id(b), ref.positions());
}

}  // namespace

// Every step's density solve ends at or below eta (none at its cap), runs at least two iterations,
// and the divergence solve ends at or below eta_v; the largest predicted density stays within the
// second criterion's 3 % and a little.
TEST(Dfsph, DamBreakMeetsBothStopRules) {
  const Scene s = small_dam_break();
  Simulation sim = test::make_simulation(s);
  double iterations = 0.0;
  const int steps = 150;
  for (int k = 0; k < steps; ++k) {
    const StepReport r = sim.step();
    iterations += r.density_iterations;
    ASSERT_FALSE(r.density_capped) << "step " << r.step;
    EXPECT_LE(r.density_error, s.solver.density_error) << "step " << r.step;
    EXPECT_GE(r.density_iterations, 2) << "step " << r.step;
    EXPECT_LE(r.divergence_error, s.solver.divergence_error) << "step " << r.step;
    EXPECT_LT(r.density_max, 1.0 + s.solver.max_density_error + 0.01) << "step " << r.step;
  }
  RecordProperty("mean_density_iterations", std::to_string(iterations / steps));
}

// A column settled on the box's floor and restarted at rest stays at rest
// (whole_run_support.h says what that asks).
TEST(Dfsph, RestingColumnStaysAtRest) { test::expect_column_stays_at_rest("dfsph", 0.0); }

// The engine (float, OpenMP) against the reference (double, plain loops, its own reading of
// docs/physics.md) on random boxes, blocks, throws and winds, run as DFSPH: within dfpbf compare's
// tolerance of 0.05 r for 15 steps, with the same iteration counts in the first step.
TEST(Dfsph, MatchesTheReferenceOnRandomScenes) {
  for (unsigned seed = 1; seed <= 6; ++seed) {
    Scene s = test::random_scene(seed, test::RandomSceneLimits{100, 800, 0.03, 0.05});
    s.solver.method = "dfsph";
    s.solver.omega = 0.0;
    s.solver.epsilon = builtin_methods().find("dfsph")->defaults.epsilon;
    SCOPED_TRACE("seed " + std::to_string(seed) + ": " + test::describe_random_scene(s));
    const InitialState st = sample_scene(s);
    Simulation sim(s, test::make_cpu_backend(s, st));
    reference::ReferenceSolver ref(s, st);
    for (int k = 0; k < 15; ++k) {
      const StepReport e = sim.step();
      const reference::ReferenceStepReport r = ref.step();
      if (k == 0) {
        EXPECT_EQ(e.density_iterations, r.density_iterations);
        EXPECT_EQ(e.velocity_iterations, r.velocity_iterations);
      }
      ASSERT_LE(largest_difference(sim.backend(), ref), 0.05 * s.particle_radius) << "step " << k + 1;
    }
  }
}

// The warm start is DFSPH's own: a resting layer, whose pressure hardly changes from step to step,
// needs fewer density iterations than the same layer stepped without it (a fresh simulation every
// step, from the state the last one left, carries nothing).
TEST(Dfsph, WarmStartSavesIterationsOnARestingLayer) {
  Scene s = test::box_scene({0.5, 0.5, 0.5}, {0.0, 0.0, 0.0}, {0.5, 0.5, 0.25}, 0.025, "dfsph");
  s.solver.viscosity = 2e-2;
  const InitialState st = test::settled_at_rest(s, 200);

  Simulation warm(s, test::make_cpu_backend(s, st));
  InitialState cold_state = st;
  double warm_iterations = 0.0, cold_iterations = 0.0;
  const int steps = 30;
  for (int k = 0; k < steps; ++k) {
    warm_iterations += warm.step().density_iterations;
    Simulation cold(s, test::make_cpu_backend(s, cold_state));
    cold_iterations += cold.step().density_iterations;
    std::vector<Vec3> x, v, x_by_id, v_by_id;
    std::vector<uint32_t> id;
    cold.backend().download(x, v, id);
    x_by_id.resize(x.size());
    v_by_id.resize(v.size());
    for (std::size_t i = 0; i < x.size(); ++i) x_by_id[id[i]] = x[i], v_by_id[id[i]] = v[i];
    cold_state.fluid_positions = test::to_dvec3s(x_by_id);
    cold_state.fluid_velocities = test::to_dvec3s(v_by_id);
  }
  RecordProperty("warm_iterations", std::to_string(warm_iterations / steps));
  RecordProperty("cold_iterations", std::to_string(cold_iterations / steps));
  EXPECT_LT(warm_iterations, 0.8 * cold_iterations) << "warm " << warm_iterations / steps << ", cold "
                                                     << cold_iterations / steps << " iterations a step";
}

// DFSPH couples no rigid bodies: the loader says so, naming the file and the key.
TEST(Dfsph, SceneWithBodiesIsRefused) {
  nlohmann::json j = test::scene_file::base();
  j["solver"]["method"] = "dfsph";
  j["bodies"] = nlohmann::json::array(
      {{{"mesh", test::shipped_mesh("box.obj")}, {"position", {0.75, 0.75, 0.75}}, {"scale", 0.2}}});
  test::scene_file::expect_json_error(j, {"scenes/x.json", "solver.method", "dfsph", "rigid bodies", "rdfpbf"});
}

// The CUDA backend runs DFSPH's phases as the CPU backend does: fixed iteration counts keep both
// on the same iterations (a stop decision that falls the other way at float rounding would change
// what the warm start carries), then the stop rules themselves against the reference.
TEST(CudaDfsph, MatchesTheCpuBackend) {
  REQUIRE_GPU();
  Scene s = small_dam_break();
  s.solver.min_density_iterations = s.solver.max_density_iterations = 5;
  s.solver.min_velocity_iterations = s.solver.max_velocity_iterations = 2;
  const InitialState st = sample_scene(s);
  Simulation gpu(s, test::make_gpu(s, st));
  Simulation cpu(s, test::make_cpu_backend(s, st));
  test::expect_runs_agree(gpu, cpu, 12, 0.05 * s.particle_radius);
}

TEST(CudaDfsph, StaysWithinCompareToleranceOfTheReference) {
  REQUIRE_GPU();
  const Scene s = small_dam_break();
  const InitialState st = sample_scene(s);
  Simulation gpu(s, test::make_gpu(s, st));
  reference::ReferenceSolver ref(s, st);
  for (int k = 0; k < 20; ++k) {
    gpu.step();
    ref.step();
    ASSERT_LE(largest_difference(gpu.backend(), ref), 0.05 * s.particle_radius) << "step " << k + 1;
  }
}
