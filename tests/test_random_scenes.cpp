// Scenes nobody tuned for (tests/random_scene.h), each run 60 steps at the paper's fixed
// dt = 0.005 s and 60 with the CFL step: none may fail (NaN, a particle out of the box), the
// largest density stays <= 1.05 rho0, and in a closed box without wind the mechanical energy
// never grows by more than kEnergySlack. A failing case prints its seed and the scene.
//
// Environment (the GPU machine's runs, bench/RESULTS.md):
//   DFPBF_RANDOM_SCENES=N             how many scenes (default 200; the long mode: 1000 or more)
//   DFPBF_RANDOM_SCENES_SEED=S        the first seed (default 1); scene k has seed S + k
//   DFPBF_RANDOM_SCENES_PARTICLES=A:B fluid particles a scene (default 100:2000)
//   DFPBF_RANDOM_SCENES_BACKEND=cpu|cuda  (default cpu; cuda reports skipped without a GPU)
//   DFPBF_RANDOM_SCENES_STEPS=N       steps a run (default 60)
//   DFPBF_RANDOM_SCENES_WARM=T        every position-based scene warm started with theta T
//   DFPBF_RANDOM_SCENES_CHEBYSHEV=1   every position-based scene without dynamic bodies accelerated
//                                     (=wang: without the restart)
#include "engine/backend_factory.h"
#include "engine/simulation.h"
#include "mechanical_energy.h"
#include "random_scene.h"

#if defined(DFPBF_HAVE_CUDA)
#include "engine/device_query.h"
#endif

#include <gtest/gtest.h>
#include <omp.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

using namespace dfpbf;

