// Sub-steps (docs/physics.md step 0) and the wind's Delta v scaled to the step (step 7): a step
// in which a particle would move more than time.max_courant spacings is split into equal
// sub-steps, the outputs still count whole steps, and the wind does the same per simulated second
// whether a step is split or not, or shortened by the CFL rule; the reference agrees.
#include "engine_test_support.h"
#include "reference/reference_solver.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace dfpbf;

namespace {

// A lone particle far from the walls, no gravity, a level wind without noise blowing every step:
// the wind is all that changes its velocity along x, by eq. (26) at its fixed height. A second
// particle, far away, moves fast along y and so sets the step's sub-steps (and the CFL step).
struct Pair {
  Scene scene;
  InitialState state;
};
Pair lone_pair(double fast) {
  Pair p;
  p.scene = test::box_scene({8.0, 8.0, 3.0}, {0.0, 0.0, 0.0}, {0.1, 0.1, 0.1}, 0.025, "rdfpbf");
  p.scene.gravity = glm::dvec3(0.0);
  p.scene.solver.viscosity = 0.0;
  WindSettings& w = p.scene.wind;
  w.enabled = true;
  w.velocity = glm::dvec3(-18.0, 0.0, 0.0);
  w.amplitude = 0.0;
  w.beta = 1.5;
  // Near the origin: v = (x* - x) / dt loses the float ulps of x against a displacement of a few
  // millimetres, 1e-4 of v at x = 4 m, eight times less at 0.5 m.
  p.state.fluid_positions = {glm::dvec3(0.5, 0.5, 1.5), glm::dvec3(1.0, 2.0, 1.5)};
  p.state.fluid_velocities = {glm::dvec3(0.0), glm::dvec3(0.0, fast, 0.0)};
  p.state.boundary_positions = sample_box_surface(p.scene.container, p.scene.particle_radius);
  return p;
}

double x_velocity_after(const Pair& p, int steps, StepReport* last = nullptr) {
  Simulation sim(p.scene, test::make_cpu_backend(p.scene, p.state));
  StepReport r;
  for (int k = 0; k < steps; ++k) r = sim.step();
  if (last) *last = r;
  std::vector<Vec3> x, v;
  std::vector<uint32_t> id;
  sim.backend().download(x, v, id);
  for (std::size_t k = 0; k < id.size(); ++k)
    if (id[k] == 0) return v[k].x;
  return NAN;
}

TEST(Substeps, AFastParticleSplitsTheStepIntoEqualSubsteps) {
  // 12 m/s at r = 0.025 moves 0.06 m = 1.2 spacings in 0.005 s: two sub-steps; 25 m/s: three.
  for (const auto& [fast, want] : {std::pair<double, int>{5.0, 1}, {12.0, 2}, {25.0, 3}}) {
    StepReport r;
    x_velocity_after(lone_pair(fast), 1, &r);
    EXPECT_EQ(r.substeps, want) << fast << " m/s";
    EXPECT_DOUBLE_EQ(r.dt, 0.005) << "the step the outputs count stays whole";
    EXPECT_NEAR(r.time, 0.005, 1e-15);
    EXPECT_GE(r.density_iterations, want) << "iterations are summed over the sub-steps";
  }
  Pair off = lone_pair(30.0);
  off.scene.time.max_courant = 0.0;
  StepReport r;
  x_velocity_after(off, 1, &r);
  EXPECT_EQ(r.substeps, 1) << "time.max_courant = 0 switches sub-steps off";
  Pair capped = lone_pair(1000.0);
  capped.scene.time.max_substeps = 4;
  x_velocity_after(capped, 1, &r);
  EXPECT_EQ(r.substeps, 4) << "at most time.max_substeps";
}

TEST(Substeps, TheWindDoesTheSamePerSecondHoweverTheStepIsSplit) {
  // 10 steps of 0.005 s: the calm particle's x velocity is 10 times A3's Delta v whether the steps
  // are whole (fast particle at 5 m/s) or split in three (25 m/s), to the float rounding of
  // v = (x* - x) / dt (about 1e-4 a sub-step here).
  const double whole = x_velocity_after(lone_pair(5.0), 10);
  const double split = x_velocity_after(lone_pair(25.0), 10);
  ASSERT_LT(whole, -1e-3) << "the wind should push it along -x";
  EXPECT_NEAR(split, whole, 3e-3 * std::abs(whole));
  // Without the scaling, three sub-steps would give three times the push.
  EXPECT_GT(std::abs(split), 0.9 * std::abs(whole));
  EXPECT_LT(std::abs(split), 1.1 * std::abs(whole));
}

TEST(Substeps, CflStepsScaleTheWindToTheirLength) {
  // The CFL step: 0.4 * 2r / 25 m/s = 0.0008 s; the wind over 0.05 s of such steps equals the
  // wind over 0.05 s of fixed 0.005 s steps (to the rounding of v = (x* - x) / dt over 63 steps
  // of 0.7 mm).
  Pair fixed = lone_pair(25.0);
  const double per_second_fixed = x_velocity_after(fixed, 10) / 0.05;
  Pair cfl = lone_pair(25.0);
  cfl.scene.time.mode = TimeStepMode::cfl;
  cfl.scene.time.duration = 0.05;
  Simulation sim(cfl.scene, test::make_cpu_backend(cfl.scene, cfl.state));
  while (!sim.done()) sim.step();
  std::vector<Vec3> x, v;
  std::vector<uint32_t> id;
  sim.backend().download(x, v, id);
  double vx = NAN;
  for (std::size_t k = 0; k < id.size(); ++k)
    if (id[k] == 0) vx = v[k].x;
  EXPECT_NEAR(vx / sim.time(), per_second_fixed, 5e-3 * std::abs(per_second_fixed));
  // Without the scaling, 63 CFL steps would each add a whole step's push: six times as much.
}

TEST(Substeps, TheReferenceSplitsAndScalesTheSame) {
  for (double fast : {5.0, 25.0}) {
    const Pair p = lone_pair(fast);
    reference::ReferenceSolver ref(p.scene, p.state);
    reference::ReferenceStepReport r;
    for (int k = 0; k < 10; ++k) r = ref.step();
    EXPECT_EQ(r.substeps, fast > 20 ? 3 : 1);
    EXPECT_TRUE(r.wind);
    EXPECT_NEAR(ref.velocities()[0].x, x_velocity_after(p, 10), 3e-3 * std::abs(ref.velocities()[0].x)) << fast;
  }
}

}  // namespace
