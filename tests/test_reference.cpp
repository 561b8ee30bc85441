// Tests of the independent CPU reference (host/reference/) against properties that follow from
// docs/physics.md and the paper, not against numbers the reference itself produced: the viscosity,
// the stop criteria, and the bookkeeping of whole steps (Algorithm A4). The kernels, the density
// and divergence solvers, the boundary volumes and the moving boundary have files of their own
// (tests/test_reference_*.cpp).
#include "reference_test_support.h"

#include "engine/method_registry.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using namespace dfpbf::test::reference_tests;

// ---------------------------------------------------------------------------------------------
// Viscosity

TEST(ReferenceViscosity, UniformFlowUnchangedShearSmoothed) {
  Scene scene = make_scene("dfpbf", KernelKind::cubic);
  scene.solver.viscosity = 0.01;
  const int n = 8;
  const double s = scene.lattice_spacing();
  InitialState st = fluid_only(lattice(n, n, n, s));
  for (auto& v : st.fluid_velocities) v = glm::dvec3(0.3, -0.1, 0.2);
  {
    ReferenceSolver ref(scene, st);
    ref.set_dt(scene.time.dt);
    ref.find_neighbours();
    ref.density_iteration();
    ref.apply_viscosity();
    for (const auto& v : ref.velocities()) EXPECT_LT(glm::length(v - glm::dvec3(0.3, -0.1, 0.2)), 1e-14);
  }
  // Alternating layers in x: v = +-1 along y. Viscosity pulls every particle toward the mean.
  for (std::size_t i = 0; i < st.fluid_positions.size(); ++i) {
    const int layer = static_cast<int>(std::lround(st.fluid_positions[i].x / s));
    st.fluid_velocities[i] = glm::dvec3(0.0, (layer % 2 == 0) ? 1.0 : -1.0, 0.0);
  }
  ReferenceSolver ref(scene, st);
  ref.set_dt(scene.time.dt);
  ref.find_neighbours();
  ref.density_iteration();
  ref.apply_viscosity();
  for (std::size_t i = 0; i < st.fluid_positions.size(); ++i) {
    const double before = st.fluid_velocities[i].y;
    const double after = ref.velocities()[i].y;
    EXPECT_LT(std::abs(after), std::abs(before)) << i;
    EXPECT_GT(after * before, 0.0) << i;  // smoothed, not overshot, at this small nu dt
  }
  // nu = 0 skips the step entirely.
  scene.solver.viscosity = 0.0;
  ReferenceSolver still(scene, st);
  still.set_dt(scene.time.dt);
  still.find_neighbours();
  still.density_iteration();
  still.apply_viscosity();
  for (std::size_t i = 0; i < st.fluid_positions.size(); ++i)
    EXPECT_EQ(still.velocities()[i], st.fluid_velocities[i]);
}

// ---------------------------------------------------------------------------------------------
// The stop criteria are the means of the positive parts (steps 4.4 and 8.3), with dt in err^v.

