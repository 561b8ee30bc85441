// The wind field (section 3, Algorithm A3, eqs. 22-26; docs/physics.md, "Wind") on the CPU
// backend and in the reference: one particle's kick against a hand computation, the pulse windows
// of the two schedule forms against Algorithm A3 run literally, and whole runs: wind off changes
// nothing, momentum along the wind grows only inside pulses, seeds repeat and differ, the
// surface-only option, and the engine against the reference.
#include "engine/wind_schedule.h"
#include "engine_test_support.h"
#include "reference/reference_solver.h"
#include "reference/reference_wind.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstring>
#include <set>

using namespace dfpbf;

namespace {

constexpr double kPi = 3.14159265358979323846;

// The wind of Figure 9's scenes, blowing every step unless a test sets pulses.
WindSettings paper_wind(glm::dvec3 velocity) {
  WindSettings w;
  w.enabled = true;
  w.velocity = velocity;
  w.amplitude = 3.0;
  w.beta = 1.5;
  w.seed = 99;
  return w;
}

// V = 1 / sum_k W(x_k) over the cubic lattice of spacing 2r, cubic spline, h = 4r (docs/physics.md).
double lattice_volume_by_hand(double r) {
  const double h = 4.0 * r, s = 2.0 * r, sigma = 8.0 / (kPi * h * h * h);
  double sum = 0.0;
  for (int i = -3; i <= 3; ++i)
    for (int j = -3; j <= 3; ++j)
      for (int k = -3; k <= 3; ++k) {
        const double q = std::sqrt(double(i * i + j * j + k * k)) * s / h;
        sum += q <= 0.5 ? sigma * (6 * q * q * q - 6 * q * q + 1) : q <= 1.0 ? 2 * sigma * std::pow(1 - q, 3) : 0.0;
      }
  return 1.0 / sum;
}

// A lone particle at rest, far from the walls and without gravity: its density ratio is V W(0),
// and the wind is the only thing that moves it.
struct LoneParticle {
  Scene scene;
  InitialState state;
};
LoneParticle lone_particle(glm::dvec3 x, WindSettings wind) {
  LoneParticle p;
  p.scene = test::box_scene({4.0, 3.0, 2.0}, {0.0, 0.0, 0.0}, {0.1, 0.1, 0.1}, 0.025, "rdfpbf");
  p.scene.gravity = glm::dvec3(0.0);
  p.scene.wind = wind;
  p.state.fluid_positions = {x};
  p.state.fluid_velocities = {glm::dvec3(0.0)};
  p.state.boundary_positions = sample_box_surface(p.scene.container, p.scene.particle_radius);
  return p;
}

// eqs. (22)-(26) with the paper's constants written out: kappa = 0.41, z0 = 0.01, h_ref = 10 m,
// rho_air = 1.293, and the noise values given.
glm::dvec3 kick_by_hand(const WindSettings& w, glm::dvec3 noise, double z, double density_ratio) {
  const glm::dvec3 v_ref = w.velocity + w.amplitude * noise;            // (22), (23)
  const glm::dvec3 v_star = 0.41 * v_ref / std::log((10.0 + 0.01) / 0.01);  // (25)
  const glm::dvec3 dv = v_star / 0.41 * std::log((z + 0.01) / 0.01);    // (24)
  return 1.5 * 1.293 / (density_ratio * 1000.0) * dv;                    // (26)
}

glm::dvec3 to_d(Vec3 v) { return glm::dvec3(v.x, v.y, v.z); }

void expect_close(glm::dvec3 got, glm::dvec3 want, double rel, const char* what) {
  const double scale = std::sqrt(want.x * want.x + want.y * want.y + want.z * want.z);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(got[k], want[k], rel * scale) << what << ", component " << k;
}

TEST(WindField, OneParticleAtRestGetsTheHandComputedKick) {
  // The point and seeds of tools/perlin_reference_values.py's table: noise(P, 99), (P, 100), (P, 98).
  const glm::dvec3 x(2.71875, 1.4140625, 0.5703125);
  const glm::dvec3 noise(0.04632257821734697, -0.36531490078996365, -0.03812731434107468);
  const WindSettings wind = paper_wind({-18.0, 0.0, -0.5});
  const LoneParticle p = lone_particle(x, wind);
  const double r = p.scene.particle_radius, h = 4 * r;
  const double ratio = lattice_volume_by_hand(r) * 8.0 / (kPi * h * h * h);  // V W(0)
  const glm::dvec3 want = kick_by_hand(wind, noise, x.z, ratio);
  ASSERT_GT(std::abs(want.x), 1e-3);

  // The engine's phases one by one, the wind with the step's draw.
  auto eng = test::make_cpu_backend(p.scene, p.state);
  eng->predict(0.005f);
  ASSERT_FALSE(eng->build_neighbourhoods().found);
  eng->compute_alpha(test::alpha_epsilon_of(p.scene));
  eng->density_iteration(test::density_params_of(p.scene, 0.1f));
  EXPECT_NEAR(eng->densities()[0], ratio, 1e-6 * ratio);
  eng->update_velocities(0.005f);
  eng->apply_wind(make_wind_step(p.scene, 99u));
  expect_close(to_d(eng->velocities()[0]), want, 2e-6, "engine phase");

  // A whole step of the driver: the first step draws seed s + 3 * 0 and blows.
  Simulation sim(p.scene, test::make_cpu_backend(p.scene, p.state));
  const StepReport rep = sim.step();
  EXPECT_TRUE(rep.wind);
  std::vector<Vec3> xs, vs;
  std::vector<uint32_t> ids;
  sim.backend().download(xs, vs, ids);
  expect_close(to_d(vs[0]), want, 2e-6, "engine step");

  // The reference, in double.
  reference::ReferenceSolver ref(p.scene, p.state);
  ref.step();
  expect_close(ref.velocities()[0], want, 1e-12, "reference step");
}

TEST(WindField, AtANoiseLatticePointOnlyTheSteadyWindActs) {
  // Noise cells of 0.5 m: (1, 1.5, 1.5) m is a lattice point, where the noise is 0 (eq. 22).
  WindSettings wind = paper_wind({-15.0, 0.0, -8.0});
  wind.noise_scale = 0.5;
  const glm::dvec3 x(1.0, 1.5, 1.5);
  const LoneParticle p = lone_particle(x, wind);
  const double r = p.scene.particle_radius, h = 4 * r;
  const glm::dvec3 want = kick_by_hand(wind, glm::dvec3(0.0), x.z, lattice_volume_by_hand(r) * 8.0 / (kPi * h * h * h));
  Simulation sim(p.scene, test::make_cpu_backend(p.scene, p.state));
  sim.step();
  std::vector<Vec3> xs, vs;
  std::vector<uint32_t> ids;
  sim.backend().download(xs, vs, ids);
  expect_close(to_d(vs[0]), want, 2e-6, "engine");
  reference::ReferenceSolver ref(p.scene, p.state);
  ref.step();
  expect_close(ref.velocities()[0], want, 1e-12, "reference");
}

TEST(WindField, NoKickAtOrBelowTheBottom) {
  // z_i is clamped at 0 (docs/physics.md): ln((0 + z0) / z0) = 0.
  WindSettings wind = paper_wind({-18.0, 0.0, -0.5});
  wind.bottom = 1.0;
  const LoneParticle p = lone_particle({2.0, 1.5, 0.75}, wind);
  Simulation sim(p.scene, test::make_cpu_backend(p.scene, p.state));
  sim.step();
  std::vector<Vec3> xs, vs;
  std::vector<uint32_t> ids;
  sim.backend().download(xs, vs, ids);
  EXPECT_EQ(vs[0].x, 0.0f);
  EXPECT_EQ(vs[0].y, 0.0f);
  EXPECT_EQ(vs[0].z, 0.0f);
}

// ---------------------------------------------------------------------------------------------
// Pulse windows.

// Algorithm A3 lines 1-3 and 9 exactly as printed: the wind blows in calls where
// period_count % period == 1.
std::vector<bool> algorithm_a3_literally(int period, int pulse_width, long steps) {
  std::vector<bool> on;
  long step = 0, period_count = 0;
  for (long n = 0; n < steps; ++n) {
    if (step % pulse_width == 0) period_count += 1;
    on.push_back(period_count % period == 1);
    step += 1;
  }
  return on;
}

TEST(WindSchedule, SecondsAndStepFormsGiveTheSameWindowsAsAlgorithmA3) {
  struct Case {
    double dt, period_s, width_s;
    int a3_period, a3_pulse_width;
  };
  // Figure 9's 6 s / 0.75 s at 0.005 s (A3: 8 widths of 150 steps), and two others.
  for (const Case c : {Case{0.005, 6.0, 0.75, 8, 150}, Case{0.01, 1.0, 0.25, 4, 25}, Case{0.004, 0.9, 0.3, 3, 75}}) {
    SCOPED_TRACE("dt " + std::to_string(c.dt) + ", T " + std::to_string(c.period_s));
    const WindPulse seconds{WindPulseForm::seconds, c.period_s, c.width_s, 0, 0};
    const WindPulse steps{WindPulseForm::steps, 0.0, 0.0, c.a3_period, c.a3_pulse_width};
    WindSettings ws = paper_wind({1, 0, 0}), wa = ws;
    ws.pulse = seconds;
    wa.pulse = steps;
    ws.noise_redraw = wa.noise_redraw = WindNoiseRedraw::pulse;
    reference::PulseCounter ref_seconds(ws), ref_steps(wa);
    const long n_steps = 3 * static_cast<long>(c.a3_period) * c.a3_pulse_width + 17;
    const std::vector<bool> a3 = algorithm_a3_literally(c.a3_period, c.a3_pulse_width, n_steps);
    double t = 0.0;  // summed step by step, as the driver does, rounding and all
    long windy = 0;
    for (long n = 0; n < n_steps; ++n) {
      const bool s = wind_blows(seconds, n, t, c.dt);
      ASSERT_EQ(s, static_cast<bool>(a3[n])) << "seconds form, step " << n;
      ASSERT_EQ(wind_blows(steps, n, t, c.dt), static_cast<bool>(a3[n])) << "steps form, step " << n;
      const auto rs = ref_seconds.step(t, c.dt), ra = ref_steps.step(t, c.dt);
      ASSERT_EQ(rs.on, static_cast<bool>(a3[n])) << "reference, seconds form, step " << n;
      ASSERT_EQ(ra.on, static_cast<bool>(a3[n])) << "reference, steps form, step " << n;
      // Noise drawn anew every pulse: the same draw in both forms, engine and reference.
      const uint32_t seed = wind_draw_seed(ws.seed, wind_noise_draw(ws, n, t, c.dt));
      ASSERT_EQ(seed, wind_draw_seed(wa.seed, wind_noise_draw(wa, n, t, c.dt))) << "step " << n;
      if (s) {
        ASSERT_EQ(seed, rs.seed) << "step " << n;
        ASSERT_EQ(seed, ra.seed) << "step " << n;
        ASSERT_EQ(seed, ws.seed + 3u * static_cast<uint32_t>(n / (c.a3_period * c.a3_pulse_width))) << "step " << n;
      }
      windy += s;
      t += c.dt;
    }
    EXPECT_EQ(windy, 3L * c.a3_pulse_width + std::min<long>(17, c.a3_pulse_width));
  }
}

TEST(WindSchedule, AlgorithmA3PeriodOneBlowsAlways) {
  // Read literally, period_count % 1 == 1 never holds; docs/physics.md reads a period of one
  // pulse width as "always", like a seconds-form width equal to its period.
  const WindPulse steps{WindPulseForm::steps, 0.0, 0.0, 1, 10};
  const WindPulse seconds{WindPulseForm::seconds, 0.5, 0.5, 0, 0};
  double t = 0.0;
  for (long n = 0; n < 300; ++n, t += 0.005) {
    EXPECT_TRUE(wind_blows(steps, n, t, 0.005)) << n;
    EXPECT_TRUE(wind_blows(seconds, n, t, 0.005)) << n;
  }
}

TEST(WindSchedule, EveryDrawHasItsOwnSeeds) {
  // Draw k uses s + 3k; its components s + 3k, s + 3k + 1, s + 3k - 1 never repeat another draw's.
  WindSettings w = paper_wind({1, 0, 0});
  w.seed = 4294967290u;  // near the top: the seeds wrap modulo 2^32
  std::set<uint32_t> used;
  for (long n = 0; n < 1000; ++n) {
    const uint32_t s = wind_draw_seed(w.seed, wind_noise_draw(w, n, 0.005 * n, 0.005));
    for (uint32_t c : {s, s + 1u, s - 1u}) EXPECT_TRUE(used.insert(c).second) << "step " << n;
  }
  w.noise_redraw = WindNoiseRedraw::never;
  EXPECT_EQ(wind_draw_seed(w.seed, wind_noise_draw(w, 500, 2.5, 0.005)), w.seed);
}

// ---------------------------------------------------------------------------------------------
// Whole runs on the CPU backend.

// A dam break against the x = 0 wall, about 1.4k particles, with the wind blowing along +x.
Scene windy_dam_break() {
  Scene s = test::box_scene({1.0, 0.3, 0.8}, {0.0, 0.0, 0.0}, {0.36, 0.3, 0.42}, 0.015, "rdfpbf");
  s.solver.viscosity = 1e-4;
  s.wind = paper_wind({12.0, 0.0, 0.0});
  s.wind.noise_scale = 0.2;
  s.wind.pulse = WindPulse{WindPulseForm::seconds, 0.05, 0.02, 0, 0};
  return s;
}

struct RunResult {
  std::vector<Vec3> x, v;
  std::vector<StepReport> reports;
};
RunResult run(const Scene& s, const InitialState& st, int steps) {
  Simulation sim(s, test::make_cpu_backend(s, st));
  RunResult r;
  for (int k = 0; k < steps; ++k) r.reports.push_back(sim.step());
  std::vector<uint32_t> id;
  std::vector<Vec3> x, v;
  sim.backend().download(x, v, id);
  r.x.resize(x.size());
  r.v.resize(v.size());
  for (std::size_t k = 0; k < x.size(); ++k) {
    r.x[id[k]] = x[k];
    r.v[id[k]] = v[k];
  }
  return r;
}
RunResult run(const Scene& s, int steps) { return run(s, sample_scene(s), steps); }

bool same_bits(const RunResult& a, const RunResult& b) {
  return a.x.size() == b.x.size() && std::memcmp(a.x.data(), b.x.data(), a.x.size() * sizeof(Vec3)) == 0 &&
         std::memcmp(a.v.data(), b.v.data(), a.v.size() * sizeof(Vec3)) == 0;
}

TEST(WindRuns, WindOffIsBitIdenticalToNoWind) {
  Scene off = windy_dam_break();
  off.wind.enabled = false;
  Scene none = windy_dam_break();
  none.wind = WindSettings{};
  const RunResult a = run(off, 40), b = run(none, 40);
  EXPECT_TRUE(same_bits(a, b));
  for (const StepReport& r : a.reports) EXPECT_FALSE(r.wind);
  // And the wind does change the run when it is on.
  EXPECT_FALSE(same_bits(run(windy_dam_break(), 40), b));
}

TEST(WindRuns, MomentumAlongTheWindGrowsOnlyInsidePulseWindows) {
  // A floating block without gravity, far from every wall: the solvers' pair corrections conserve
  // momentum, so the mean velocity along the wind changes only where the wind blows.
  Scene s = test::box_scene({1.2, 1.0, 1.0}, {0.35, 0.35, 0.35}, {0.65, 0.65, 0.65}, 0.02, "rdfpbf");
  s.gravity = glm::dvec3(0.0);
  s.wind = paper_wind({10.0, 0.0, 0.0});
  s.wind.amplitude = 1.0;
  s.wind.noise_scale = 0.1;
  s.wind.pulse = WindPulse{WindPulseForm::steps, 0.0, 0.0, 4, 5};  // 5 windy steps, then 15 calm
  Simulation sim = test::make_simulation(s);
  const auto mean_vx = [&sim] {
    std::vector<Vec3> x, v;
    std::vector<uint32_t> id;
    sim.backend().download(x, v, id);
    double m = 0.0;
    for (const Vec3& u : v) m += u.x;
    return m / static_cast<double>(v.size());
  };
  double before = mean_vx();
  int windy = 0;
  for (int n = 0; n < 45; ++n) {
    const StepReport r = sim.step();
    const double after = mean_vx();
    const bool window = (n % 20) < 5;
    ASSERT_EQ(r.wind, window) << "step " << n;
    if (window) {
      EXPECT_GT(after - before, 1e-3) << "windy step " << n;
      ++windy;
    } else {
      EXPECT_NEAR(after, before, 2e-6) << "calm step " << n;
    }
    before = after;
  }
  EXPECT_EQ(windy, 15);
}

TEST(WindRuns, SameSeedRepeatsBitForBitDifferentSeedsDiffer) {
  Scene s = windy_dam_break();
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const RunResult a = run(s, 30);
  omp_set_num_threads(3);
  const RunResult b = run(s, 30);
  omp_set_num_threads(threads);
  EXPECT_TRUE(same_bits(a, b)) << "same seed, 1 and 3 threads";
  s.wind.seed += 1;
  EXPECT_FALSE(same_bits(a, run(s, 30))) << "seed + 1";
}

TEST(WindRuns, StepsAndSecondsFormsGiveTheSameRun) {
  // 4 windy steps in every 12: 0.02 s of every 0.06 s at 0.005 s, or A3's 3 widths of 4 steps.
  Scene seconds = windy_dam_break();
  Scene steps = seconds;
  seconds.wind.pulse = WindPulse{WindPulseForm::seconds, 0.06, 0.02, 0, 0};
  steps.wind.pulse = WindPulse{WindPulseForm::steps, 0.0, 0.0, 3, 4};
  for (WindNoiseRedraw redraw : {WindNoiseRedraw::step, WindNoiseRedraw::pulse}) {
    seconds.wind.noise_redraw = steps.wind.noise_redraw = redraw;
    SCOPED_TRACE(to_string(redraw));
    const RunResult a = run(seconds, 36), b = run(steps, 36);
    EXPECT_TRUE(same_bits(a, b));
    for (std::size_t k = 0; k < a.reports.size(); ++k) EXPECT_EQ(a.reports[k].wind, (k % 12) < 4) << k;
  }
}

TEST(WindRuns, SurfaceOnlyWindSparesTheInterior) {
  // A resting block filling the floor of its box; after the density solve, only particles whose
  // density ratio is below the threshold (the top layer) get a kick.
  Scene s = test::box_scene({0.4, 0.4, 0.6}, {0.0, 0.0, 0.0}, {0.4, 0.4, 0.3}, 0.025, "rdfpbf");
  s.wind = paper_wind({-18.0, 0.0, -0.5});
  s.wind.acts_on = WindTarget::surface;
  auto eng = test::make_cpu_backend(s, sample_scene(s));
  eng->predict(0.005f);
  ASSERT_FALSE(eng->build_neighbourhoods().found);
  eng->compute_alpha(test::alpha_epsilon_of(s));
  eng->density_iteration(test::density_params_of(s, 0.1f));
  eng->update_velocities(0.005f);
  const std::vector<Vec3> before = eng->velocities();
  eng->apply_wind(make_wind_step(s, 7u));
  int kicked = 0, top_layer = 0;
  float top = 0.0f;
  for (const Vec3& p : eng->predicted_positions()) top = std::max(top, p.z);
  for (std::size_t i = 0; i < before.size(); ++i) {
    const bool moved = std::memcmp(&before[i], &eng->velocities()[i], sizeof(Vec3)) != 0;
    const bool surface = eng->densities()[i] < 0.9f;
    EXPECT_EQ(moved, surface) << "particle " << eng->ids()[i] << ", density ratio " << eng->densities()[i];
    kicked += moved;
    top_layer += eng->predicted_positions()[i].z > top - 0.5f * 0.05f;
  }
  // The block is 7 x 7 x 5 particles: the test picks its top layer of 49 and nothing else.
  EXPECT_EQ(top_layer, 49);
  EXPECT_EQ(kicked, 49);
}

// ---------------------------------------------------------------------------------------------
// The engine against the reference.

TEST(WindVsReference, WindPhaseMatchesOnRandomInputs) {
  Scene scene = test::box_scene({0.6, 0.5, 0.5}, {0.0, 0.0, 0.0}, {0.6, 0.5, 0.5}, 0.025, "rdfpbf");
  scene.wind = paper_wind({-15.0, 0.0, -8.0});
  scene.wind.noise_scale = 0.13;  // several noise cells across the box
  scene.wind.bottom = 0.1;        // some particles below the bottom
  const unsigned seed = static_cast<unsigned>(std::random_device{}());
  SCOPED_TRACE("seed " + std::to_string(seed));
  const InitialState st = test::random_compressed_state(scene, seed);
  const std::size_t n = st.fluid_positions.size();
  auto eng = test::make_cpu_backend(scene, st);
  reference::ReferenceSolver ref(scene, st);
  const float dt = 0.005f;
  ref.set_dt(dt);
  test::give_both_the_same_prediction(*eng, ref, dt);
  ASSERT_FALSE(eng->build_neighbourhoods().found);
  ref.find_neighbours();
  eng->compute_alpha(test::alpha_epsilon_of(scene));
  ref.compute_alpha();
  eng->density_iteration(test::density_params_of(scene, 0.1f));
  ref.density_iteration();
  eng->update_velocities(dt);
  const auto& ids = eng->ids();
  // Same positions and velocities for both from here on.
  for (std::size_t k = 0; k < n; ++k) {
    ref.predicted_positions()[ids[k]] = to_d(eng->predicted_positions()[k]);
    ref.velocities()[ids[k]] = to_d(eng->velocities()[k]);
  }
  const std::vector<Vec3> before = eng->velocities();
  const std::vector<glm::dvec3> ref_before = ref.velocities();
  const uint32_t draw = 12345u;
  eng->apply_wind(make_wind_step(scene, draw));
  ref.apply_wind(draw);
  double num = 0.0, den = 0.0;
  int below = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const glm::dvec3 de = to_d(eng->velocities()[k] - before[k]);
    const glm::dvec3 dr = ref.velocities()[ids[k]] - ref_before[ids[k]];
    const glm::dvec3 d = de - dr;
    num = std::max(num, std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z));
    den = std::max(den, std::sqrt(dr.x * dr.x + dr.y * dr.y + dr.z * dr.z));
    below += eng->predicted_positions()[k].z < 0.1f;
  }
  EXPECT_GT(below, 0);
  EXPECT_GT(den, 0.01);
  // The densities agree to 1e-5 (test_engine_vs_reference.cpp); the wind adds float roundings.
  EXPECT_LT(num / den, 2e-5);
}

TEST(WindVsReference, WindyDamBreakStaysWithinCompareTolerance) {
  const Scene scene = windy_dam_break();
  const InitialState st = sample_scene(scene);
  Simulation sim(scene, test::make_cpu_backend(scene, st));
  reference::ReferenceSolver ref(scene, st);
  const double tolerance = 0.05 * scene.particle_radius;  // dfpbf compare's default
  int windy = 0;
  for (int step = 0; step < 20; ++step) {
    windy += sim.step().wind;
    ref.step();
    std::vector<Vec3> x, v;
    std::vector<uint32_t> id;
    sim.backend().download(x, v, id);
    double worst = 0.0;
    for (std::size_t k = 0; k < x.size(); ++k) {
      const glm::dvec3 d = to_d(x[k]) - ref.positions()[id[k]];
      worst = std::max(worst, std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z));
    }
    ASSERT_LE(worst, tolerance) << "step " << step + 1;
  }
  EXPECT_EQ(windy, 8);
}

}  // namespace
