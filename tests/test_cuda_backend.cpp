// The CUDA backend against the CPU backend and the reference. These run where a CUDA device
// is usable (the GPU machine, tools/gpu-check.sh) and report skipped everywhere else.
#include "cuda/phases/grid_phases.cuh"
#include "engine/backend_factory.h"
#include "engine/device_query.h"
#include "cuda_test_support.h"
#include "engine_test_support.h"
#include "reference/reference_solver.h"

#if defined(DFPBF_HAVE_CUDA)
#include "cuda/physics/perlin_noise.cuh"
#include "engine/cuda_backend.h"
#include "cuda/perlin_noise_device.h"
#include "engine/wind_schedule.h"
#endif

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>

using namespace dfpbf;

namespace {

#if defined(DFPBF_HAVE_CUDA)
double max_rel(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  double num = 0.0, den = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    num = std::max(num, static_cast<double>(length(a[i] - b[i])));
    den = std::max(den, static_cast<double>(length(b[i])));
  }
  return den > 0 ? num / den : num;
}

std::vector<Vec3> difference(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  std::vector<Vec3> d(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) d[i] = a[i] - b[i];
  return d;
}

struct State {
  std::vector<Vec3> x, v;
  std::vector<uint32_t> id;
};
State state_of(Backend& b) {
  State s;
  b.download(s.x, s.v, s.id);
  return s;
}
// The same state in initial-index order.
State by_id(const State& s) {
  State o;
  o.x.resize(s.x.size());
  o.v.resize(s.v.size());
  o.id.resize(s.id.size());
  for (std::size_t k = 0; k < s.x.size(); ++k) {
    o.x[s.id[k]] = s.x[k];
    o.v[s.id[k]] = s.v[k];
    o.id[s.id[k]] = s.id[k];
  }
  return o;
}

// Sets an environment variable for the backends made while it lives (an exception included).
class EnvForThisScope {
 public:
  EnvForThisScope(const char* name, const char* value) : name_(name) { setenv(name, value, 1); }
  ~EnvForThisScope() { unsetenv(name_); }

 private:
  const char* name_;
};

// DFPBF_CUDA_LANES (threads a particle).
class LanesForThisScope : public EnvForThisScope {
 public:
  explicit LanesForThisScope(const char* lanes) : EnvForThisScope("DFPBF_CUDA_LANES", lanes) {}
};

