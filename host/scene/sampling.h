// Turns a scene into particles: fluid blocks on a lattice, the container's walls as one layer
// of boundary particles. Used by the engine and the reference alike, so both start identical.
#pragma once

#include "scene/scene.h"

#include <glm/vec3.hpp>

#include <cstddef>
#include <vector>

namespace dfpbf {

struct InitialState {
  std::vector<glm::dvec3> fluid_positions;
  std::vector<glm::dvec3> fluid_velocities;
  std::vector<glm::dvec3> boundary_positions;
};

// Fluid particles of one block: centres on a cubic lattice of spacing s = 2r, n = ceil(E/s) - 1
// particles along an extent E, the set centred in the block (so an extent that is a multiple
// of s leaves one spacing free at each face: 5L x 0.5L x 2L at r = 0.025L gives 99 x 9 x 39).
std::vector<glm::dvec3> sample_fluid_block(const Box& block, double spacing);

// Boundary particles on the six faces of a box: per axis n = ceil(E/s) intervals of equal
// length E/n <= s, every lattice point on the surface once (edges and corners not repeated).
std::vector<glm::dvec3> sample_box_surface(const Box& box, double spacing);

InitialState sample_scene(const Scene& scene);

// The per-axis counts behind the two samplers, for validation, reports and tests. Both read
// E/s with a tolerance of 1e-9, so an extent meant as a multiple of s counts as that multiple
// even where floating point lands just above it (0.28 / 0.04 is 7.000000000000001).
int fluid_lattice_count(double extent, double spacing);      // ceil(E/s - 1e-9) - 1, >= 0
int surface_interval_count(double extent, double spacing);   // max(ceil(E/s - 1e-9), 1)
std::size_t box_surface_count(const Box& box, double spacing);  // points sample_box_surface gives

}  // namespace dfpbf
