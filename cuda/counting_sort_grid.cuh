// The counting-sort grid on the GPU: a cell key per particle, per-cell counts with atomics, an
// exclusive scan (CUB), a scatter, and then each cell's slice put back into the particles'
// previous order, so that the order within a cell does not depend on the atomics' timing and
// runs repeat bit for bit.
#pragma once

#include "cuda/core/device_buffer.cuh"
#include "cuda/kernel_timer.cuh"
#include "cuda/physics/grid_cell.cuh"

#include <cstdint>

namespace dfpbf {

class CountingSortGridGpu {
 public:
  // Sorts the n positions into cell order. *outside_index (device) receives the smallest index of
  // a particle outside the grid, and stays at 0xffffffff when there is none; the sort is valid
  // only then. Asynchronous on `stream`.
  void sort(const GridGeometry& geometry, const Vec3* positions, uint32_t n, uint32_t* outside_index,
            cudaStream_t stream);

  // Off: skip the per-cell ordering (faster, but runs no longer repeat bit for bit); for
  // measuring what determinism costs.
  void set_deterministic(bool on) { deterministic_ = on; }
  // Times its four parts as regions sort_keys, sort_scan, sort_scatter, sort_order (null: none).
  void set_timer(KernelTimer* timer) { timer_ = timer; }

  const uint32_t* permutation() const { return permutation_.data(); }  // sorted slot -> old index
  const uint32_t* cell_start() const { return cell_start_.data(); }    // cell_count() + 1 entries
  std::size_t bytes() const;

 private:
  DeviceBuffer<uint32_t> keys_, rank_, permutation_, cell_start_;
  DeviceBuffer<unsigned char> scan_temp_;
  uint32_t cells_ = 0;
  bool deterministic_ = true;
  KernelTimer* timer_ = nullptr;
};

}  // namespace dfpbf