// Every lane count sums each neighbour row in its own order, so each is checked.
TEST(Cuda, EveryPhaseMatchesTheCpuBackend) {
  REQUIRE_GPU();
  for (const char* lanes : {"1", "4", "16"})
  for (std::string method : {"rdfpbf", "pbf"}) {
    const LanesForThisScope use(lanes);
    SCOPED_TRACE(std::string("threads a particle: ") + lanes);
    Scene scene = test::box_scene({0.6, 0.5, 0.5}, {0, 0, 0}, {0.6, 0.5, 0.5}, 0.025, method);
    scene.solver.viscosity = 0.01;
    scene.solver.scorr_k = method == "pbf" ? 0.1 : 0.0;
    const unsigned seed = static_cast<unsigned>(std::random_device{}());
    SCOPED_TRACE("seed " + std::to_string(seed) + ", method " + method);
    const InitialState st = test::random_compressed_state(scene, seed);
    auto cpu = test::make_cpu_backend(scene, st);
    auto gpu = test::make_gpu(scene, st);
    const float dt = 0.005f, omega = 0.1f;
    cpu->predict(dt);
    gpu->predict(dt);
    ASSERT_FALSE(cpu->build_neighbourhoods().found);
    ASSERT_FALSE(gpu->build_neighbourhoods().found);
    // nvcc contracts a + b * c into one fused multiply-add where g++ for x86-64 does not, so the
    // two backends agree to rounding, not to the bit: everything is compared by particle id.
    const State c0 = by_id(state_of(*cpu)), g0 = by_id(state_of(*gpu));
    EXPECT_LT(max_rel(g0.x, c0.x), 1e-6) << "predicted positions";
    cpu->compute_alpha(test::alpha_epsilon_of(scene));
    gpu->compute_alpha(test::alpha_epsilon_of(scene));
    for (int it = 0; it < 3; ++it) {
      const DensityIterationResult ec = cpu->density_iteration(test::density_params_of(scene, omega));
      const DensityIterationResult eg = gpu->density_iteration(test::density_params_of(scene, omega));
      EXPECT_NEAR(eg.error, ec.error, 1e-4 * ec.error + 1e-8) << "iteration " << it;
      EXPECT_NEAR(eg.max_density, ec.max_density, 1e-5) << "iteration " << it;
      std::vector<float> rc, rg;
      cpu->download_densities(rc);
      gpu->download_densities(rg);
      const State ic = state_of(*cpu), ig = state_of(*gpu);
      std::vector<float> rc_id(rc.size()), rg_id(rg.size());
      for (std::size_t k = 0; k < rc.size(); ++k) {
        rc_id[ic.id[k]] = rc[k];
        rg_id[ig.id[k]] = rg[k];
      }
      double worst = 0.0;
      for (std::size_t i = 0; i < rc.size(); ++i) worst = std::max(worst, std::abs(static_cast<double>(rc_id[i] - rg_id[i])));
      // Iteration 0 is the kernel on identical inputs. After it the phases are chained: each
      // iteration starts from the positions the last one left, and nvcc's fused multiply-adds
      // make those differ from the CPU's in the last bits, which each over-relaxed Jacobi
      // iteration amplifies, so the bound grows tenfold an iteration (measured after 3: 2.8e-5 on
      // an H100; 1.16e-4 on an H200 with PBF, 16 threads a particle).
      const double bound = 1e-5 * std::pow(10.0, it);
      EXPECT_LT(worst, bound) << "density, iteration " << it;
      RecordProperty(std::string("density_worst_") + lanes + "_" + method + "_" + std::to_string(it),
                     std::to_string(worst));
    }
    cpu->update_velocities(dt);
    gpu->update_velocities(dt);
    // Positions after the density solver: the corrections relative to the predicted positions.
    const State c1 = by_id(state_of(*cpu)), g1 = by_id(state_of(*gpu));
    EXPECT_LT(max_rel(difference(g1.v, g0.v), difference(c1.v, c0.v)), 1e-3) << "density corrections";
    cpu->apply_viscosity(dt, 0.01f);
    gpu->apply_viscosity(dt, 0.01f);
    const State c2 = by_id(state_of(*cpu)), g2 = by_id(state_of(*gpu));
    // Velocities are (x* - x) / dt: the position differences above, times 200 (measured 2.4e-3).
    EXPECT_LT(max_rel(difference(g2.v, g1.v), difference(c2.v, c1.v)), 1e-2) << "viscosity";
    if (builtin_methods().find(method)->velocity_solver) {
      for (int it = 0; it < 3; ++it) {
        const double ec = cpu->velocity_iteration(dt, omega);
        const double eg = gpu->velocity_iteration(dt, omega);
        EXPECT_NEAR(eg, ec, 1e-3 * ec + 1e-10) << "velocity iteration " << it;
      }
      const State c3 = by_id(state_of(*cpu)), g3 = by_id(state_of(*gpu));
      EXPECT_LT(max_rel(difference(g3.v, g2.v), difference(c3.v, c2.v)), 2e-3) << "velocity corrections";
    }
    const FinishResult fc = cpu->finish_step(), fg = gpu->finish_step();
    EXPECT_NEAR(fg.velocity_max, fc.velocity_max, 1e-4 * fc.velocity_max);
    EXPECT_FALSE(fg.fault.found);
  }
}

