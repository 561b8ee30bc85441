// The neighbour sets of one step (Algorithm A4 line 5); every solver walks them with
// for_each_neighbour() of neighbour_lanes.cuh. The sets are found once a step at the predicted
// positions; the solvers then evaluate the kernel at the current positions (docs/physics.md).
#pragma once

#include "cuda/core/host_device.cuh"
#include "cuda/core/vec3.cuh"
#include "cuda/physics/sph_kernel.cuh"

#include <cstdint>

namespace dfpbf {

// Compressed rows: the neighbours of particle i are indices[offsets[i] .. offsets[i+1]).
struct NeighbourList {
  const uint32_t* offsets;
  const uint32_t* indices;
};

// Everything a per-particle function needs to see around a fluid particle, passed by value.
struct Neighbourhood {
  const Vec3* x;               // fluid positions (the predicted positions x*)
  NeighbourList fluid;         // fluid neighbours, the particle itself excluded
  const Vec3* boundary_x;      // boundary positions
  const float* boundary_volume;
  const Vec3* boundary_v;      // boundary velocities; null while every boundary particle rests
  NeighbourList boundary;      // boundary neighbours
  float volume;                // V of every fluid particle
  SphKernel kernel;
};

}  // namespace dfpbf
