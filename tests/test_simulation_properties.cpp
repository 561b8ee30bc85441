// Physical and numerical properties of whole runs on the CPU backend: a resting column stays
// at rest, a dam break stays in its closed box, the solvers meet their stop criteria, rDFPBF
// needs fewer density iterations than DFPBF (Table 1), and runs repeat bit for bit whatever
// the number of threads.
#include "engine_test_support.h"
#include "whole_run_support.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstring>
#include <filesystem>

#include "scene/scene_loader.h"

using namespace dfpbf;

namespace {

// A classic dam break against the x = 0 wall: about 2k particles.
Scene small_dam_break(std::string method) {
  Scene s = test::box_scene({1.2, 0.3, 0.8}, {0.0, 0.0, 0.0}, {0.45, 0.3, 0.5}, 0.015, method);
  s.solver.viscosity = 1e-4;
  return s;
}

struct RunStats {
  double mean_density_iterations = 0.0;
  double mean_velocity_iterations = 0.0;
  std::vector<StepReport> reports;
};

RunStats run_steps(Simulation& sim, int steps) {
  RunStats st;
  for (int i = 0; i < steps; ++i) {
    st.reports.push_back(sim.step());
    st.mean_density_iterations += st.reports.back().density_iterations;
    st.mean_velocity_iterations += st.reports.back().velocity_iterations;
  }
  st.mean_density_iterations /= steps;
  st.mean_velocity_iterations /= steps;
  return st;
}

std::vector<Vec3> positions_by_id(Backend& b) {
  std::vector<Vec3> x, v, out;
  std::vector<uint32_t> id;
  b.download(x, v, id);
  out.resize(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) out[id[k]] = x[k];
  return out;
}

TEST(EngineSimulation, RestingColumnStaysAtRest) { test::expect_column_stays_at_rest("rdfpbf", 0.0); }

// The warm start carries the last step's multipliers: a column at rest, whose pressure hardly
// changes from step to step, then needs far fewer iterations, and must stay at rest as well.
TEST(EngineSimulation, WarmStartedRestingColumnStaysAtRestWithFewerIterations) {
  const double cold = test::expect_column_stays_at_rest("rdfpbf", 0.0);
  const double warm = test::expect_column_stays_at_rest("rdfpbf", 0.5);
  RecordProperty("cold_iterations", std::to_string(cold));
  RecordProperty("warm_iterations", std::to_string(warm));
  EXPECT_LT(warm, 0.75 * cold) << "cold " << cold << ", warm " << warm;
}

class DamBreak : public ::testing::TestWithParam<double> {};  // the warm start

// The boundary particles hold the fluid, not the container clamp: with the clamp off (it would
// put every particle back inside by construction) no particle crosses a wall's plane in any step,
// and every density solve meets eta (none stops at its cap). The single layer holds when no
// particle moves more than 0.4 spacings a (sub-)step, SPH's CFL number; at the default 1 a splash
// crosses the lid of this scene at step 103 and the x wall at step 67 (warm start): there the
// clamp does the work (docs/physics.md, "A step that cannot explode").
TEST_P(DamBreak, StaysInsideTheClosedBoxAndMeetsEta) {
  Scene s = small_dam_break("rdfpbf");
  s.solver.warm_start = GetParam();
  s.clamp_to_container = false;
  s.time.max_courant = 0.4;
  Simulation sim = test::make_simulation(s);
  double vmax = 0.0;
  long outside = 0;
  for (int step = 0; step < 200; ++step) {
    const StepReport r = sim.step();
    vmax = std::max(vmax, r.velocity_max);
    ASSERT_LT(r.density_iterations, s.solver.max_density_iterations * r.substeps) << "step " << r.step;
    EXPECT_LE(r.density_error, s.solver.density_error) << "step " << r.step;
    if (r.velocity_iterations < s.solver.max_velocity_iterations * r.substeps) {
      EXPECT_LE(r.divergence_error, s.solver.divergence_error) << "step " << r.step;
    }
    for (const Vec3& p : positions_by_id(sim.backend())) {
      const bool inside = p.x >= 0.0f && p.y >= 0.0f && p.z >= 0.0f && p.x <= 1.2f && p.y <= 0.3f && p.z <= 0.8f;
      if (!inside && outside++ == 0)
        ADD_FAILURE() << "a particle crossed a wall at step " << r.step << ": " << p.x << ", " << p.y << ", " << p.z;
    }
  }
  EXPECT_EQ(outside, 0) << "particle-steps outside the walls";
  EXPECT_GT(vmax, 1.0) << "the dam should have broken";
}
INSTANTIATE_TEST_SUITE_P(EngineSimulation, DamBreak, ::testing::Values(0.0, 0.5),
                         [](const auto& info) { return info.param == 0.0 ? std::string("cold") : std::string("warm_started"); });

TEST(EngineSimulation, DivergenceSolverLowersTheDivergenceError) {
  const Scene s = small_dam_break("dfpbf");
  Simulation sim = test::make_simulation(s);
  run_steps(sim, 60);  // the wave is running
  Backend& b = sim.backend();
  const float dt = 0.005f;
  b.predict(dt);
  ASSERT_FALSE(b.build_neighbourhoods().found);
  b.compute_alpha(test::alpha_epsilon_of(s));
  for (int i = 0; i < 5; ++i) b.density_iteration(test::density_params_of(s, 0.0f));
  b.update_velocities(dt);
  const double first = b.velocity_iteration(dt, 0.0f);
  double last = first;
  for (int i = 0; i < 6; ++i) last = b.velocity_iteration(dt, 0.0f);
  EXPECT_GT(first, 0.0);
  EXPECT_LT(last, 0.5 * first);
}

// The solve loop of every backend (Backend::density_solve) under the stop rule of Algorithm A1:
// the minimum and the maximum hold, and it stops at the first iteration whose error meets eta.
TEST(EngineSimulation, SolveLoopHonoursTheStopRule) {
  const Scene s = test::box_scene({0.6, 0.5, 0.5}, {0, 0, 0}, {0.6, 0.5, 0.5}, 0.025, "rdfpbf");
  const InitialState st = test::random_compressed_state(s, 7u);
  const float dt = 0.005f;
  auto fresh = [&] {
    auto b = test::make_cpu_backend(s, st);
    b->predict(dt);
    EXPECT_FALSE(b->build_neighbourhoods().found);
    b->compute_alpha(test::alpha_epsilon_of(s));
    return b;
  };
  EXPECT_EQ(fresh()->density_solve(test::density_params_of(s, 0.1f), StopRule{0.0, 1, 3}).iterations, 3) << "the maximum";
  EXPECT_EQ(fresh()->density_solve(test::density_params_of(s, 0.1f), StopRule{1.0, 4, 60}).iterations, 4) << "the minimum";
  // Against the same iterations run one by one.
  auto solved = fresh();
  const SolveResult r = solved->density_solve(test::density_params_of(s, 0.1f), StopRule{1e-4, 1, 300});
  ASSERT_LT(r.iterations, 300);
  EXPECT_LE(r.error, 1e-4);
  auto manual = fresh();
  std::vector<double> errors;
  for (int k = 0; k < r.iterations; ++k) errors.push_back(manual->density_iteration(test::density_params_of(s, 0.1f)).error);
  EXPECT_EQ(errors.back(), r.error);
  for (int k = 0; k + 1 < r.iterations; ++k) EXPECT_GT(errors[static_cast<std::size_t>(k)], 1e-4) << "iteration " << k;
}

// The trust region (cuda/physics/correction_bound.cuh): no particle's correction in an iteration
// is longer than solver.max_correction radii, the report counts those it shortened, and without
// the bound the same iteration moves particles farther.
TEST(EngineSimulation, TrustRegionBoundsEveryCorrection) {
  Scene s = test::box_scene({0.6, 0.5, 0.5}, {0, 0, 0}, {0.6, 0.5, 0.5}, 0.025, "rdfpbf");
  s.clamp_to_container = false;  // so that every displacement is the correction's own
  const InitialState st = test::random_compressed_state(s, 11u);
  double longest[2] = {0.0, 0.0};
  uint32_t counted[2] = {0, 0};
  for (int bounded = 0; bounded < 2; ++bounded) {
    s.solver.max_correction = bounded ? 0.05 : 0.0;
    auto b = test::make_cpu_backend(s, st);
    b->predict(0.005f);
    ASSERT_FALSE(b->build_neighbourhoods().found);
    b->compute_alpha(test::alpha_epsilon_of(s));
    const std::vector<Vec3> before = b->predicted_positions();
    b->density_iteration(test::density_params_of(s, 0.1f));
    for (std::size_t i = 0; i < before.size(); ++i)
      longest[bounded] = std::max(longest[bounded], static_cast<double>(length(b->predicted_positions()[i] - before[i])));
    b->update_velocities(0.005f);
    b->finish_step();
    const BoundReport report = b->take_bound_report(bounded == 1);
    counted[bounded] = report.count;
    if (bounded) {  // the first shortened particle, named for the run's log
      EXPECT_LT(report.id, before.size());
      EXPECT_GT(report.density_ratio, 1.0f) << "a compressed particle";
      EXPECT_GT(report.fluid_neighbours, 0u);
    }
  }
  EXPECT_GT(longest[0], 0.05 * 0.025 * 1.5) << "the unbounded iteration moves farther";
  EXPECT_LE(longest[1], 0.05 * 0.025 * (1.0 + 1e-4));  // float positions near 0.3 m: 3e-8 apart
  EXPECT_EQ(counted[0], 0u);
  EXPECT_GT(counted[1], 0u);
}

// PBF as the field runs it (docs/physics.md, "PBF"): on the paper's 19.3k dam break, PBF and RPBF
// meet eta = 0.01 % in every step within 30 iterations (7.8 and 6.8 a step measured over the first
// 200 steps), with the largest density under 1.03 rho0; Macklin & Mueller's equality form
// (pbf_equality) does not meet eta there at all.
TEST(EngineSimulation, PbfAndRpbfMeetEtaOnThePapersDamBreak) {
  for (std::string m : {"pbf", "rpbf"}) {
    Scene s = load_scene(DFPBF_SOURCE_DIR "/scenes/dam_break_19k.json", {{"solver.method", m}});
    Simulation sim = test::make_simulation(s);
    for (int k = 0; k < 25; ++k) {
      const StepReport r = sim.step();
      EXPECT_LE(r.density_error, s.solver.density_error) << m << " step " << r.step;
      EXPECT_LE(r.density_iterations, 30 * r.substeps) << m << " step " << r.step;
      EXPECT_LE(r.density_max, 1.03) << m << " step " << r.step;
    }
  }
  Scene eq = load_scene(DFPBF_SOURCE_DIR "/scenes/dam_break_19k.json", {{"solver.method", "pbf_equality"}});
  Simulation sim = test::make_simulation(eq);
  int met = 0;
  for (int k = 0; k < 2; ++k) met += sim.step().density_error <= eq.solver.density_error;
  EXPECT_EQ(met, 0) << "the equality form was expected to miss eta (it did in every step measured)";
}

TEST(EngineSimulation, DensitySolverReachesEtaWhenGivenEnoughIterations) {
  Scene s = small_dam_break("dfpbf");
  s.solver.max_density_iterations = 1000;
  s.solver.density_error = 1e-5;  // 0.001 %, the tighter column of Table 1
  Simulation sim = test::make_simulation(s);
  for (int step = 0; step < 120; ++step) {
    const StepReport r = sim.step();
    ASSERT_LT(r.density_iterations, 1000) << "step " << r.step;
    EXPECT_LE(r.density_error, 1e-5) << "step " << r.step;
  }
}

TEST(EngineSimulation, RelaxedDfpbfNeedsFewerDensityIterationsThanDfpbf) {
  // Table 1's trend: the relaxation factor omega = 0.1 speeds up the density solver.
  Simulation plain = test::make_simulation(small_dam_break("dfpbf"));
  Simulation relaxed = test::make_simulation(small_dam_break("rdfpbf"));
  const RunStats a = run_steps(plain, 200);
  const RunStats b = run_steps(relaxed, 200);
  RecordProperty("dfpbf_density_iterations", std::to_string(a.mean_density_iterations));
  RecordProperty("rdfpbf_density_iterations", std::to_string(b.mean_density_iterations));
  EXPECT_LT(b.mean_density_iterations, a.mean_density_iterations)
      << "dfpbf " << a.mean_density_iterations << ", rdfpbf " << b.mean_density_iterations;
}

TEST(EngineSimulation, RunsRepeatBitForBitWhateverTheThreadCount) {
  const Scene s = small_dam_break("rdfpbf");
  const int threads_before = omp_get_max_threads();
  std::vector<std::vector<Vec3>> results;
  std::vector<std::vector<StepReport>> reports;
  for (int threads : {1, 3, 3}) {
    omp_set_num_threads(threads);
    Simulation sim = test::make_simulation(s);
    reports.push_back(run_steps(sim, 80).reports);
    results.push_back(positions_by_id(sim.backend()));
  }
  omp_set_num_threads(threads_before);
  for (std::size_t k = 1; k < results.size(); ++k) {
    ASSERT_EQ(results[k].size(), results[0].size());
    EXPECT_EQ(0, std::memcmp(results[k].data(), results[0].data(), results[0].size() * sizeof(Vec3)))
        << "run " << k << " differs from the single-threaded run";
    for (std::size_t i = 0; i < reports[0].size(); ++i) {
      EXPECT_EQ(reports[k][i].density_iterations, reports[0][i].density_iterations);
      EXPECT_EQ(reports[k][i].density_error, reports[0][i].density_error);
    }
  }
}

// With the container clamp off (it would stop the particle at the wall, below) and no sub-steps, a
// particle that leaves the box is reported.
TEST(EngineSimulation, EscapingParticleIsReportedWithStepAndId) {
  Scene s = small_dam_break("rdfpbf");
  s.clamp_to_container = false;
  s.time.max_courant = 0.0;
  InitialState st = sample_scene(s);
  st.fluid_velocities[17] = glm::dvec3(400.0, 0.0, 0.0);  // 2 m in one step: out of the box
  Simulation sim(s, test::make_cpu_backend(s, st));
  try {
    sim.step();
    FAIL() << "expected a SimulationError";
  } catch (const SimulationError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("step 1"), std::string::npos) << m;
    EXPECT_NE(m.find("particle 17"), std::string::npos) << m;
    EXPECT_NE(m.find("left the domain"), std::string::npos) << m;
  }
}