// The CUDA backend decides the stop rule on the device and enqueues iterations in batches; it
// must take exactly the iterations of the host loop (one iteration a call, the host deciding),
// and leave the same bits.
TEST(Cuda, BatchedSolvesTakeTheSameIterationsAsTheHostLoop) {
  REQUIRE_GPU();
  Scene scene = test::box_scene({0.6, 0.5, 0.5}, {0, 0, 0}, {0.6, 0.5, 0.5}, 0.025, "rdfpbf");
  const unsigned seed = static_cast<unsigned>(std::random_device{}());
  SCOPED_TRACE("seed " + std::to_string(seed));
  const InitialState st = test::random_compressed_state(scene, seed);
  const float dt = 0.005f, omega = 0.1f;
  for (const StopRule rule : {StopRule{1e-4, 1, 60}, StopRule{0.0, 1, 3}, StopRule{1.0, 4, 60}}) {
    SCOPED_TRACE("threshold " + std::to_string(rule.threshold) + ", min " + std::to_string(rule.min_iterations) +
                 ", max " + std::to_string(rule.max_iterations));
    auto batched = test::make_gpu(scene, st);
    auto stepwise = test::make_gpu(scene, st);
    SolveResult d[2], v[2];
    int k = 0;
    for (Backend* b : {batched.get(), stepwise.get()}) {
      b->predict(dt);
      ASSERT_FALSE(b->build_neighbourhoods().found);
      b->compute_alpha(test::alpha_epsilon_of(scene));
      d[k] = k == 0 ? b->density_solve(test::density_params_of(scene, omega), rule) : b->Backend::density_solve(test::density_params_of(scene, omega), rule);
      b->update_velocities(dt);
      const StopRule vrule{rule.threshold * 1e-2, rule.min_iterations, rule.max_iterations};
      v[k] = k == 0 ? b->velocity_solve(dt, omega, vrule) : b->Backend::velocity_solve(dt, omega, vrule);
      ++k;
    }
    EXPECT_EQ(d[0].iterations, d[1].iterations);
    EXPECT_EQ(d[0].error, d[1].error);
    EXPECT_EQ(d[0].max_density, d[1].max_density);
    EXPECT_EQ(v[0].iterations, v[1].iterations);
    EXPECT_EQ(v[0].error, v[1].error);
    EXPECT_GE(d[0].iterations, rule.min_iterations);
    EXPECT_LE(d[0].iterations, rule.max_iterations);
    if (rule.threshold == 1e-4) {
      EXPECT_GT(d[0].iterations, 3) << "the compressed start should take several iterations";
    } else if (rule.threshold == 0.0) {
      EXPECT_EQ(d[0].iterations, 3);
    } else {
      EXPECT_EQ(d[0].iterations, 4);
    }
    const State a = state_of(*batched), b = state_of(*stepwise);
    ASSERT_EQ(a.id, b.id);
    EXPECT_EQ(0, std::memcmp(a.x.data(), b.x.data(), a.x.size() * sizeof(Vec3)));
    EXPECT_EQ(0, std::memcmp(a.v.data(), b.v.data(), a.v.size() * sizeof(Vec3)));
  }
}

// The rows are filled by L threads a particle (for_each_point_near_numbered): for each lane
// count, the sets must be brute force's, and in the one-thread walk's order, which visits the
// grid's slots in increasing order (rows of cells in key order, each a contiguous range).
// With DFPBF_CUDA_ROW_SCRATCH=1 the fill copies the count's hits (and walks again the rows longer
// than the scratch: here the boundary rows of the corners): the rows must be the same entries.
TEST(Cuda, NeighbourSetsEqualBruteForce) {
  REQUIRE_GPU();
  const Scene scene = test::box_scene({0.6, 0.5, 0.5}, {0, 0, 0}, {0.6, 0.5, 0.5}, 0.025, "rdfpbf");
  const InitialState st = test::random_compressed_state(scene, static_cast<unsigned>(std::random_device{}()));
  for (const char* lanes : {"1", "4", "16"}) {
    std::vector<uint32_t> walked[4];  // the rows without the scratch, same lanes
    for (const char* row_scratch : {"0", "1"}) {
      const LanesForThisScope use(lanes);
      SCOPED_TRACE(std::string("threads a particle: ") + lanes + ", DFPBF_CUDA_ROW_SCRATCH=" + row_scratch);
      std::unique_ptr<Backend> gpu;
      {
        const EnvForThisScope scratch("DFPBF_CUDA_ROW_SCRATCH", row_scratch);
        gpu = test::make_gpu(scene, st);
      }
      gpu->predict(0.0f);
      ASSERT_FALSE(gpu->build_neighbourhoods().found);
      std::vector<uint32_t> fo, fi, bo, bi;
      gpu->download_neighbour_lists(fo, fi, bo, bi);
      if (row_scratch[0] == '0') {
        walked[0] = fo, walked[1] = fi, walked[2] = bo, walked[3] = bi;
      } else {
        EXPECT_EQ(fo, walked[0]);
        EXPECT_EQ(fi, walked[1]);
        EXPECT_EQ(bo, walked[2]);
        EXPECT_EQ(bi, walked[3]);
        uint32_t longer = 0;
        for (std::size_t i = 0; i + 1 < bo.size(); ++i) longer += bo[i + 1] - bo[i] > kRowScratchBoundary;
        EXPECT_GT(longer, 0u) << "no boundary row longer than the scratch: the second walk went untested";
      }
      const State s = state_of(*gpu);
      const float h2 = make_engine_config(scene).kernel.h2;
      ASSERT_EQ(bo.size(), s.x.size() + 1);
      for (uint32_t i = 0; i < s.x.size(); ++i) {
        for (uint32_t k = bo[i] + 1; k < bo[i + 1]; ++k) ASSERT_LT(bi[k - 1], bi[k]) << "boundary row of " << s.id[i];
      }
      // Pairs within 1e-5 h^2 of the support radius may fall either way (the GPU may round the
      // distance differently); every other pair must be decided exactly as brute force decides it.
      std::size_t pairs = 0;
      for (uint32_t i = 0; i < s.x.size(); ++i) {
        const std::vector<uint32_t> got(fi.begin() + fo[i], fi.begin() + fo[i + 1]);
        for (std::size_t k = 1; k < got.size(); ++k)
          ASSERT_LT(got[k - 1], got[k]) << "row of " << s.id[i] << " out of the walk's order at entry " << k;
        for (uint32_t j = 0; j < s.x.size(); ++j) {
          if (j == i) continue;
          const float d2 = length_squared(s.x[i] - s.x[j]);
          const bool listed = std::binary_search(got.begin(), got.end(), j);
          if (std::abs(d2 - h2) < 1e-5f * h2) continue;
          ASSERT_EQ(listed, d2 < h2) << "particles " << s.id[i] << " and " << s.id[j] << ", distance^2 " << d2;
          pairs += listed;
        }
      }
      EXPECT_GT(pairs, 10 * s.x.size());
    }
  }
}

