// The CPU backend's neighbour rows (Algorithm A4 line 5) in one scan of the grid a particle: each
// thread takes a contiguous range of particles, writes their rows into its own buffers, and the
// buffers are then copied behind one another. The GPU counts, scans and fills in two scans
// (CountNeighboursPhase, FillNeighboursPhase); the rows are the same, entry for entry, since
// both visit the grid in the order of for_each_point_near and the particles in theirs.
#pragma once

#include "cuda/physics/grid_cell.cuh"

#include <cstdint>
#include <vector>

namespace dfpbf {

class NeighbourRowsCpu {
 public:
  // Rows of the n fluid particles of `fluid`: fluid neighbours (itself excluded) and boundary
  // neighbours within sqrt(h2), as offsets (n + 1) and indices.
  void build(GridView fluid, GridView boundary, uint32_t n, float h2, std::vector<uint32_t>& fluid_offsets,
             std::vector<uint32_t>& fluid_indices, std::vector<uint32_t>& boundary_offsets,
             std::vector<uint32_t>& boundary_indices);

 private:
  std::vector<std::vector<uint32_t>> fluid_rows_, boundary_rows_;  // a thread's rows, behind one another
};

}  // namespace dfpbf