// With the clamp on (the default) the same particle is kept one radius inside the wall already at
// its prediction (docs/physics.md step 1), and the run goes on.
TEST(EngineSimulation, ContainerClampStopsAFastParticleAtTheWall) {
  const Scene s = small_dam_break("rdfpbf");
  InitialState st = sample_scene(s);
  st.fluid_velocities[17] = glm::dvec3(400.0, 0.0, 0.0);
  Simulation sim(s, test::make_cpu_backend(s, st));
  const StepReport first = sim.step();
  EXPECT_GT(first.substeps, 1);  // 2 m in one step: split (as far as time.max_substeps allows)
  for (int k = 0; k < 2; ++k) sim.step();
  for (const Vec3& p : positions_by_id(sim.backend())) {
    EXPECT_LE(p.x, s.container.max.x - s.particle_radius + 1e-6);
    EXPECT_GE(p.x, s.container.min.x + s.particle_radius - 1e-6);
  }
}

TEST(EngineSimulation, NanIsReportedWithStepAndId) {
  const Scene s = small_dam_break("rdfpbf");
  InitialState st = sample_scene(s);
  st.fluid_velocities[5] = glm::dvec3(std::nan(""), 0.0, 0.0);
  Simulation sim(s, test::make_cpu_backend(s, st));
  try {
    sim.step();
    FAIL() << "expected a SimulationError";
  } catch (const SimulationError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("step 1"), std::string::npos) << m;
    EXPECT_NE(m.find("particle 5"), std::string::npos) << m;
    EXPECT_NE(m.find("NaN"), std::string::npos) << m;
  }
}

}  // namespace

namespace {

// Every shipped scene starts calmly: after its first steps from rest no particle moves faster
// than gravity and the first solves can explain (a start lattice too close to a wall makes the
// first over-relaxed solve throw particles out at tens of m/s).
TEST(EngineSimulation, ShippedScenesStartCalmly) {
  int scenes = 0;
  for (const auto& entry : std::filesystem::directory_iterator(std::string(DFPBF_SOURCE_DIR) + "/scenes")) {
    if (entry.path().extension() != ".json") continue;
    ++scenes;
    const std::string path = entry.path().string();
    Scene s = load_scene(path, {{"time.steps", "3"}});
    Simulation sim = test::make_simulation(s);
    double vmax = 0.0;
    try {
      for (int k = 0; k < 3; ++k) vmax = std::max(vmax, sim.step().velocity_max);
    } catch (const SimulationError& e) {
      ADD_FAILURE() << path << ": " << e.what();
      continue;
    }
    EXPECT_LT(vmax, 1.0) << path;
  }
  EXPECT_GE(scenes, 7);
}

}  // namespace