namespace {

// Allowed growth of kinetic + potential energy, per particle and per unit mass, in units of
// |g| s (the energy of lifting the particle by one lattice spacing). The solvers only remove
// energy (the density solver's corrections are taken out of the velocity, the clamp stops
// particles at walls, viscosity damps), but a resting block settles by a fraction of a spacing
// and float rounding adds noise; a compressed start or an exploding step gains whole spacings.
constexpr double kEnergySlack = 0.02;
constexpr double kMaxDensity = 1.05;

long env_long(const char* name, long fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::strtol(v, nullptr, 10) : fallback;
}

struct Outcome {
  bool ok = true;
  std::string why;
  double max_density = 0.0;
  double energy_gain = 0.0;  // largest E(t) - E(0), in units of N |g| s
  long steps = 0;
};

Outcome run_scene(const Scene& scene, const std::string& backend, int steps) {
  Outcome out;
  const InitialState initial = sample_scene(scene);
  BackendChoice choice = make_backend(backend, scene, initial);
  Simulation sim(scene, std::move(choice.backend));
  const double unit = static_cast<double>(initial.fluid_positions.size()) * glm::length(scene.gravity) *
                      scene.lattice_spacing();
  const double e0 = test::mechanical_energy(sim.backend(), scene);
  for (int k = 0; k < steps; ++k) {
    StepReport r;
    try {
      r = sim.step();
    } catch (const std::exception& e) {
      out.ok = false;
      out.why = e.what();
      return out;
    }
    ++out.steps;
    out.max_density = std::max(out.max_density, r.density_max);
    if (!(r.density_max <= kMaxDensity)) {
      out.ok = false;
      out.why = "step " + std::to_string(r.step) + ": largest density " + std::to_string(r.density_max) + " rho0";
      return out;
    }
    if (!scene.wind.enabled) {
      const double gain = (test::mechanical_energy(sim.backend(), scene) - e0) / unit;
      out.energy_gain = std::max(out.energy_gain, gain);
      if (gain > kEnergySlack) {
        out.ok = false;
        out.why = "step " + std::to_string(r.step) + ": energy grew by " + std::to_string(gain) +
                  " |g| s a particle (allowed " + std::to_string(kEnergySlack) + ")";
        return out;
      }
    }
  }
  return out;
}

TEST(RandomScenes, RunWithoutFailureOrEnergyGain) {
  const std::string backend = std::getenv("DFPBF_RANDOM_SCENES_BACKEND") ? std::getenv("DFPBF_RANDOM_SCENES_BACKEND") : "cpu";
  if (backend == "cuda") {
#if defined(DFPBF_HAVE_CUDA)
    if (query_gpus().devices.empty()) GTEST_SKIP() << "no usable GPU for DFPBF_RANDOM_SCENES_BACKEND=cuda";
#else
    GTEST_SKIP() << "this build has no CUDA parts (DFPBF_RANDOM_SCENES_BACKEND=cuda)";
#endif
  }
  const long count = env_long("DFPBF_RANDOM_SCENES", 200);
  const unsigned first = static_cast<unsigned>(env_long("DFPBF_RANDOM_SCENES_SEED", 1));
  const int steps = static_cast<int>(env_long("DFPBF_RANDOM_SCENES_STEPS", 60));
  test::RandomSceneLimits lim;
  if (const char* p = std::getenv("DFPBF_RANDOM_SCENES_PARTICLES")) {
    unsigned long a = 0, b = 0;
    ASSERT_EQ(std::sscanf(p, "%lu:%lu", &a, &b), 2) << "DFPBF_RANDOM_SCENES_PARTICLES=" << p << ": expected A:B";
    lim.min_particles = a;
    lim.max_particles = b;
  }
  // Scenes of a few hundred to 2k particles: OpenMP's fork and join costs more than the loops it
  // splits (measured: 2 threads twice as slow as 1 on 2 cores), and runs repeat bit for bit
  // whatever the number of threads.
  const int threads = omp_get_max_threads();
  if (backend == "cpu") omp_set_num_threads(1);
  const auto start = std::chrono::steady_clock::now();
  long failures = 0, particles = 0, fewest = -1, most = 0;
  double worst_density = 0.0, worst_gain = 0.0;
  for (long k = 0; k < count; ++k) {
    const unsigned seed = first + static_cast<unsigned>(k);
    Scene scene = test::random_scene(seed, lim);
    // DFPBF_RANDOM_SCENES_WARM=theta: every position-based scene warm-started (DFSPH has its own).
    if (const char* w = std::getenv("DFPBF_RANDOM_SCENES_WARM"); w && scene.solver.method != "dfsph")
      scene.solver.warm_start = std::strtod(w, nullptr);
    // DFPBF_RANDOM_SCENES_CHEBYSHEV=1: every position-based scene without dynamic bodies accelerated.
    if (const char* c = std::getenv("DFPBF_RANDOM_SCENES_CHEBYSHEV");
        c && scene.solver.method != "dfsph" && !scene.has_dynamic_bodies()) {
      const std::string how = c;
      ASSERT_TRUE(how == "1" || how == "wang") << "DFPBF_RANDOM_SCENES_CHEBYSHEV=" << how << ": expected 1 or wang";
      scene.solver.acceleration = "chebyshev";
      scene.solver.chebyshev_restart = how == "1";
    }
    // DFPBF_RANDOM_SCENES_COARSE=S: every position-based scene without dynamic bodies with the
    // coarse correction (S > 1: with S sweeps).
    if (const char* c = std::getenv("DFPBF_RANDOM_SCENES_COARSE");
        c && scene.solver.method != "dfsph" && !scene.has_dynamic_bodies()) {
      scene.solver.coarse_correction = true;
      if (std::atoi(c) > 1) scene.solver.coarse_sweeps = std::atoi(c);
    }
    const long n = static_cast<long>(test::sampled_fluid(scene));
    particles += n;
    fewest = fewest < 0 ? n : std::min(fewest, n);
    most = std::max(most, n);
    for (const TimeStepMode mode : {TimeStepMode::fixed, TimeStepMode::cfl}) {
      scene.time.mode = mode;
      const Outcome o = run_scene(scene, backend, steps);
      worst_density = std::max(worst_density, o.max_density);
      worst_gain = std::max(worst_gain, o.energy_gain);
      if (!o.ok) {
        ++failures;
        ADD_FAILURE() << "seed " << seed << " (" << to_string(mode) << " dt, rerun with DFPBF_RANDOM_SCENES_SEED="
                      << seed << " DFPBF_RANDOM_SCENES=1): " << o.why << "\n  " << test::describe_random_scene(scene);
      }
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  omp_set_num_threads(threads);
  std::printf("random scenes (%s): %ld scenes of %ld to %ld fluid particles (%ld on average), 2 x %d steps each, "
              "%ld runs failed; largest density %.4f rho0, largest energy gain %.4f |g| s a particle; %.1f s\n",
              backend.c_str(), count, fewest, most, count > 0 ? particles / count : 0, steps, failures, worst_density,
              worst_gain, seconds);
}

}  // namespace
