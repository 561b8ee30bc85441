// Sums and maxima over particles in a fixed order, whatever the number of threads: particles
// are cut into blocks of a fixed size, each block is summed serially (in parallel with other
// blocks), and the block results are combined serially. Same input, same bits.
#pragma once

#include <algorithm>
#include <cstddef>
#include <limits>
#include <vector>

namespace dfpbf {

constexpr std::size_t kReductionBlock = 1024;

struct SumMax {
  double sum = 0.0;
  double max = -std::numeric_limits<double>::infinity();
};

// f(i) does the per-particle work and returns {contribution to the sum, candidate for the max}.
template <class F>
SumMax ordered_sum_max(std::size_t n, F&& f) {
  const long blocks = static_cast<long>((n + kReductionBlock - 1) / kReductionBlock);
  std::vector<SumMax> partial(static_cast<std::size_t>(blocks));
#pragma omp parallel for schedule(static)
  for (long b = 0; b < blocks; ++b) {
    const std::size_t begin = static_cast<std::size_t>(b) * kReductionBlock;
    const std::size_t end = std::min(n, begin + kReductionBlock);
    SumMax s;
    for (std::size_t i = begin; i < end; ++i) {
      const SumMax v = f(i);
      s.sum += v.sum;
      s.max = std::max(s.max, v.max);
    }
    partial[static_cast<std::size_t>(b)] = s;
  }
  SumMax total;
  for (const SumMax& s : partial) {
    total.sum += s.sum;
    total.max = std::max(total.max, s.max);
  }
  return total;
}

}  // namespace dfpbf
