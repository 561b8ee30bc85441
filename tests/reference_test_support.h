// Shared set-up for the tests of the independent CPU reference (tests/test_reference*.cpp):
// scenes built in code, lattices, box surfaces and the small tank.
#pragma once

#include "reference/reference_solver.h"

#include <glm/glm.hpp>

#include <cmath>
#include <string>
#include <vector>

namespace dfpbf::test::reference_tests {

using dfpbf::InitialState;
using dfpbf::KernelKind;
using dfpbf::Scene;
using dfpbf::reference::ReferenceSolver;

inline constexpr double kR = 0.025;  // particle radius: s = 0.05, h = 0.1

inline Scene make_scene(std::string method, KernelKind kernel) {
  Scene s;
  s.name = "reference-test";
  s.particle_radius = kR;
  s.rest_density = 1000.0;
  s.gravity = glm::dvec3(0.0, 0.0, -9.81);
  s.container.min = glm::dvec3(-2.0);
  s.container.max = glm::dvec3(2.0);
  s.solver.method = method;
  s.solver.kernel = kernel;
  s.solver.omega = (method == "rpbf" || method == "rdfpbf") ? 0.1 : 0.0;
  s.time.mode = dfpbf::TimeStepMode::fixed;
  s.time.dt = 0.005;
  return s;
}

// nx * ny * nz points of spacing `spacing` starting at `origin`, x fastest.
inline std::vector<glm::dvec3> lattice(int nx, int ny, int nz, double spacing,
                                glm::dvec3 origin = glm::dvec3(0.0)) {
  std::vector<glm::dvec3> p;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) p.push_back(origin + spacing * glm::dvec3(i, j, k));
  return p;
}

inline int lattice_index(int i, int j, int k, int nx, int ny) { return i + nx * (j + ny * k); }

inline InitialState fluid_only(std::vector<glm::dvec3> positions) {
  InitialState st;
  st.fluid_velocities.assign(positions.size(), glm::dvec3(0.0));
  st.fluid_positions = std::move(positions);
  return st;
}

// One layer of boundary particles on the six faces of [lo, hi], spacing <= `spacing`, every
// surface lattice point once.
inline std::vector<glm::dvec3> box_surface(glm::dvec3 lo, glm::dvec3 hi, double spacing) {
  std::vector<glm::dvec3> p;
  int n[3];
  glm::dvec3 step;
  for (int a = 0; a < 3; ++a) {
    n[a] = static_cast<int>(std::ceil((hi[a] - lo[a]) / spacing - 1e-9));
    step[a] = (hi[a] - lo[a]) / n[a];
  }
  for (int k = 0; k <= n[2]; ++k)
    for (int j = 0; j <= n[1]; ++j)
      for (int i = 0; i <= n[0]; ++i) {
        if (i != 0 && i != n[0] && j != 0 && j != n[1] && k != 0 && k != n[2]) continue;
        p.push_back(lo + glm::dvec3(i * step.x, j * step.y, k * step.z));
      }
  return p;
}

inline const char* kind_name(KernelKind k) { return k == KernelKind::cubic ? "cubic" : "poly6_spiky"; }

inline Scene small_tank(std::string m) {
  Scene scene = make_scene(m, KernelKind::cubic);
  scene.container.min = glm::dvec3(0.0);
  scene.container.max = glm::dvec3(0.6, 0.4, 0.5);
  scene.boundary_spacing = 1.0;
  return scene;
}

inline InitialState small_tank_state(const Scene& scene) {
  const double s = scene.lattice_spacing();
  // 5 x 7 x 8 fluid particles against the -x wall, one spacing from the walls.
  InitialState st = fluid_only(lattice(5, 7, 8, s, glm::dvec3(s)));
  st.boundary_positions = box_surface(scene.container.min, scene.container.max,
                                      scene.boundary_spacing * scene.particle_radius);
  return st;
}

}  // namespace dfpbf::test::reference_tests
