// Tests of the reference's moving boundary (host/reference/): the boundary's velocity in the
// velocity constraint, C^v_i = sum_j V (v_i - v_j) . grad W_ij + sum_b V_b (v_i - v_b) . grad W_ib
// (docs/physics.md step 8.1 with v_b), and the force and torque the fluid exerts on the boundary
// (ReferenceSolver::boundary_force(), boundary_torque(): the reaction of the boundary terms of
// eqs. 12/13 and 20/21).
#include "reference_test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using namespace dfpbf::test::reference_tests;

// A tank whose fluid covers its floor: the 5 x 7 x 8 particles of small_tank_state in a
// 0.3 m x 0.4 m x 0.5 m box, one spacing from every wall but the free top.
Scene column_tank(std::string method) {
  Scene scene = small_tank(method);
  scene.container.max = glm::dvec3(0.3, 0.4, 0.5);
  return scene;
}

double fluid_mass(const Scene& scene, const ReferenceSolver& ref, const InitialState& st) {
  return scene.rest_density * ref.fluid_volume() * static_cast<double>(st.fluid_positions.size());
}

glm::dvec3 momentum(const Scene& scene, ReferenceSolver& ref) {
  glm::dvec3 p(0.0);
  for (const auto& v : ref.velocities()) p += scene.rest_density * ref.fluid_volume() * v;
  return p;
}

// ---------------------------------------------------------------------------------------------
// The force on the boundary

TEST(ReferenceBoundaryForce, ZeroBeforeAnyStepAndWithoutBoundaryNeighbours) {
  const Scene scene = column_tank("rdfpbf");
  InitialState st = small_tank_state(scene);
  ReferenceSolver ref(scene, st);
  EXPECT_EQ(ref.boundary_force(), glm::dvec3(0.0));
  EXPECT_EQ(ref.boundary_torque(), glm::dvec3(0.0));
  // A lone particle in the middle of the tank touches no wall.
  st.fluid_positions = {glm::dvec3(0.15, 0.2, 0.25)};
  st.fluid_velocities = {glm::dvec3(0.0)};
  ReferenceSolver lone(scene, st);
  lone.step();
  EXPECT_EQ(lone.boundary_force(), glm::dvec3(0.0));
  EXPECT_EQ(lone.boundary_torque(), glm::dvec3(0.0));
}

// A resting column: once it has settled (steps 101-200, 0.5-1 s) the container carries its
// weight, M g with M = N rho0 V, pressing straight down through the middle of the floor; the
// side walls' pushes cancel. Step to step the column still breathes by a few per cent.
TEST(ReferenceBoundaryForce, RestingColumnWeighsOnTheContainer) {
  for (std::string m : {"rdfpbf", "pbf"}) {
    const Scene scene = column_tank(m);
    const InitialState st = small_tank_state(scene);
    ReferenceSolver ref(scene, st);
    const glm::dvec3 weight = fluid_mass(scene, ref, st) * scene.gravity;
    glm::dvec3 force(0.0), torque(0.0), centre(0.0);
    double worst_vertical = 0.0, worst_horizontal = 0.0;
    const int settle = 100, window = 100;
    for (int k = 1; k <= settle + window; ++k) {
      ref.step();
      if (k <= settle) continue;
      const glm::dvec3 f = ref.boundary_force();
      force += f / double(window);
      torque += ref.boundary_torque() / double(window);
      for (const auto& p : ref.positions()) centre += p / double(window * ref.positions().size());
      worst_vertical = std::max(worst_vertical, std::abs(f.z / weight.z - 1.0));
      worst_horizontal = std::max(worst_horizontal, std::hypot(f.x, f.y) / std::abs(weight.z));
    }
    EXPECT_NEAR(force.z / weight.z, 1.0, 0.02) << m;
    EXPECT_LT(worst_vertical, 0.08) << m;
    EXPECT_LT(std::hypot(force.x, force.y), 0.005 * std::abs(weight.z)) << m;
    EXPECT_LT(worst_horizontal, 0.02) << m;
    // About the origin: the weight acting at the fluid's centre of mass.
    const glm::dvec3 expected = glm::cross(centre, weight);
    EXPECT_LT(glm::length(torque - expected), 0.01 * glm::length(expected)) << m;
  }
}

