#include "engine/cpu_coarse_correction.h"

#include "cuda/phases/coarse_phases.cuh"
#include "cuda/phases/particle_update_phases.cuh"
#include "engine/block_reduction.h"
#include "engine/parallel_for.h"

namespace dfpbf {

double CpuCoarseCorrection::apply(const CoarseCorrectionInput& in, Vec3* xp, float* density, Vec3* delta,
                                  uint32_t& bound_count, uint32_t& bound_first) {
  const uint32_t n = in.n;
  const uint32_t cells = in.grid.geometry.cell_count();
  for (auto* a : {&fill_, &source_, &diagonal_, &ghost_, &fit_a_, &fit_b_}) a->resize(cells);
  if (pressure_.size() != cells) pressure_.assign(cells, 0.0f);
  type_.resize(cells);
  change_.resize(n);
  if (!in.density_current) parallel_for_lanes(n, DensityRatioPhase{in.nb, density});
  CoarseGrid grid = in.grid;
  grid.x = xp;
  grid.fill = fill_.data();
  parallel_for(cells, CoarseSourcePhase{grid, density, fill_.data(), type_.data(), source_.data(), pressure_.data()});
  parallel_for(cells, CoarseDiagonalPhase{grid, type_.data(), diagonal_.data()});
  for (int colour = 0; colour < 2; ++colour) {
    colour_cells_[colour].clear();
    for (uint32_t c = 0; c < cells; ++c)
      if (type_[c] == kFluidCell && coarse_colour(grid.geometry, c, colour)) colour_cells_[colour].push_back(c);
  }
  for (int sweep = 0; sweep < in.sweeps; ++sweep)
    for (const std::vector<uint32_t>& list : colour_cells_)
      parallel_for(static_cast<uint32_t>(list.size()), CoarseSweepPhase{grid, type_.data(), source_.data(),
                                                                        diagonal_.data(), pressure_.data(), in.omega,
                                                                        list.data()});
  parallel_for(cells, CoarseGhostPhase{grid, type_.data(), pressure_.data(), ghost_.data()});
  parallel_for(n, CoarseDisplacementPhase{grid.geometry, ghost_.data(), xp, delta});
  parallel_for_lanes(n, DensityChangePhase{in.nb, delta, change_.data()});
  parallel_for(cells, CoarseFitPhase{grid, type_.data(), source_.data(), change_.data(), fit_a_.data(),
                                     fit_b_.data()});
  const double num = ordered_sum_max(cells, [&](std::size_t c) { return SumMax{fit_a_[c], 0.0}; }).sum;
  const double den = ordered_sum_max(cells, [&](std::size_t c) { return SumMax{fit_b_[c], 0.0}; }).sum;
  // The least-squares step along the move; none where the move would not lower the error.
  const double scale = den > 0.0 && num < 0.0 ? -num / den : 0.0;
  if (scale == 0.0) return 0.0;
  uint32_t count = 0, first = 0xffffffffu;
  parallel_for(n, ApplyCorrectionPhase{xp, delta, static_cast<float>(scale), in.clamp, in.max_correction, &count,
                                       &first, nullptr, nullptr});
  bound_count += count;
  bound_first = first < bound_first ? first : bound_first;
  return scale;
}

}  // namespace dfpbf
