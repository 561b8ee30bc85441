// Checks over whole runs that several methods' tests share: the state by particle id, a column
// settled and restarted at rest that must stay at rest, and two backends' runs compared step by step.
#pragma once

#include "engine_test_support.h"
#include "random_scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

namespace dfpbf::test {

// The fluid's positions, index = the particle's id in the initial state.
inline std::vector<glm::dvec3> positions_by_id(Backend& b) {
  std::vector<Vec3> x, v;
  std::vector<uint32_t> id;
  b.download(x, v, id);
  std::vector<glm::dvec3> out(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) out[id[k]] = glm::dvec3(x[k].x, x[k].y, x[k].z);
  return out;
}

// The largest distance between the same particle in two states.
inline double largest_gap(const std::vector<glm::dvec3>& a, const std::vector<glm::dvec3>& b) {
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) worst = std::max(worst, glm::length(a[i] - b[i]));
  return worst;
}

// The scene run `steps` steps (as given: a settling run has strong viscosity), then restarted at
// rest: its positions, zero velocities, and the scene's boundary.
inline InitialState settled_at_rest(const Scene& s, int steps) {
  Simulation settle = make_simulation(s);
  for (int k = 0; k < steps; ++k) settle.step();
  InitialState st;
  st.fluid_positions = positions_by_id(settle.backend());
  st.fluid_velocities.assign(st.fluid_positions.size(), glm::dvec3(0.0));
  st.boundary_positions = sample_scene(s).boundary_positions;
  return st;
}

// A column filling its box's floor, of the given method and warm start. The cubic start lattice is
// not an equilibrium of a fluid held by density constraints alone (the free surface compacts, and
// layers next to walls and edges rearrange), so the column first settles with strong viscosity
// for 300 steps; it is then restarted at rest with the ordinary viscosity. What must hold from
// there, for 200 steps: no flow builds up (the mean speed stays at a few cm/s, against the
// 0.05 m/s that gravity adds in every step), the column does not sink or rise, no particle
// travels farther than three radii, and every step meets the density error eta. Returns the mean
// density iterations of those steps.
inline double expect_column_stays_at_rest(const std::string& method, double warm_start) {
  SCOPED_TRACE(method + ", warm start " + std::to_string(warm_start));
  Scene s = box_scene({0.5, 0.5, 0.7}, {0.0, 0.0, 0.0}, {0.5, 0.5, 0.4}, 0.025, method);
  s.solver.viscosity = 2e-2;
  const InitialState settled = settled_at_rest(s, 300);
  const auto mean_height = [](const std::vector<glm::dvec3>& x) {
    double z = 0.0;
    for (const auto& p : x) z += p.z;
    return z / static_cast<double>(x.size());
  };
  s.solver.viscosity = 1e-3;
  s.solver.warm_start = warm_start;
  Simulation sim(s, make_cpu_backend(s, settled));
  double worst_mean_speed = 0.0, iterations = 0.0;
  for (int step = 0; step < 200; ++step) {
    const StepReport r = sim.step();
    iterations += r.density_iterations;
    EXPECT_LE(r.density_error, s.solver.density_error) << "step " << r.step;
    EXPECT_LT(r.velocity_max, 0.3) << "step " << r.step;
    std::vector<Vec3> x, v;
    std::vector<uint32_t> id;
    sim.backend().download(x, v, id);
    double mean_speed = 0.0;
    for (const Vec3& u : v) mean_speed += length(u);
    worst_mean_speed = std::max(worst_mean_speed, mean_speed / static_cast<double>(v.size()));
  }
  EXPECT_LT(worst_mean_speed, 0.06);
  const std::vector<glm::dvec3> end = positions_by_id(sim.backend());
  EXPECT_NEAR(mean_height(end), mean_height(settled.fluid_positions), 0.1 * s.particle_radius);
  EXPECT_LT(largest_gap(end, settled.fluid_positions), 3.0 * s.particle_radius)
      << "particles of a resting column should not wander";
  return iterations / 200.0;
}

// Two simulations of one scene, stepped together: every step each particle within `tolerance` of
// itself in the other (e.g. the CUDA backend against the CPU backend).
inline void expect_runs_agree(Simulation& a, Simulation& b, int steps, double tolerance) {
  for (int k = 0; k < steps; ++k) {
    a.step();
    b.step();
    ASSERT_LE(largest_gap(positions_by_id(a.backend()), positions_by_id(b.backend())), tolerance)
        << "step " << k + 1;
  }
}

// The engine (float) against the reference (double) on random boxes, blocks and throws of seeds
// first..last, each position-based scene without dynamic bodies set up by `configure`: within
// dfpbf compare's 0.05 r for `steps` steps. Returns how many scenes ran.
inline int expect_random_scenes_follow_reference(const std::function<void(Scene&)>& configure, unsigned first,
                                                 unsigned last, int steps) {
  int ran = 0;
  for (unsigned seed = first; seed <= last; ++seed) {
    Scene s = random_scene(seed, RandomSceneLimits{100, 800, 0.03, 0.05});
    if (s.solver.method == "dfsph" || s.has_dynamic_bodies()) continue;
    configure(s);
    SCOPED_TRACE("seed " + std::to_string(seed) + ": " + describe_random_scene(s));
    const InitialState st = sample_scene(s);
    Simulation sim(s, make_cpu_backend(s, st));
    reference::ReferenceSolver ref(s, st);
    for (int k = 0; k < steps; ++k) {
      sim.step();
      ref.step();
      const double gap = largest_gap(positions_by_id(sim.backend()), ref.positions());
      EXPECT_LE(gap, 0.05 * s.particle_radius) << "step " << k + 1;
      if (gap > 0.05 * s.particle_radius) break;
    }
    ++ran;
  }
  return ran;
}

}  // namespace dfpbf::test
