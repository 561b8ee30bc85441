#include "engine/neighbour_rows_cpu.h"

#include <omp.h>

#include <algorithm>
#include <cstring>

namespace dfpbf {

namespace {

// Thread t of `threads` takes particles [n t / threads, n (t + 1) / threads).
uint32_t range_start(uint32_t n, int t, int threads) {
  return static_cast<uint32_t>(static_cast<uint64_t>(n) * static_cast<uint64_t>(t) / static_cast<uint64_t>(threads));
}

}  // namespace

void NeighbourRowsCpu::build(GridView fluid, GridView boundary, uint32_t n, float h2,
                             std::vector<uint32_t>& fluid_offsets, std::vector<uint32_t>& fluid_indices,
                             std::vector<uint32_t>& boundary_offsets, std::vector<uint32_t>& boundary_indices) {
  const int threads = std::max(1, omp_get_max_threads());
  fluid_rows_.resize(static_cast<std::size_t>(threads));
  boundary_rows_.resize(static_cast<std::size_t>(threads));
  fluid_offsets.resize(n + 1);
  boundary_offsets.resize(n + 1);
  std::vector<uint32_t> fluid_base(static_cast<std::size_t>(threads) + 1, 0u), boundary_base = fluid_base;
  // One scan a particle: its rows at the end of its thread's buffers, the offsets local to them.
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num();
    std::vector<uint32_t>& f = fluid_rows_[static_cast<std::size_t>(t)];
    std::vector<uint32_t>& b = boundary_rows_[static_cast<std::size_t>(t)];
    f.clear();
    b.clear();
    const uint32_t end = range_start(n, t + 1, threads);
    for (uint32_t i = range_start(n, t, threads); i < end; ++i) {
      const Vec3 p = fluid.x[i];
      fluid_offsets[i] = static_cast<uint32_t>(f.size());
      boundary_offsets[i] = static_cast<uint32_t>(b.size());
      for_each_point_near(fluid, p, h2, [&](uint32_t j) {
        if (j != i) f.push_back(j);
      });
      for_each_point_near(boundary, p, h2, [&](uint32_t k) { b.push_back(k); });
    }
  }
  for (int t = 0; t < threads; ++t) {
    fluid_base[t + 1] = fluid_base[t] + static_cast<uint32_t>(fluid_rows_[static_cast<std::size_t>(t)].size());
    boundary_base[t + 1] = boundary_base[t] + static_cast<uint32_t>(boundary_rows_[static_cast<std::size_t>(t)].size());
  }
  fluid_indices.resize(fluid_base[threads]);
  boundary_indices.resize(boundary_base[threads]);
  // The buffers behind one another, the offsets moved by their thread's start.
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num();
    const std::vector<uint32_t>& f = fluid_rows_[static_cast<std::size_t>(t)];
    const std::vector<uint32_t>& b = boundary_rows_[static_cast<std::size_t>(t)];
    if (!f.empty()) std::memcpy(fluid_indices.data() + fluid_base[t], f.data(), f.size() * sizeof(uint32_t));
    if (!b.empty()) std::memcpy(boundary_indices.data() + boundary_base[t], b.data(), b.size() * sizeof(uint32_t));
    const uint32_t end = range_start(n, t + 1, threads);
    for (uint32_t i = range_start(n, t, threads); i < end; ++i) {
      fluid_offsets[i] += fluid_base[t];
      boundary_offsets[i] += boundary_base[t];
    }
  }
  fluid_offsets[n] = fluid_base[threads];
  boundary_offsets[n] = boundary_base[threads];
}

}  // namespace dfpbf
