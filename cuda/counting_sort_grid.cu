#include "cuda/counting_sort_grid.cuh"

#include <cub/device/device_scan.cuh>

namespace dfpbf {

namespace {

constexpr int kThreads = 256;
inline unsigned blocks_for(uint32_t n) { return (n + kThreads - 1) / kThreads; }

__global__ void cell_keys_kernel(GridGeometry g, const Vec3* x, uint32_t n, uint32_t* keys, uint32_t* rank,
                                 uint32_t* counts, uint32_t* outside) {
  const uint32_t i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= n) return;
  const uint32_t key = g.key_of(x[i]);
  keys[i] = key;
  if (key >= g.cell_count()) {
    atomicMin(outside, i);
    rank[i] = 0;
    return;
  }
  rank[i] = atomicAdd(&counts[key], 1u);
}

__global__ void scatter_kernel(const uint32_t* keys, const uint32_t* rank, const uint32_t* cell_start, uint32_t n,
                               uint32_t cells, uint32_t* permutation) {
  const uint32_t i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= n) return;
  const uint32_t key = keys[i];
  if (key >= cells) return;
  permutation[cell_start[key] + rank[i]] = i;
}

// Insertion sort of each cell's slice by old index: cells hold a few dozen particles at most,
// and their order after the atomics is nearly sorted already only by chance.
__global__ void order_cells_kernel(const uint32_t* cell_start, uint32_t cells, uint32_t* permutation) {
  const uint32_t c = blockIdx.x * blockDim.x + threadIdx.x;
  if (c >= cells) return;
  const uint32_t begin = cell_start[c], end = cell_start[c + 1];
  for (uint32_t a = begin + 1; a < end; ++a) {
    const uint32_t v = permutation[a];
    uint32_t b = a;
    while (b > begin && permutation[b - 1] > v) {
      permutation[b] = permutation[b - 1];
      --b;
    }
    permutation[b] = v;
  }
}

}  // namespace

void CountingSortGridGpu::sort(const GridGeometry& geometry, const Vec3* positions, uint32_t n,
                               uint32_t* outside_index, cudaStream_t stream) {
  cells_ = geometry.cell_count();
  // Exact sizes: the particle and cell counts do not change during a run (resize() keeps an
  // allocation of the same size).
  keys_.resize(n);
  rank_.resize(n);
  permutation_.resize(n);
  cell_start_.resize(cells_ + 1);
  // The counts go into cell_start and are scanned in place (CUB allows it): no counts array.
  DFPBF_CUDA_CHECK(cudaMemsetAsync(cell_start_.data(), 0, (cells_ + 1) * sizeof(uint32_t), stream));
  DFPBF_CUDA_CHECK(cudaMemsetAsync(outside_index, 0xff, sizeof(uint32_t), stream));
  if (n > 0) {
    const TimedRegion timed(timer_, "sort_keys");
    cell_keys_kernel<<<blocks_for(n), kThreads, 0, stream>>>(geometry, positions, n, keys_.data(), rank_.data(),
                                                             cell_start_.data(), outside_index);
    DFPBF_CUDA_LAUNCHED("cell_keys_kernel");
  }
  // The counts have one spare zero at the end, so the scan's last entry is the total.
  std::size_t temp = 0;
  DFPBF_CUDA_CHECK(cub::DeviceScan::ExclusiveSum(nullptr, temp, cell_start_.data(), cell_start_.data(),
                                                 static_cast<int>(cells_ + 1), stream));
  if (temp > scan_temp_.size()) scan_temp_.grow(temp);
  {
    const TimedRegion timed(timer_, "sort_scan");
    DFPBF_CUDA_CHECK(cub::DeviceScan::ExclusiveSum(scan_temp_.data(), temp, cell_start_.data(), cell_start_.data(),
                                                   static_cast<int>(cells_ + 1), stream));
  }
  if (n > 0) {
    {
      const TimedRegion timed(timer_, "sort_scatter");
      scatter_kernel<<<blocks_for(n), kThreads, 0, stream>>>(keys_.data(), rank_.data(), cell_start_.data(), n,
                                                             cells_, permutation_.data());
      DFPBF_CUDA_LAUNCHED("scatter_kernel");
    }
    if (deterministic_) {
      const TimedRegion timed(timer_, "sort_order");
      order_cells_kernel<<<blocks_for(cells_), kThreads, 0, stream>>>(cell_start_.data(), cells_,
                                                                      permutation_.data());
      DFPBF_CUDA_LAUNCHED("order_cells_kernel");
    }
  }
}

std::size_t CountingSortGridGpu::bytes() const {
  return keys_.bytes() + rank_.bytes() + permutation_.bytes() + cell_start_.bytes() +
         scan_temp_.bytes();
}

}  // namespace dfpbf
