// The counting-sort grid on the CPU: a cell key per particle, a count per cell, an exclusive
// scan, and a stable scatter that gives the permutation into cell order. Stable, so the order
// within a cell is the previous order: runs repeat exactly whatever the number of threads.
#pragma once

#include "cuda/physics/grid_cell.cuh"

#include <cstdint>
#include <vector>

namespace dfpbf {

// The grid over the container grown by `margin_cells` cells of size `cell_size` on every side.
GridGeometry make_grid_geometry(Vec3 container_min, Vec3 container_max, float cell_size, int margin_cells);

// The grid both backends solve on: cells of h (1 + 1e-4) and two cells of margin. Cells a hair
// wider than h because floor() of rounded coordinates can put two points less than h apart (at
// cell faces) two cells apart; with the wider cells such a pair is always farther than h. Two
// margin cells because particles may overshoot the container by up to a support radius before the
// escape check stops the run, and the 27-cell scan needs one more.
GridGeometry make_solver_grid(Vec3 container_min, Vec3 container_max, float support_radius);

class CountingSortGridCpu {
 public:
  // Sorts the keys of `positions`. Returns the index of the first particle outside the grid,
  // or -1 when all lie inside; the sort is only valid when all do.
  long sort(const GridGeometry& geometry, const std::vector<Vec3>& positions);

  const std::vector<uint32_t>& permutation() const { return permutation_; }  // sorted slot -> old index
  const std::vector<uint32_t>& cell_start() const { return cell_start_; }    // cell_count() + 1

 private:
  std::vector<uint32_t> keys_;
  std::vector<uint32_t> permutation_;
  std::vector<uint32_t> cell_start_;
  std::vector<uint32_t> cursor_;
};

// out[k] = in[permutation[k]], in parallel.
template <class T>
void gather(const std::vector<uint32_t>& permutation, const std::vector<T>& in, std::vector<T>& out) {
  out.resize(permutation.size());
  const long n = static_cast<long>(permutation.size());
#pragma omp parallel for schedule(static)
  for (long k = 0; k < n; ++k) out[static_cast<std::size_t>(k)] = in[permutation[static_cast<std::size_t>(k)]];
}

}  // namespace dfpbf
