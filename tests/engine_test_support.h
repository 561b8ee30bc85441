// Shared set-up for the engine tests: scenes built in code, random particle sets, and the
// engine's CPU backend made from them.
#pragma once

#include "engine/cpu_backend.h"
#include "engine/simulation.h"
#include "scene/sampling.h"
#include "scene/scene.h"

#include <glm/vec3.hpp>

#include <memory>
#include <random>
#include <vector>

namespace dfpbf::test {

// A closed box with one fluid block, every solver setting at its documented default.
inline Scene box_scene(glm::dvec3 box_max, glm::dvec3 block_min, glm::dvec3 block_max, double r, Method method) {
  Scene s;
  s.name = "test";
  s.source_path = "<test>";
  s.particle_radius = r;
  s.container.min = glm::dvec3(0.0);
  s.container.max = box_max;
  s.fluid_blocks.push_back(FluidBlock{Box{block_min, block_max}, glm::dvec3(0.0)});
  s.solver.method = method;
  s.solver.omega = default_omega(method);
  s.time.dt = 0.005;
  return s;
}

inline std::vector<Vec3> to_vec3s(const std::vector<glm::dvec3>& in) {
  std::vector<Vec3> out(in.size());
  for (std::size_t i = 0; i < in.size(); ++i)
    out[i] = Vec3{static_cast<float>(in[i].x), static_cast<float>(in[i].y), static_cast<float>(in[i].z)};
  return out;
}

inline std::vector<glm::dvec3> to_dvec3s(const std::vector<Vec3>& in) {
  std::vector<glm::dvec3> out(in.size());
  for (std::size_t i = 0; i < in.size(); ++i) out[i] = glm::dvec3(in[i].x, in[i].y, in[i].z);
  return out;
}

inline std::unique_ptr<CpuBackend> make_cpu_backend(const Scene& scene, const InitialState& st) {
  return std::make_unique<CpuBackend>(make_engine_config(scene), to_vec3s(st.fluid_positions),
                                      to_vec3s(st.fluid_velocities), to_vec3s(st.boundary_positions));
}

inline Simulation make_simulation(const Scene& scene) {
  const InitialState st = sample_scene(scene);
  return Simulation(scene, make_cpu_backend(scene, st));
}

// Rounds a double vector set to float, so engine and reference see bit-equal inputs.
inline void round_to_float(std::vector<glm::dvec3>& v) {
  for (auto& p : v) p = glm::dvec3(static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z));
}

}  // namespace dfpbf::test
