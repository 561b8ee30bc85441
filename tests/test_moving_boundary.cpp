// The boundary set (engine/boundary_set.h): prepared once for both backends, moved by an update
// hook, its velocities seen by the velocity solver, and the fluid's force on each body
// collected as the reaction of the solvers' boundary terms (cuda/physics/boundary_reaction.cuh).
#include "engine/boundary_set.h"
#include "engine/simulation.h"
#include "engine_test_support.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace dfpbf;

namespace {

// A column of water resting on the floor of a closed box, symmetric in x and y (the lattice
// lies one spacing from every wall): about 350 particles.
Scene resting_column() {
  Scene s = test::box_scene({0.32, 0.32, 0.5}, {0.0, 0.0, 0.0}, {0.32, 0.32, 0.3}, 0.02, "rdfpbf");
  s.solver.viscosity = 1e-4;
  return s;
}

std::unique_ptr<CpuBackend> backend_collecting_forces(const Scene& s, const InitialState& st) {
  EngineConfig c = make_engine_config(s);
  c.collect_body_forces = true;
  return std::make_unique<CpuBackend>(c, FluidState{test::to_vec3s(st.fluid_positions), {}},
                                      prepare_boundary(c, BoundaryInput{test::to_vec3s(st.boundary_positions), {}, {}, {}}));
}

double mean_x_velocity(Backend& b) {
  std::vector<Vec3> x, v;
  std::vector<uint32_t> id;
  b.download(x, v, id);
  double sum = 0.0;
  for (const Vec3& u : v) sum += u.x;
  return v.empty() ? 0.0 : sum / static_cast<double>(v.size());
}

// Gives every boundary particle the same velocity, without moving it: a wall sliding in its own
// plane (the floor) or moving through the fluid (the side walls), as far as the velocity solver
// can tell.
class UniformBoundaryVelocity final : public BoundaryMotion {
 public:
  explicit UniformBoundaryVelocity(Vec3 u) : u_(u) {}
  bool update(double, double, const std::vector<BodyForce>&, BoundaryInput& b) override {
    b.v.assign(b.x.size(), u_);
    ++calls;
    return true;
  }
  int calls = 0;

 private:
  Vec3 u_;
};

// Reports a move without changing anything: the set is prepared again from the same input.
class StandStill final : public BoundaryMotion {
 public:
  bool update(double, double, const std::vector<BodyForce>&, BoundaryInput&) override { return true; }
};

}  // namespace

// Momentum: once the column rests, the impulse the boundary gives the fluid each step balances
// gravity, so the fluid's force on the container is its weight, straight down.
TEST(MovingBoundary, FluidPressesOnTheContainerWithItsWeight) {
  const Scene s = resting_column();
  const InitialState st = sample_scene(s);
  Simulation sim(s, backend_collecting_forces(s, st));
  const EngineConfig c = make_engine_config(s);
  const double weight = static_cast<double>(st.fluid_positions.size()) * c.particle_mass * 9.81;
  double fz = 0.0, fx = 0.0, fy = 0.0;
  const int settle = 40, measured = 40;
  for (int k = 0; k < settle + measured; ++k) {
    sim.step();
    ASSERT_EQ(sim.body_forces().size(), 1u);
    if (k < settle) continue;
    const BodyForce& f = sim.body_forces()[0];
    fx += f.force[0] / measured, fy += f.force[1] / measured, fz += f.force[2] / measured;
  }
  EXPECT_NEAR(fz, -weight, 0.03 * weight) << "weight " << weight << " N";
  RecordProperty("force_over_weight", std::to_string(-fz / weight));
  EXPECT_LT(std::abs(fx), 0.01 * weight);
  EXPECT_LT(std::abs(fy), 0.01 * weight);
}

// Without collection nothing is kept and nothing costs: the backends report no bodies.
TEST(MovingBoundary, ForcesAreCollectedOnlyWhenAskedFor) {
  const Scene s = resting_column();
  Simulation sim = test::make_simulation(s);
  sim.step();
  EXPECT_TRUE(sim.body_forces().empty());
}