TEST(Cuda, DamBreakStaysWithinCompareToleranceOfTheReference) {
  REQUIRE_GPU();
  Scene scene = test::box_scene({1.2, 0.3, 0.8}, {0, 0, 0}, {0.45, 0.3, 0.48}, 0.015, "rdfpbf");
  scene.solver.viscosity = 1e-3;
  const InitialState st = sample_scene(scene);
  Simulation sim(scene, test::make_gpu(scene, st));
  reference::ReferenceSolver ref(scene, st);
  const double tolerance = 0.05 * scene.particle_radius;  // dfpbf compare's default
  for (int step = 0; step < 20; ++step) {
    sim.step();
    ref.step();
    const State s = state_of(sim.backend());
    double worst = 0.0;
    for (std::size_t k = 0; k < s.x.size(); ++k) {
      const glm::dvec3 d = glm::dvec3(s.x[k].x, s.x[k].y, s.x[k].z) - ref.positions()[s.id[k]];
      worst = std::max(worst, std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z));
    }
    ASSERT_LE(worst, tolerance) << "step " << step + 1;
  }
}

// The warm start on the GPU: the same steps as the CPU backend. Fixed iteration counts keep the
// two on the same iterations (a stop decision that falls the other way at float rounding
// would otherwise change what is carried into the next step).
TEST(Cuda, WarmStartedStepsMatchTheCpuBackend) {
  REQUIRE_GPU();
  Scene scene = test::box_scene({1.2, 0.3, 0.8}, {0, 0, 0}, {0.45, 0.3, 0.48}, 0.015, "rdfpbf");
  scene.solver.viscosity = 1e-3;
  scene.solver.warm_start = 0.5;
  scene.solver.min_density_iterations = scene.solver.max_density_iterations = 6;
  scene.solver.min_velocity_iterations = scene.solver.max_velocity_iterations = 2;
  const InitialState st = sample_scene(scene);
  Simulation gpu(scene, test::make_gpu(scene, st));
  Simulation cpu(scene, test::make_cpu_backend(scene, st));
  // 12 steps: the rounding differences of nvcc's fused multiply-adds grow as the wave runs, and
  // what is carried from step to step carries them along (measured on an H100: 7.9e-4 m, just
  // over 0.05 r, at step 16; within it until step 15).
  for (int step = 0; step < 12; ++step) {
    gpu.step();
    cpu.step();
    const State g = by_id(state_of(gpu.backend())), c = by_id(state_of(cpu.backend()));
    double worst = 0.0;
    for (std::size_t i = 0; i < g.x.size(); ++i) worst = std::max(worst, static_cast<double>(length(g.x[i] - c.x[i])));
    ASSERT_LE(worst, 0.05 * scene.particle_radius) << "step " << step + 1;
  }
}

