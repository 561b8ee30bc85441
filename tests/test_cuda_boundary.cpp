// The CUDA backend's boundary set against the CPU backend's: the fluid's force on each body and
// a boundary whose velocity the velocity solver sees. Skipped where no GPU is usable.
#include "engine/boundary_set.h"
#include "engine/simulation.h"
#include "engine_test_support.h"

#if defined(DFPBF_HAVE_CUDA)
#include "cuda_test_support.h"
#include "engine/cuda_backend.h"
#endif

#include <gtest/gtest.h>

#include <cmath>

using namespace dfpbf;

namespace {

#if defined(DFPBF_HAVE_CUDA)
Scene resting_column() {
  Scene s = test::box_scene({0.32, 0.32, 0.5}, {0.0, 0.0, 0.0}, {0.32, 0.32, 0.3}, 0.02, "rdfpbf");
  s.solver.viscosity = 1e-4;
  return s;
}

// Two bodies: the floor (1) and the walls and lid (0).
BoundaryInput floor_and_walls(const InitialState& st) {
  BoundaryInput b{test::to_vec3s(st.boundary_positions), {}, {}, {}};
  b.body.resize(b.x.size());
  for (std::size_t k = 0; k < b.x.size(); ++k) b.body[k] = b.x[k].z < 0.01f ? 1u : 0u;
  return b;
}

std::unique_ptr<Backend> collecting(const Scene& s, const InitialState& st, bool gpu) {
  EngineConfig c = make_engine_config(s);
  c.collect_body_forces = true;
  const FluidState fluid{test::to_vec3s(st.fluid_positions), {}};
  const BoundarySet boundary = prepare_boundary(c, floor_and_walls(st));
  if (gpu) return make_cuda_backend(c, fluid, boundary, cuda_tuning_from_environment(), 0);
  return std::make_unique<CpuBackend>(c, fluid, boundary);
}

class UniformBoundaryVelocity final : public BoundaryMotion {
 public:
  bool update(double, double, const std::vector<BodyForce>&, BoundaryInput& b) override {
    b.v.assign(b.x.size(), Vec3{0.3f, 0.0f, 0.1f});
    return true;
  }
};

TEST(Cuda, BodyForcesMatchTheCpuBackend) {
  REQUIRE_GPU();
  Scene s = resting_column();
  // Fixed iteration counts: a step's impulse sums every iteration's multipliers, and the two
  // backends' errors, reduced in different orders, may stop a solve one iteration apart where
  // the error lies at eta (measured: 0.85 % of the floor's torque at step 4).
  s.solver.min_density_iterations = s.solver.max_density_iterations = 6;
  s.solver.min_velocity_iterations = s.solver.max_velocity_iterations = 2;
  const InitialState st = sample_scene(s);
  Simulation gpu(s, collecting(s, st, true));
  Simulation cpu(s, collecting(s, st, false));
  const double weight = static_cast<double>(st.fluid_positions.size()) * make_engine_config(s).particle_mass * 9.81;
  // nvcc's fused multiply-adds put the two runs a rounding apart, and the states drift apart
  // step by step: the column, not converged with 6 iterations, swings between 0.1 and 1.7 times
  // its weight on the floor, and a drift of its phase shows as percents of a step's force
  // (measured on an H200: 0.28 % at step 8, 1.5 % at step 11). So: the first steps to 0.2 % of
  // the weight, the mean of 20 steps to 1 %; torques (about the origin) to those times the
  // longest lever in the box, its diagonal.
  const double lever = std::sqrt(0.32 * 0.32 + 0.32 * 0.32 + 0.5 * 0.5);
  const int steps = 20, first_steps = 3;
  BodyForce mean_gpu[2], mean_cpu[2];
  for (int step = 0; step < steps; ++step) {
    gpu.step();
    cpu.step();
    ASSERT_EQ(gpu.body_forces().size(), 2u);
    ASSERT_EQ(cpu.body_forces().size(), 2u);
    for (int body = 0; body < 2; ++body)
      for (int a = 0; a < 3; ++a) {
        const BodyForce &g = gpu.body_forces()[body], &c = cpu.body_forces()[body];
        mean_gpu[body].force[a] += g.force[a] / steps, mean_gpu[body].torque[a] += g.torque[a] / steps;
        mean_cpu[body].force[a] += c.force[a] / steps, mean_cpu[body].torque[a] += c.torque[a] / steps;
        if (step >= first_steps) continue;
        ASSERT_NEAR(g.force[a], c.force[a], 2e-3 * weight) << "step " << step + 1 << ", body " << body << ", axis " << a;
        ASSERT_NEAR(g.torque[a], c.torque[a], 2e-3 * weight * lever) << "step " << step + 1 << ", body " << body;
      }
  }
  for (int body = 0; body < 2; ++body)
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(mean_gpu[body].force[a], mean_cpu[body].force[a], 1e-2 * weight) << "body " << body << ", axis " << a;
      EXPECT_NEAR(mean_gpu[body].torque[a], mean_cpu[body].torque[a], 1e-2 * weight * lever) << "body " << body;
    }
}

TEST(Cuda, MovingBoundaryMatchesTheCpuBackend) {
  REQUIRE_GPU();
  const Scene s = resting_column();
  const InitialState st = sample_scene(s);
  Simulation gpu(s, test::make_gpu(s, st));
  Simulation cpu(s, test::make_cpu_backend(s, st));
  for (Simulation* sim : {&gpu, &cpu})
    sim->set_boundary_motion(std::make_unique<UniformBoundaryVelocity>(),
                             BoundaryInput{test::to_vec3s(st.boundary_positions), {}, {}, {}});
  for (int step = 0; step < 5; ++step) {
    gpu.step();
    cpu.step();
  }
  std::vector<Vec3> xg, vg, xc, vc;
  std::vector<uint32_t> ig, ic;
  gpu.backend().download(xg, vg, ig);
  cpu.backend().download(xc, vc, ic);
  ASSERT_EQ(xg.size(), xc.size());
  std::vector<Vec3> by_id(xc.size());
  for (std::size_t k = 0; k < xc.size(); ++k) by_id[ic[k]] = vc[k];
  double worst = 0.0, mean_vx = 0.0;
  for (std::size_t k = 0; k < xg.size(); ++k) {
    worst = std::max(worst, static_cast<double>(length(vg[k] - by_id[ig[k]])));
    mean_vx += vg[k].x / static_cast<double>(xg.size());
  }
  EXPECT_GT(mean_vx, 1e-3) << "the moving walls drag the water";
  EXPECT_LT(worst, 1e-3) << "m/s";
}
#else
TEST(Cuda, BoundaryBuiltWithoutCuda) { GTEST_SKIP() << "this build has no CUDA parts"; }
#endif

}  // namespace
