// Shared set-up for the engine tests: scenes built in code, random particle sets, and the
// engine's CPU backend made from them.
#pragma once

#include "engine/backend_factory.h"
#include "engine/cpu_backend.h"
#include "engine/methods/step_phases.h"
#include "engine/point_conversion.h"
#include "engine/simulation.h"
#include "reference/reference_methods.h"
#include "reference/reference_solver.h"
#include "scene/sampling.h"
#include "scene/scene.h"

#include <glm/vec3.hpp>

#include <memory>
#include <random>
#include <vector>

namespace dfpbf::test {

// A closed box with one fluid block, every solver setting at its documented default.
inline Scene box_scene(glm::dvec3 box_max, glm::dvec3 block_min, glm::dvec3 block_max, double r, std::string method) {
  Scene s;
  s.name = "test";
  s.source_path = "<test>";
  s.particle_radius = r;
  s.container.min = glm::dvec3(0.0);
  s.container.max = box_max;
  s.fluid_blocks.push_back(FluidBlock{Box{block_min, block_max}, glm::dvec3(0.0)});
  s.solver.method = method;
  s.solver.omega = builtin_methods().find(method)->defaults.omega;
  s.time.dt = 0.005;
  return s;
}

using dfpbf::to_vec3s;

inline std::vector<glm::dvec3> to_dvec3s(const std::vector<Vec3>& in) {
  std::vector<glm::dvec3> out(in.size());
  for (std::size_t i = 0; i < in.size(); ++i) out[i] = glm::dvec3(in[i].x, in[i].y, in[i].z);
  return out;
}

// The boundary with its body ids (all the container's where the state has none).
inline std::unique_ptr<CpuBackend> make_cpu_backend(const Scene& scene, const InitialState& st) {
  const EngineConfig config = make_engine_config(scene);
  BoundaryInput in = boundary_input(config, st);
  if (in.body.size() != in.x.size()) in.body.clear();
  return std::make_unique<CpuBackend>(config, FluidState{to_vec3s(st.fluid_positions), to_vec3s(st.fluid_velocities)},
                                      prepare_boundary(config, in));
}

// With the scene's rigid bodies attached.
inline Simulation make_simulation(const Scene& scene) {
  const InitialState st = sample_scene(scene);
  Simulation sim(scene, make_cpu_backend(scene, st));
  sim.attach_bodies(st);
  return sim;
}

// Rounds a double vector set to float, so engine and reference see bit-equal inputs.
// Through a volatile float: GCC 12 at -O2 dropped the double -> float -> double round trip of
// x and y in the plain form `p = dvec3(float(p.x), float(p.y), float(p.z))` here (only z was
// converted), so engine and reference got boundary positions a float ulp apart and disagreed
// about pairs within rounding of h (test_engine_vs_reference.cpp, seed 2413670114).
inline double rounded_to_float(double d) {
  volatile float f = static_cast<float>(d);
  return static_cast<double>(f);
}
inline void round_to_float(std::vector<glm::dvec3>& v) {
  for (auto& p : v) p = glm::dvec3(rounded_to_float(p.x), rounded_to_float(p.y), rounded_to_float(p.z));
}

// Fresh random inputs for the phase tests: a jittered, slightly compressed lattice (spacing
// 0.96 * 2r, so that many constraints are active) with random velocities, in the scene's box
// (at least 0.6 x 0.5 x 0.45 m), with the box's boundary particles; all rounded to float so that
// every solver sees bit-equal inputs.
inline InitialState random_compressed_state(const Scene& scene, unsigned seed) {
  const double r = scene.particle_radius;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.15 * r, 0.15 * r);
  std::normal_distribution<double> speed(0.0, 0.5);
  InitialState st;
  const double s = 2.0 * r * 0.96;
  for (double x = 0.06; x < 0.55; x += s)
    for (double y = 0.06; y < 0.45; y += s)
      for (double z = 0.03; z < 0.42; z += s) {
        st.fluid_positions.push_back({x + jitter(rng), y + jitter(rng), z + jitter(rng)});
        st.fluid_velocities.push_back({speed(rng), speed(rng), speed(rng)});
      }
  st.boundary_positions = sample_box_surface(scene.container, r);
  round_to_float(st.fluid_positions);
  round_to_float(st.fluid_velocities);
  round_to_float(st.boundary_positions);
  return st;
}

// The density constraint's parameters of the scene's method, as its reference counterpart
// names them, with the given omega: for tests that run the backend's phases one by one.
inline DensityParams density_params_of(const Scene& s, float omega) {
  const reference::ReferenceMethod& m = reference::reference_method(s.solver.method);
  DensityParams p = density_params(s, !m.equality, m.alpha_every_iteration, m.alpha_every_iteration);
  p.omega = omega;
  return p;
}
inline float alpha_epsilon_of(const Scene& s) { return density_params_of(s, 0.0f).epsilon; }

// x* = x + dt v, computed once in float and given to both engine and reference, so that the
// phases that follow start from bit-equal predicted positions.
inline void give_both_the_same_prediction(CpuBackend& eng, reference::ReferenceSolver& ref, float dt) {
  std::vector<Vec3> xp(eng.positions().size());
  for (std::size_t i = 0; i < xp.size(); ++i) xp[i] = eng.positions()[i] + dt * eng.velocities()[i];
  eng.predicted_positions() = xp;
  ref.predicted_positions() = to_dvec3s(xp);
}

}  // namespace dfpbf::test