TEST(Cuda, RunsRepeatBitForBit) {
  REQUIRE_GPU();
  Scene scene = test::box_scene({1.2, 0.3, 0.8}, {0, 0, 0}, {0.45, 0.3, 0.48}, 0.015, "rdfpbf");
  scene.solver.viscosity = 1e-3;
  const InitialState st = sample_scene(scene);
  State runs[2];
  for (State& r : runs) {
    Simulation sim(scene, test::make_gpu(scene, st));
    for (int step = 0; step < 60; ++step) sim.step();
    r = state_of(sim.backend());
  }
  ASSERT_EQ(runs[0].id, runs[1].id);
  EXPECT_EQ(0, std::memcmp(runs[0].x.data(), runs[1].x.data(), runs[0].x.size() * sizeof(Vec3)));
  EXPECT_EQ(0, std::memcmp(runs[0].v.data(), runs[1].v.data(), runs[0].v.size() * sizeof(Vec3)));
}

// DFPBF_CUDA_KERNEL_TIMES=1 (cuda/kernel_timer.cuh) times the launches without changing what
// they compute; the times name the step's kernels, each launched as often as the step does it,
// and together they fit within the steps' wall time.
TEST(Cuda, KernelTimesLeaveTheBitsAndFitWithinTheSteps) {
  REQUIRE_GPU();
  Scene scene = test::box_scene({1.2, 0.3, 0.8}, {0, 0, 0}, {0.45, 0.3, 0.48}, 0.015, "rdfpbf");
  const InitialState st = sample_scene(scene);
  constexpr int kSteps = 30;
  State runs[2];
  std::vector<KernelTime> times;
  double wall_ms = 0.0;
  long density_iterations = 0;
  for (int timed = 0; timed < 2; ++timed) {
    if (timed) setenv("DFPBF_CUDA_KERNEL_TIMES", "1", 1);
    Simulation sim(scene, test::make_gpu(scene, st));
    unsetenv("DFPBF_CUDA_KERNEL_TIMES");
    for (int step = 0; step < kSteps; ++step) {
      const StepReport r = sim.step();
      if (timed) wall_ms += r.ms_total, density_iterations += r.density_iterations;
    }
    if (timed) times = sim.backend().take_kernel_times();
    else EXPECT_TRUE(sim.backend().take_kernel_times().empty());
    runs[timed] = state_of(sim.backend());
  }
  ASSERT_EQ(runs[0].id, runs[1].id);
  EXPECT_EQ(0, std::memcmp(runs[0].x.data(), runs[1].x.data(), runs[0].x.size() * sizeof(Vec3)));
  EXPECT_EQ(0, std::memcmp(runs[0].v.data(), runs[1].v.data(), runs[0].v.size() * sizeof(Vec3)));
  auto find = [&](const std::string& name) -> const KernelTime* {
    for (const KernelTime& k : times)
      if (k.name == name) return &k;
    return nullptr;
  };
  // Once a step (or a sub-step, where the step is split).
  const KernelTime* sort = find("sort_keys");
  ASSERT_NE(sort, nullptr);
  EXPECT_GE(sort->launches, kSteps);
  for (const char* once : {"sort_scan", "sort_scatter", "sort_order", "count_neighbours", "scan_rows",
                           "fill_neighbours", "alpha"}) {
    const KernelTime* k = find(once);
    ASSERT_NE(k, nullptr) << once;
    EXPECT_EQ(k->launches, sort->launches) << once;
    EXPECT_GT(k->ms, 0.0) << once;
  }
  // The first iteration of a step takes rho from step 3's walk, the others walk; every iteration
  // run is launched (the batches also launch gated ones, which return at once).
  const KernelTime* first = find("lambda_from_density");
  const KernelTime* lambda = find("density_lambda");
  ASSERT_NE(first, nullptr);
  ASSERT_NE(lambda, nullptr);
  EXPECT_EQ(first->launches, sort->launches);
  EXPECT_GE(first->launches + lambda->launches, density_iterations);
  double sum = 0.0;
  for (const KernelTime& k : times) sum += k.ms;
  EXPECT_LT(sum, wall_ms) << "the kernels' times add up to more than the steps took";
}

