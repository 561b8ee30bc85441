// One body's trajectory three ways (issue 17): the CPU backend against the independent reference,
// and the GPU backend against the CPU backend, for a cube dropped into a small pool, through the
// fall, the splash and the first bobbing.
#include "body_test_support.h"
#include "cuda_test_support.h"
#include "engine_test_support.h"

#include "engine/rigid_bodies.h"

#include <gtest/gtest.h>
#include <glm/glm.hpp>

#include <vector>

namespace dfpbf {
namespace {

constexpr int kSteps = 60;

Scene drop_scene() {
  nlohmann::json body = {{"name", "cube"}, {"mesh", "meshes/box.obj"}, {"position", {0.3, 0.3, 0.33}},
                         {"scale", 0.15}, {"dynamic", true}, {"density", 600}, {"velocity", {0.0, 0.0, -0.5}},
                         {"angular_velocity", {0.0, 1.0, 0.0}}};
  return test::parse_in_scenes(test::pool_with_body(0.6, 0.6, 0.25, 0.025, body));
}

struct Track {
  std::vector<glm::dvec3> centre, velocity;
};

Track engine_track(Simulation& sim) {
  Track t;
  for (int n = 0; n < kSteps; ++n) {
    sim.step();
    t.centre.push_back(sim.bodies()->state(0).centre);
    t.velocity.push_back(sim.bodies()->state(0).velocity);
  }
  return t;
}

// The cube's centre within `tol` m at every step; returns the largest gap.
double largest_gap(const Track& a, const Track& b) {
  double gap = 0.0;
  for (std::size_t n = 0; n < a.centre.size(); ++n) gap = std::max(gap, glm::length(a.centre[n] - b.centre[n]));
  return gap;
}

// The reference reads the fluid's force at each iteration's positions, the engine at the
// sub-step's last (docs/physics.md, forces on bodies), and the engine works in float: the two
// agree to a few percent of the force, which over 0.3 s is well under a tenth of a radius.
TEST(BodyTrajectories, CpuBackendFollowsTheReference) {
  const Scene s = drop_scene();
  const InitialState st = sample_scene(s);
  Simulation sim = test::make_simulation(s);
  const Track engine = engine_track(sim);
  reference::ReferenceSolver ref(s, st);
  Track r;
  for (int n = 0; n < kSteps; ++n) {
    ref.step();
    r.centre.push_back(ref.bodies()[0].centre);
    r.velocity.push_back(ref.bodies()[0].velocity);
  }
  // It fell into the water and was slowed there: the fluid's force did something.
  EXPECT_LT(engine.centre.back().z, engine.centre.front().z - 0.02);
  EXPECT_GT(engine.velocity.back().z, -0.5 - kSteps * s.time.dt * 9.81 + 0.5);
  EXPECT_LT(largest_gap(engine, r), 0.1 * s.particle_radius);
}

#if defined(DFPBF_HAVE_CUDA)
TEST(BodyTrajectories, GpuBackendFollowsTheCpuBackend) {
  REQUIRE_GPU();
  const Scene s = drop_scene();
  const InitialState st = sample_scene(s);
  Simulation cpu = test::make_simulation(s);
  Simulation gpu(s, test::make_gpu(s, st));
  gpu.attach_bodies(st);
  const Track a = engine_track(cpu), b = engine_track(gpu);
  EXPECT_LT(largest_gap(a, b), 0.05 * s.particle_radius);
  // And the GPU's run repeats bit for bit.
  Simulation again(s, test::make_gpu(s, st));
  again.attach_bodies(st);
  const Track c = engine_track(again);
  for (int n = 0; n < kSteps; ++n) ASSERT_EQ(b.centre[n], c.centre[n]) << "step " << n + 1;
}
#else
TEST(BodyTrajectories, GpuBackendFollowsTheCpuBackend) { GTEST_SKIP() << "this build has no CUDA parts"; }
#endif

}  // namespace
}  // namespace dfpbf