// The force is the reaction of everything the boundary did to the fluid, so with nothing else
// acting (no container clamp, no trust region, no viscosity, no wind) the fluid's momentum
// balances it in every step, sub-steps and warm start included: F = M g - dP/dt. A dam break,
// far from rest, with several sub-steps a step once it runs.
TEST(ReferenceBoundaryForce, IsTheFluidsMomentumBalance) {
  for (std::string m : {"rdfpbf", "pbf"}) {
    Scene scene = small_tank(m);
    scene.clamp_to_container = false;
    scene.solver.max_correction = 0.0;
    scene.solver.warm_start = 0.5;
    scene.time.max_courant = 0.2;
    const InitialState st = small_tank_state(scene);
    ReferenceSolver ref(scene, st);
    const glm::dvec3 weight = fluid_mass(scene, ref, st) * scene.gravity;
    int substepped = 0;
    for (int k = 1; k <= 40; ++k) {
      const glm::dvec3 p0 = momentum(scene, ref);
      const auto rep = ref.step();
      substepped += rep.substeps > 1;
      const glm::dvec3 balance = weight - (momentum(scene, ref) - p0) / rep.dt;
      EXPECT_LT(glm::length(ref.boundary_force() - balance), 1e-10 * glm::length(weight))
          << m << " step " << k;
    }
    EXPECT_GT(substepped, 10) << m;
    // The walls really pushed: the dam break's front hits the +x wall.
    EXPECT_GT(glm::length(ref.boundary_force() - weight), 0.05 * glm::length(weight)) << m;
  }
}

// ---------------------------------------------------------------------------------------------
// The boundary's velocity in C^v

struct WallCase {
  ReferenceSolver ref;
  std::vector<int> at_wall;  // fluid particles with a boundary neighbour
};

// The small tank with the given fluid velocities (a function of position) and one velocity for
// every boundary particle, its neighbour sets and alpha found and one velocity iteration run.
template <typename Field>
WallCase wall_case(Field fluid_velocity, glm::dvec3 boundary_velocity) {
  const Scene scene = small_tank("rdfpbf");
  InitialState st = small_tank_state(scene);
  for (std::size_t i = 0; i < st.fluid_positions.size(); ++i)
    st.fluid_velocities[i] = fluid_velocity(st.fluid_positions[i]);
  WallCase c{ReferenceSolver(scene, st), {}};
  EXPECT_EQ(c.ref.boundary_velocities().size(), st.boundary_positions.size());
  for (const auto& v : c.ref.boundary_velocities()) EXPECT_EQ(v, glm::dvec3(0.0));
  for (auto& v : c.ref.boundary_velocities()) v = boundary_velocity;
  c.ref.set_dt(scene.time.dt);
  c.ref.find_neighbours();
  c.ref.compute_alpha();
  c.ref.velocity_iteration();
  for (std::size_t i = 0; i < st.fluid_positions.size(); ++i)
    if (!c.ref.boundary_neighbours()[i].empty()) c.at_wall.push_back(static_cast<int>(i));
  return c;
}

