// docs/architecture.md, "How to add a method", followed to the letter in a test: a trivial
// method (gravity only: no constraint at all) written as a TimeStepMethod over the shared
// phases, registered in a copy of the registry, run by the Simulation like any other. A block
// then falls freely, exactly as semi-implicit Euler says, until it meets the floor.
#include "engine/method_registry.h"
#include "engine/methods/step_phases.h"
#include "engine/simulation.h"
#include "engine_test_support.h"

#include <gtest/gtest.h>

#include <stdexcept>

using namespace dfpbf;

namespace {

// Step 1 of the guide: the method's file (here, in the test). Its phase order: predict (gravity),
// neighbour sets, velocities from positions, finish. No solver, so no stop rule.
class GravityOnlyMethod final : public TimeStepMethod {
 public:
  explicit GravityOnlyMethod(const Scene& scene) : solver_(scene.solver) {}
  void substep(SubstepContext& c) override {
    predict_and_find_neighbours(c);
    update_velocities(c, solver_);
    finish_substep(c);
  }

 private:
  SolverSettings solver_;
};

std::unique_ptr<TimeStepMethod> make_gravity_only_method(const Scene& scene) {
  return std::make_unique<GravityOnlyMethod>(scene);
}

// Step 2: one registry line (in method_registry.cpp for the engine's own methods; a tool or a
// test adds it to a copy of the registry).
MethodRegistry registry_with_gravity_only() {
  MethodRegistry r = builtin_methods();
  r.add({"gravity_only", "explicit gravity, no constraints (the guide's example)", {0.0, 0.01}, false,
         true, make_gravity_only_method});
  return r;
}

}  // namespace

TEST(AddAMethod, GravityOnlyFallsFreely) {
  const MethodRegistry methods = registry_with_gravity_only();
  Scene s = test::box_scene({0.3, 0.3, 1.0}, {0.0, 0.0, 0.6}, {0.3, 0.3, 0.8}, 0.025, "rdfpbf");
  s.solver.method = "gravity_only";
  s.time.max_courant = 0.0;  // no sub-steps, so that the step count is the formula's
  const InitialState st = sample_scene(s);
  Simulation sim(s, test::make_cpu_backend(s, st), methods);
  const int steps = 40;  // 0.2 s: a fall of 0.2 m, the block stays above the floor
  for (int k = 0; k < steps; ++k) {
    const StepReport r = sim.step();
    EXPECT_EQ(r.density_iterations, 0);
    EXPECT_EQ(r.velocity_iterations, 0);
  }
  std::vector<Vec3> x, v;
  std::vector<uint32_t> id;
  sim.backend().download(x, v, id);
  // Semi-implicit Euler: v_n = n g dt, z_n = z_0 + g dt^2 n (n + 1) / 2, to float rounding (each
  // step's v = (x* - x) / dt loses about an ulp of x over dt: 2e-5 m over the 40 steps).
  const double g = s.gravity.z, dt = s.time.dt;
  const double drop = g * dt * dt * steps * (steps + 1) / 2.0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    const glm::dvec3 x0 = st.fluid_positions[id[k]];
    ASSERT_NEAR(x[k].z, x0.z + drop, 1e-4) << "particle " << id[k];
    ASSERT_NEAR(x[k].x, x0.x, 1e-6);
    ASSERT_NEAR(v[k].z, g * dt * steps, 1e-3);
  }
}

TEST(AddAMethod, AMethodNotInTheRegistryIsRefusedByName) {
  Scene s = test::box_scene({0.3, 0.3, 0.3}, {0.0, 0.0, 0.0}, {0.3, 0.3, 0.1}, 0.025, "rdfpbf");
  s.solver.method = "gravity_only";
  const InitialState st = sample_scene(s);
  try {
    Simulation sim(s, test::make_cpu_backend(s, st));
    FAIL() << "the builtin registry has no gravity_only";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("gravity_only"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("rdfpbf"), std::string::npos) << "lists the known methods: " << e.what();
  }
  MethodRegistry r = registry_with_gravity_only();
  EXPECT_THROW(r.add({"gravity_only", "again", {0.0, 0.0}, false, true, make_gravity_only_method}), std::invalid_argument);
  EXPECT_THROW(r.add({"nameless", "no factory", {0.0, 0.0}, false, true, nullptr}), std::invalid_argument);
}
