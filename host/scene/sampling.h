// Turns a scene into particles: fluid blocks on a lattice, the container's walls as one layer
// of boundary particles. Used by the engine and the reference alike, so both start identical.
#pragma once

#include "scene/scene.h"

#include <glm/vec3.hpp>

#include <cstddef>
#include <string>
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

// A block face on a container wall should leave one spacing free there, as a resting fluid
// would. Where the block's extent is no whole number of spacings (a radius typed with too few
// digits, say), the sampler centres the lattice and its first layer sits closer: it starts
// compressed against the wall's particles and may blow the run up in its first steps. One line
// for every such face closer than 0.75 spacings, naming the block, the wall and the gap.
std::vector<std::string> wall_gap_warnings(const Scene& scene);

// The per-axis counts behind the two samplers, for validation, reports and tests. Both read
// E/s with a tolerance of 1e-9, so an extent meant as a multiple of s counts as that multiple
// even where floating point lands just above it (0.28 / 0.04 is 7.000000000000001).
int fluid_lattice_count(double extent, double spacing);      // ceil(E/s - 1e-9) - 1, >= 0
int surface_interval_count(double extent, double spacing);   // max(ceil(E/s - 1e-9), 1)
std::size_t box_surface_count(const Box& box, double spacing);  // points sample_box_surface gives

}  // namespace dfpbf