TEST(ReferenceErrors, MeansOfPositiveParts) {
  const Scene scene = small_tank("rdfpbf");
  InitialState st = small_tank_state(scene);
  const glm::dvec3 c(0.15, 0.2, 0.2);
  for (std::size_t i = 0; i < st.fluid_positions.size(); ++i)
    st.fluid_velocities[i] = -1.0 * (st.fluid_positions[i] - c) + glm::dvec3(0.0, 0.0, -0.5);
  ReferenceSolver ref(scene, st);
  const double dt = 0.004;
  ref.set_dt(dt);
  ref.find_neighbours();
  ref.compute_alpha();
  const double err = ref.density_iteration();
  double sum = 0.0;
  for (double r : ref.densities()) sum += std::max(r - 1.0, 0.0);
  const double n = static_cast<double>(st.fluid_positions.size());
  EXPECT_GT(err, 0.0);  // where walls meet (edges, corners) they over-count a little
  EXPECT_NEAR(err, sum / n, 1e-15);
  for (std::size_t i = 0; i < ref.lambdas().size(); ++i) {
    if (ref.densities()[i] <= 1.0) {
      EXPECT_EQ(ref.lambdas()[i], 0.0) << i;
    } else {
      EXPECT_LT(ref.lambdas()[i], 0.0) << i;
    }
  }
  const double errv = ref.velocity_iteration();
  double sumv = 0.0;
  for (double cv : ref.divergence()) sumv += std::max(cv, 0.0);
  EXPECT_GT(errv, 0.0);
  EXPECT_NEAR(errv, dt * sumv / n, 1e-15);
  for (std::size_t i = 0; i < ref.lambdas().size(); ++i) {
    if (ref.divergence()[i] <= 0.0) {
      EXPECT_EQ(ref.lambdas()[i], 0.0) << i;
    } else {
      EXPECT_LT(ref.lambdas()[i], 0.0) << i;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Whole steps

// A lone particle has no neighbours: no correction, so one step is exactly the symplectic
// Euler of gravity (steps 1, 5, 9).
TEST(ReferenceStep, LoneParticleFallsFreely) {
  for (std::string m : {"pbf", "rdfpbf"}) {
    const Scene scene = make_scene(m, KernelKind::cubic);
    InitialState st = fluid_only({glm::dvec3(0.1, 0.2, 0.3)});
    st.fluid_velocities[0] = glm::dvec3(0.5, 0.0, 0.0);
    ReferenceSolver ref(scene, st);
    const double dt = scene.time.dt;
    const auto rep = ref.step();
    const glm::dvec3 v1 = glm::dvec3(0.5, 0.0, 0.0) + dt * scene.gravity;
    const glm::dvec3 x1 = glm::dvec3(0.1, 0.2, 0.3) + dt * v1;
    EXPECT_LT(glm::length(ref.velocities()[0] - v1), 1e-12);
    EXPECT_LT(glm::length(ref.positions()[0] - x1), 1e-14);
    EXPECT_DOUBLE_EQ(rep.dt, dt);
    EXPECT_EQ(rep.density_iterations, scene.solver.min_density_iterations);
    EXPECT_EQ(rep.density_error, 0.0);
    EXPECT_NEAR(rep.velocity_max, glm::length(v1), 1e-12);
    EXPECT_EQ(ref.step_index(), 1);
    EXPECT_DOUBLE_EQ(ref.time(), dt);
  }
}

TEST(ReferenceStep, DamBreakStepsReportConsistently) {
  for (std::string m : {"dfpbf", "rdfpbf"}) {
    const Scene scene = small_tank(m);
    ReferenceSolver ref(scene, small_tank_state(scene));
    for (int k = 1; k <= 10; ++k) {
      const auto rep = ref.step();
      EXPECT_EQ(ref.step_index(), k);
      EXPECT_GE(rep.density_iterations, scene.solver.min_density_iterations);
      EXPECT_LE(rep.density_iterations, scene.solver.max_density_iterations);
      // The loop stops early only when err met eta.
      if (rep.density_iterations < scene.solver.max_density_iterations) {
        EXPECT_LE(rep.density_error, scene.solver.density_error);
      }
      EXPECT_GT(rep.density_max, 1.0);  // someone at the walls is always a little compressed
      EXPECT_LT(rep.density_max, 1.1);
      EXPECT_GE(rep.velocity_iterations, scene.solver.min_velocity_iterations);
      EXPECT_LE(rep.velocity_iterations, scene.solver.max_velocity_iterations);
      EXPECT_TRUE(std::isfinite(rep.divergence_error));
      if (rep.velocity_iterations < scene.solver.max_velocity_iterations) {
        EXPECT_LE(rep.divergence_error, scene.solver.divergence_error);
      }
      double vmax = 0.0;
      for (const auto& v : ref.velocities()) vmax = std::max(vmax, glm::length(v));
      EXPECT_DOUBLE_EQ(rep.velocity_max, vmax);
    }
    EXPECT_NEAR(ref.time(), 10 * scene.time.dt, 1e-12);
  }
}

// PBF/RPBF: no divergence solver, so NaN and 0 velocity iterations; the density loop obeys the
// same rule. A resting block in free space without gravity, with Macklin's constraint-force
// mixing epsilon = 100: the equality constraint gives every under-dense particle a lambda, and
// with the default epsilon = 1e-6 a surface particle whose only neighbours sit near the edge
// of the support (tiny grad W) gets alpha ~ -1/epsilon and is thrown metres away within two
// steps. That is the method as specified, not the bookkeeping under test here.
// PBF and RPBF as the field runs them (C clamped at zero, alpha every iteration, the default
// epsilon of 1e-6 D0) on a block resting on the floor under gravity: no velocity solver, and every
// step meets eta within a few dozen iterations with the largest density under 1.03 rho0.
TEST(ReferenceStep, PbfReportsNoDivergenceAndMeetsEta) {
  for (std::string m : {"pbf", "rpbf"}) {
    Scene scene = small_tank(m);
    scene.solver.epsilon = dfpbf::builtin_methods().find(m)->defaults.epsilon;
    scene.solver.max_density_iterations = 100;
    ReferenceSolver ref(scene, small_tank_state(scene));
    for (int k = 1; k <= 20; ++k) {
      const auto rep = ref.step();
      EXPECT_EQ(rep.velocity_iterations, 0);
      EXPECT_TRUE(std::isnan(rep.divergence_error));
      EXPECT_LE(rep.density_iterations, 40) << m << " step " << k;
      EXPECT_LE(rep.density_error, scene.solver.density_error) << m << " step " << k;
      EXPECT_LE(rep.density_max, 1.03) << m << " step " << k;
    }
  }
}

// The fluid at the bottom of the tank rests on the boundary: with the container clamp off, the
// wall particles alone keep it from falling through (no particle below the floor or past a wall in
// any step), and its centre of mass falls far less than free fall would in the same time.
TEST(ReferenceStep, BoundaryHoldsTheFluid) {
  Scene scene = small_tank("rdfpbf");
  scene.clamp_to_container = false;
  const InitialState st = small_tank_state(scene);
  ReferenceSolver ref(scene, st);
  auto mean_z = [](const std::vector<glm::dvec3>& p) {
    double z = 0.0;
    for (const auto& q : p) z += q.z;
    return z / static_cast<double>(p.size());
  };
  const double z0 = mean_z(st.fluid_positions);
  const int steps = 40;
  for (int k = 0; k < steps; ++k) {
    ref.step();
    for (const auto& p : ref.positions())
      for (int a = 0; a < 3; ++a) {
        ASSERT_GT(p[a], scene.container.min[a]) << "step " << k + 1;
        ASSERT_LT(p[a], scene.container.max[a]) << "step " << k + 1;
      }
  }
  const double t = steps * scene.time.dt;
  const double free_fall = 0.5 * 9.81 * t * t;  // 0.196 m in 0.2 s, four times the bottom gap
  EXPECT_LT(z0 - mean_z(ref.positions()), 0.5 * free_fall);
}

TEST(ReferenceStep, CflTimeStep) {
  Scene scene = make_scene("dfpbf", KernelKind::cubic);
  scene.time.mode = dfpbf::TimeStepMode::cfl;
  scene.time.cfl_factor = 0.8;
  scene.time.dt = 0.005;
  scene.time.dt_min = 1e-4;
  scene.gravity = glm::dvec3(0.0);
  const double s = scene.lattice_spacing();
  {
    // At rest: dt = time.dt.
    ReferenceSolver ref(scene, fluid_only({glm::dvec3(0.0), glm::dvec3(1.0, 0.0, 0.0)}));
    EXPECT_DOUBLE_EQ(ref.step().dt, scene.time.dt);
  }
  {
    // vmax = 10 m/s: 0.8 * 0.4 * 0.05 / 10 = 0.0016, inside [dt_min, dt].
    InitialState st = fluid_only({glm::dvec3(0.0), glm::dvec3(1.0, 0.0, 0.0)});
    st.fluid_velocities[1] = glm::dvec3(0.0, 6.0, 8.0);
    ReferenceSolver ref(scene, st);
    const auto rep = ref.step();
    EXPECT_NEAR(rep.dt, 0.8 * 0.4 * s / 10.0, 1e-15);
    EXPECT_NEAR(ref.time(), rep.dt, 1e-15);
  }
  {
    // Very fast: clamped to dt_min. Slow: clamped to dt.
    InitialState st = fluid_only({glm::dvec3(0.0)});
    st.fluid_velocities[0] = glm::dvec3(0.0, 0.0, 1000.0);
    scene.container.max = glm::dvec3(100.0);
    ReferenceSolver fast(scene, st);
    EXPECT_DOUBLE_EQ(fast.step().dt, scene.time.dt_min);
    st.fluid_velocities[0] = glm::dvec3(0.01, 0.0, 0.0);
    ReferenceSolver slow(scene, st);
    EXPECT_DOUBLE_EQ(slow.step().dt, scene.time.dt);
  }
}

// The next step() throws std::runtime_error (`what`, for the failure message) whose message
// names every one of `parts`.
void expect_step_stops(ReferenceSolver& ref, const char* what, std::vector<std::string> parts) {
  try {
    ref.step();
    FAIL() << "expected " << what;
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    for (const std::string& part : parts) EXPECT_NE(msg.find(part), std::string::npos) << msg;
  }
}

TEST(ReferenceStep, EscapeStopsTheRunNamingStepAndParticle) {
  Scene scene = make_scene("rdfpbf", KernelKind::cubic);
  scene.container.min = glm::dvec3(0.0);
  scene.container.max = glm::dvec3(1.0);
  scene.gravity = glm::dvec3(0.0);
  scene.clamp_to_container = false;  // the collision response would hold the particle in
  // Particle 2 moves out through +x; one step at rest first so the step number is 2.
  InitialState st = fluid_only({glm::dvec3(0.5), glm::dvec3(0.2), glm::dvec3(1.05, 0.5, 0.5)});
  ReferenceSolver ref(scene, st);
  ref.step();  // 1.05 < 1 + h: still inside the grown container
  ref.velocities()[2] = glm::dvec3(20.0, 0.0, 0.0);
  expect_step_stops(ref, "an escape", {"step 2", "particle 2"});
}

TEST(ReferenceStep, NonFiniteStateStopsTheRun) {
  Scene scene = make_scene("pbf", KernelKind::cubic);
  InitialState st = fluid_only({glm::dvec3(0.0), glm::dvec3(0.5), glm::dvec3(-0.5)});
  st.fluid_velocities[1] = glm::dvec3(std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0);
  ReferenceSolver ref(scene, st);
  expect_step_stops(ref, "a NaN stop", {"step 1", "particle 1"});
}

}  // namespace