// The velocity solver sees the boundary's velocity: a container whose particles all move along
// x drags the resting fluid along x in the first step (v_ib = v_i - v_b in C^v, eq. 14), where a
// resting container leaves it at rest.
TEST(MovingBoundary, VelocitySolverSeesTheBoundaryVelocity) {
  const Scene s = resting_column();
  const InitialState st = sample_scene(s);
  Simulation moving = test::make_simulation(s);
  auto hook = std::make_unique<UniformBoundaryVelocity>(Vec3{0.5f, 0.0f, 0.0f});
  UniformBoundaryVelocity* seen = hook.get();
  moving.set_boundary_motion(std::move(hook), BoundaryInput{test::to_vec3s(st.boundary_positions), {}, {}, {}});
  Simulation resting = test::make_simulation(s);
  moving.step();
  resting.step();
  EXPECT_EQ(seen->calls, 1);
  EXPECT_GT(mean_x_velocity(moving.backend()), 1e-3);
  EXPECT_LT(std::abs(mean_x_velocity(resting.backend())), 1e-6);
}

// The hook's set is prepared by the same code as the first one: preparing the same boundary
// again changes no bit of the run.
TEST(MovingBoundary, PreparingTheSameBoundaryAgainChangesNothing) {
  Scene s = test::box_scene({0.6, 0.3, 0.5}, {0.0, 0.0, 0.0}, {0.25, 0.3, 0.35}, 0.0125, "rdfpbf");
  const InitialState st = sample_scene(s);
  Simulation again = test::make_simulation(s);
  again.set_boundary_motion(std::make_unique<StandStill>(), BoundaryInput{test::to_vec3s(st.boundary_positions), {}, {}, {}});
  Simulation once = test::make_simulation(s);
  for (int k = 0; k < 10; ++k) {
    again.step();
    once.step();
  }
  std::vector<Vec3> xa, va, xo, vo;
  std::vector<uint32_t> ia, io;
  again.backend().download(xa, va, ia);
  once.backend().download(xo, vo, io);
  ASSERT_EQ(xa.size(), xo.size());
  EXPECT_EQ(ia, io);
  for (std::size_t k = 0; k < xa.size(); ++k) {
    ASSERT_EQ(xa[k].x, xo[k].x);
    ASSERT_EQ(xa[k].y, xo[k].y);
    ASSERT_EQ(xa[k].z, xo[k].z);
  }
}

// Body ids: particles of two bodies, each with its own impulse; their sum is the impulse of the
// same particles, with the same volumes (a body's volumes count its own particles only, so the
// split set is weighed once and the one-body set takes its volumes), counted as one body.
TEST(MovingBoundary, EachBodyGetsItsOwnShare) {
  const Scene s = resting_column();
  const InitialState st = sample_scene(s);
  EngineConfig c = make_engine_config(s);
  c.collect_body_forces = true;
  BoundaryInput split{test::to_vec3s(st.boundary_positions), {}, {}, {}};
  split.body.resize(split.x.size());
  for (std::size_t k = 0; k < split.x.size(); ++k) split.body[k] = split.x[k].z < 0.01f ? 1u : 0u;  // the floor
  const BoundarySet two = prepare_boundary(c, split);
  ASSERT_EQ(two.body_count, 2u);
  BoundarySet one = two;
  one.body.assign(one.body.size(), 0u);
  one.body_count = 1;
  Simulation sim2(s, std::make_unique<CpuBackend>(c, FluidState{test::to_vec3s(st.fluid_positions), {}}, two));
  Simulation sim1(s, std::make_unique<CpuBackend>(c, FluidState{test::to_vec3s(st.fluid_positions), {}}, one));
  for (int k = 0; k < 10; ++k) {
    sim2.step();
    sim1.step();
  }
  ASSERT_EQ(sim2.body_forces().size(), 2u);
  const double floor_z = sim2.body_forces()[1].force[2], walls_z = sim2.body_forces()[0].force[2];
  EXPECT_LT(floor_z, 0.0) << "the water presses on the floor";
  EXPECT_GT(std::abs(floor_z), 5.0 * std::abs(walls_z)) << "mostly on the floor";
  for (int a = 0; a < 3; ++a) {
    const double sum = sim2.body_forces()[0].force[a] + sim2.body_forces()[1].force[a];
    EXPECT_NEAR(sum, sim1.body_forces()[0].force[a], 1e-3 * std::abs(sim1.body_forces()[0].force[2]) + 1e-9);
  }
}