TEST(Cuda, EscapingParticleIsReportedWithStepAndId) {
  REQUIRE_GPU();
  Scene scene = test::box_scene({1.2, 0.3, 0.8}, {0, 0, 0}, {0.45, 0.3, 0.48}, 0.015, "rdfpbf");
  scene.clamp_to_container = false;  // the clamp would stop it at the wall, sub-steps slow it down
  scene.time.max_courant = 0.0;
  InitialState st = sample_scene(scene);
  st.fluid_velocities[17] = glm::dvec3(400.0, 0.0, 0.0);
  Simulation sim(scene, test::make_gpu(scene, st));
  try {
    sim.step();
    FAIL() << "expected a SimulationError";
  } catch (const SimulationError& e) {
    EXPECT_NE(std::string(e.what()).find("particle 17"), std::string::npos) << e.what();
  }
}
// The density solver's trust region (cuda/physics/correction_bound.cuh) on a compressed start,
// with a bound small enough that it shortens many corrections in the first iteration: the GPU
// shortens the same ones as the CPU (up to corrections within rounding of the bound), moves the
// particles the same, and reports the same first particle.
TEST(Cuda, TrustRegionActsLikeTheCpuBackend) {
  REQUIRE_GPU();
  Scene scene = test::box_scene({0.6, 0.5, 0.5}, {0, 0, 0}, {0.6, 0.5, 0.5}, 0.025, "rdfpbf");
  scene.solver.max_correction = 0.02;
  const unsigned seed = static_cast<unsigned>(std::random_device{}());
  SCOPED_TRACE("seed " + std::to_string(seed));
  const InitialState st = test::random_compressed_state(scene, seed);
  auto cpu = test::make_cpu_backend(scene, st);
  auto gpu = test::make_gpu(scene, st);
  for (Backend* b : {static_cast<Backend*>(cpu.get()), gpu.get()}) {
    b->predict(0.005f);
    ASSERT_FALSE(b->build_neighbourhoods().found);
    b->compute_alpha(test::alpha_epsilon_of(scene));
    b->density_iteration(test::density_params_of(scene, 0.1f));
    b->update_velocities(0.005f);
    b->finish_step();
  }
  const BoundReport rc = cpu->take_bound_report(true), rg = gpu->take_bound_report(true);
  ASSERT_GT(rc.count, 100u) << "the bound should act on a compressed start";
  EXPECT_NEAR(static_cast<double>(rg.count), static_cast<double>(rc.count), 2.0 + 0.01 * rc.count);
  EXPECT_EQ(rg.id, rc.id);
  EXPECT_NEAR(rg.density_ratio, rc.density_ratio, 1e-5);
  EXPECT_EQ(rg.fluid_neighbours, rc.fluid_neighbours);
  EXPECT_EQ(rg.boundary_neighbours, rc.boundary_neighbours);
  const State c = by_id(state_of(*cpu)), g = by_id(state_of(*gpu));
  EXPECT_LT(max_rel(g.x, c.x), 1e-5) << "positions after the bounded iteration";
  EXPECT_EQ(cpu->take_bound_report(true).count, 0u) << "a report is taken once";
}

// The wind's noise: the GPU gives the CPU's bits exactly (cuda/physics/perlin_noise.cuh writes
// every float operation with round-to-nearest intrinsics on the device, so nothing is fused).
TEST(Cuda, PerlinNoiseEqualsTheCpuBitForBit) {
  REQUIRE_GPU();
  const unsigned seed = static_cast<unsigned>(std::random_device{}());
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937 rng(seed);
  std::vector<Vec3> points;
  for (float extent : {1.0f, 8.0f, 100.0f, 1e5f}) {
    std::uniform_real_distribution<float> u(-extent, extent);
    for (int k = 0; k < 250000; ++k) points.push_back(Vec3{u(rng), u(rng), u(rng)});
  }
  for (int i = -4; i <= 4; ++i)  // lattice points and their neighbours in float
    for (float d : {-1e-7f, 0.0f, 1e-7f}) points.push_back(Vec3{i + d, 0.5f - i, static_cast<float>(i) * 0.25f});
  for (uint32_t s : {0u, 1u, 99u, 4294967295u, static_cast<uint32_t>(rng())}) {
    const std::vector<float> gpu = perlin_noise_on_device(points, s);
    ASSERT_EQ(gpu.size(), points.size());
    std::size_t differ = 0, first = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      const float cpu = perlin_noise(points[i], s);
      if (std::memcmp(&cpu, &gpu[i], sizeof(float)) != 0 && differ++ == 0) first = i;
    }
    EXPECT_EQ(differ, 0u) << "noise seed " << s << ": " << differ << " of " << points.size()
                          << " differ, the first at (" << points[first].x << ", " << points[first].y << ", "
                          << points[first].z << ")";
  }
}

