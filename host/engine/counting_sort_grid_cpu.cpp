#include "engine/counting_sort_grid_cpu.h"

#include <cmath>

namespace dfpbf {

GridGeometry make_grid_geometry(Vec3 container_min, Vec3 container_max, float cell_size, int margin_cells) {
  GridGeometry g{};
  g.cell_size = cell_size;
  g.inv_cell_size = 1.0f / cell_size;
  const float margin = static_cast<float>(margin_cells) * cell_size;
  g.origin = container_min - Vec3{margin, margin, margin};
  const auto cells = [&](float lo, float hi) {
    return static_cast<int>(std::ceil((hi - lo) / cell_size)) + 2 * margin_cells;
  };
  g.nx = cells(container_min.x, container_max.x);
  g.ny = cells(container_min.y, container_max.y);
  g.nz = cells(container_min.z, container_max.z);
  return g;
}

GridGeometry make_solver_grid(Vec3 container_min, Vec3 container_max, float support_radius) {
  return make_grid_geometry(container_min, container_max, support_radius * (1.0f + 1e-4f), 2);
}

long CountingSortGridCpu::sort(const GridGeometry& geometry, const std::vector<Vec3>& positions) {
  const std::size_t n = positions.size();
  const uint32_t cells = geometry.cell_count();
  keys_.resize(n);
  const long ln = static_cast<long>(n);
#pragma omp parallel for schedule(static)
  for (long i = 0; i < ln; ++i) keys_[static_cast<std::size_t>(i)] = geometry.key_of(positions[static_cast<std::size_t>(i)]);
  for (std::size_t i = 0; i < n; ++i) {
    if (keys_[i] >= cells) return static_cast<long>(i);
  }
  // Count, scan and scatter serially: a few operations per particle, a small part of a step,
  // and the stable order needs no atomics.
  cell_start_.assign(static_cast<std::size_t>(cells) + 1, 0u);
  for (std::size_t i = 0; i < n; ++i) ++cell_start_[keys_[i] + 1];
  for (uint32_t c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
  cursor_.assign(cell_start_.begin(), cell_start_.end() - 1);
  permutation_.resize(n);
  for (std::size_t i = 0; i < n; ++i) permutation_[cursor_[keys_[i]]++] = static_cast<uint32_t>(i);
  return -1;
}

}  // namespace dfpbf