// Galilean invariance: the same motion seen from a frame moving at U (every fluid particle and
// the boundary moving at U on top of it) has the same C^v, at the wall as inside; with the
// boundary term v_i . grad W_ib of a wall at rest it would not.
TEST(ReferenceBoundaryVelocity, CvIsGalileanInvariantAtTheWall) {
  const glm::dvec3 u(0.4, -0.3, 0.2);
  const auto rest = [](const glm::dvec3&) { return glm::dvec3(0.0); };
  const auto with_u = [&](const glm::dvec3&) { return u; };
  const WallCase still = wall_case(rest, glm::dvec3(0.0));
  const WallCase moving = wall_case(with_u, u);
  const WallCase old_rule = wall_case(with_u, glm::dvec3(0.0));  // the wall left at rest
  ASSERT_GT(still.at_wall.size(), 50u);
  double scale = 0.0, differs = 0.0;
  for (int i : still.at_wall) {
    EXPECT_EQ(still.ref.divergence()[i], 0.0) << i;
    EXPECT_NEAR(moving.ref.divergence()[i], still.ref.divergence()[i], 1e-12) << i;
    differs = std::max(differs, std::abs(old_rule.ref.divergence()[i]));
  }
  EXPECT_GT(differs, 1.0);  // ~ |u| / h: the frame would matter with v_b = 0
  // A converging field: C^v is not zero, and adding U to fluid and wall leaves it unchanged.
  const auto converging = [](const glm::dvec3& x) { return -1.5 * (x - glm::dvec3(0.15, 0.2, 0.2)); };
  const auto converging_u = [&](const glm::dvec3& x) { return converging(x) + u; };
  const WallCase a = wall_case(converging, glm::dvec3(0.0));
  const WallCase b = wall_case(converging_u, u);
  for (int i : a.at_wall) scale = std::max(scale, std::abs(a.ref.divergence()[i]));
  ASSERT_GT(scale, 1.0);
  for (int i : a.at_wall)
    EXPECT_NEAR(b.ref.divergence()[i], a.ref.divergence()[i], 1e-12 * scale) << i;
}

// A wall moving into resting fluid compresses the particles next to it exactly as the fluid
// moving into the resting wall does (only v_i - v_b counts); moving away, it expands them.
TEST(ReferenceBoundaryVelocity, WallMovingAgainstTheFluidGivesCv) {
  const double w = 0.5;
  const auto rest = [](const glm::dvec3&) { return glm::dvec3(0.0); };
  const auto falling = [&](const glm::dvec3&) { return glm::dvec3(0.0, 0.0, -w); };
  WallCase rising_wall = wall_case(rest, glm::dvec3(0.0, 0.0, w));
  const WallCase falling_fluid = wall_case(falling, glm::dvec3(0.0));
  const WallCase sinking_wall = wall_case(rest, glm::dvec3(0.0, 0.0, -w));
  // The bottom layer in the middle of the floor (z = s, away from the side walls).
  const Scene scene = small_tank("rdfpbf");
  const double s = scene.lattice_spacing();
  const int floor_particle = lattice_index(2, 3, 0, 5, 7);
  const glm::dvec3 p = rising_wall.ref.positions()[floor_particle];
  ASSERT_NEAR(p.z, s, 1e-12);
  ASSERT_FALSE(rising_wall.ref.boundary_neighbours()[floor_particle].empty());
  const double cv = rising_wall.ref.divergence()[floor_particle];
  EXPECT_GT(cv, 1.0);
  EXPECT_LT(rising_wall.ref.lambdas()[floor_particle], 0.0);  // the solver will push it up
  EXPECT_NEAR(falling_fluid.ref.divergence()[floor_particle], cv, 1e-12 * cv);
  EXPECT_NEAR(sinking_wall.ref.divergence()[floor_particle], -cv, 1e-12 * cv);
  EXPECT_EQ(sinking_wall.ref.lambdas()[floor_particle], 0.0);  // expansion: no correction
}

TEST(ReferenceBoundaryVelocity, OneVelocityABoundaryParticle) {
  const Scene scene = small_tank("rdfpbf");
  ReferenceSolver ref(scene, small_tank_state(scene));
  ref.boundary_velocities().pop_back();
  ref.find_neighbours();
  ref.compute_alpha();
  EXPECT_THROW(ref.velocity_iteration(), std::logic_error);
}

}  // namespace