// The wind phase on identical inputs (x* = x, densities 1, the same velocities): the noise is the
// same bits, logf may differ by an ulp and nvcc may fuse the final v += Delta v, so the velocities
// agree to within 4 ulp of the larger of v and v + Delta v.
TEST(Cuda, WindPhaseMatchesTheCpuBackend) {
  REQUIRE_GPU();
  Scene scene = test::box_scene({0.6, 0.5, 0.5}, {0, 0, 0}, {0.6, 0.5, 0.5}, 0.025, "rdfpbf");
  scene.wind.enabled = true;
  scene.wind.velocity = glm::dvec3(-15.0, 0.0, -8.0);
  scene.wind.amplitude = 3.0;
  scene.wind.beta = 1.5;
  scene.wind.noise_scale = 0.13;
  const unsigned seed = static_cast<unsigned>(std::random_device{}());
  SCOPED_TRACE("seed " + std::to_string(seed));
  const InitialState st = test::random_compressed_state(scene, seed);
  auto cpu = test::make_cpu_backend(scene, st);
  auto gpu = test::make_gpu(scene, st);
  cpu->predict(0.0f);  // x* = x exactly on both
  gpu->predict(0.0f);
  ASSERT_FALSE(cpu->build_neighbourhoods().found);
  ASSERT_FALSE(gpu->build_neighbourhoods().found);
  const WindStep w = make_wind_step(scene, seed);
  const State before = by_id(state_of(*cpu));
  cpu->apply_wind(w);
  gpu->apply_wind(w);
  const State c = by_id(state_of(*cpu)), g = by_id(state_of(*gpu));
  double worst_ulps = 0.0;
  for (std::size_t i = 0; i < c.v.size(); ++i) {
    const float* a = &c.v[i].x;
    const float* b = &g.v[i].x;
    const float* v0 = &before.v[i].x;
    for (int k = 0; k < 3; ++k) {
      // Ulps of the sum's larger operand: where v + Delta v nearly cancels, an ulp of v is many
      // ulps of the small result (seen on an H200: 8 "ulps" of the result).
      const float mag = std::max({std::abs(a[k]), std::abs(v0[k]), 1e-3f});
      const float ulp = std::nextafter(mag, INFINITY) - mag;
      worst_ulps = std::max(worst_ulps, std::abs(static_cast<double>(a[k]) - b[k]) / ulp);
    }
  }
  EXPECT_LE(worst_ulps, 4.0);
  RecordProperty("wind_worst_ulps", std::to_string(worst_ulps));
}

TEST(Cuda, WindyDamBreakStaysWithinCompareToleranceOfTheReference) {
  REQUIRE_GPU();
  Scene scene = test::box_scene({1.0, 0.3, 0.8}, {0, 0, 0}, {0.36, 0.3, 0.42}, 0.015, "rdfpbf");
  scene.solver.viscosity = 1e-4;
  scene.wind.enabled = true;
  scene.wind.velocity = glm::dvec3(12.0, 0.0, 0.0);
  scene.wind.amplitude = 3.0;
  scene.wind.beta = 1.5;
  scene.wind.seed = 99;
  scene.wind.noise_scale = 0.2;
  scene.wind.pulse = WindPulse{WindPulseForm::seconds, 0.05, 0.02, 0, 0};
  const InitialState st = sample_scene(scene);
  Simulation sim(scene, test::make_gpu(scene, st));
  reference::ReferenceSolver ref(scene, st);
  const double tolerance = 0.05 * scene.particle_radius;  // dfpbf compare's default
  int windy = 0;
  for (int step = 0; step < 20; ++step) {
    windy += sim.step().wind;
    ref.step();
    const State s = state_of(sim.backend());
    double worst = 0.0;
    for (std::size_t k = 0; k < s.x.size(); ++k) {
      const glm::dvec3 d = glm::dvec3(s.x[k].x, s.x[k].y, s.x[k].z) - ref.positions()[s.id[k]];
      worst = std::max(worst, std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z));
    }
    ASSERT_LE(worst, tolerance) << "step " << step + 1;
  }
  EXPECT_EQ(windy, 8);
}
#else
TEST(Cuda, BuiltWithoutCuda) { GTEST_SKIP() << "this build has no CUDA parts"; }
#endif

}  // namespace
