// The coarse correction's phases (coarse_pressure.cuh), in the order a backend runs them: the
// particles' densities; per cell its fill, type and source, then its diagonal; the red-black sweeps;
// the cells' centre values; per particle its move and its first-order density change; the fit
// (summed over cells in a fixed order by the backend); the move, as ApplyCorrectionPhase.
#pragma once

#include "cuda/core/host_device.cuh"
#include "cuda/physics/coarse_pressure.cuh"
#include "cuda/physics/density_constraint.cuh"

#include <cstdint>

namespace dfpbf {

// Lane phase: rho_i / rho0 at the current x* (eq. 5).
struct DensityRatioPhase {
  Neighbourhood nb;
  float* density;
  template <class Lanes>
  DFPBF_HD void operator()(uint32_t i, const Lanes& lanes, bool writes) const {
    const float r = density_ratio(i, nb, lanes);
    if (writes) density[i] = r;
  }
};

// Per cell: its fill, type and source (grid.x must be set; grid.fill is what this phase writes,
// which the later phases read). The pressure starts from the last step's in fluid cells (the
// grid does not move, and the pressure changes little from step to step), 0 elsewhere.
struct CoarseSourcePhase {
  CoarseGrid grid;
  const float* density;
  float* fill;
  uint8_t* type;
  float* source;
  float* pressure;
  DFPBF_HD void operator()(uint32_t c) const {
    const CellShares s = coarse_fill_and_source(grid, c, density);
    fill[c] = s.weight;
    type[c] = coarse_cell_type(grid, c, s.weight);
    source[c] = type[c] == kFluidCell ? s.value : 0.0f;
    if (type[c] != kFluidCell) pressure[c] = 0.0f;
  }
};

struct CoarseDiagonalPhase {
  CoarseGrid grid;
  const uint8_t* type;
  float* diagonal;
  DFPBF_HD void operator()(uint32_t c) const {
    diagonal[c] = type[c] == kFluidCell ? coarse_diagonal(grid, type, c) : 1.0f;
  }
};

// Over the fluid cells of one colour (their keys in cells): the sweeps touch no air or wall.
struct CoarseSweepPhase {
  CoarseGrid grid;
  const uint8_t* type;
  const float* source;
  const float* diagonal;
  float* pressure;
  float omega;
  const uint32_t* cells;
  DFPBF_HD void operator()(uint32_t k) const {
    const uint32_t c = cells[k];
    pressure[c] = coarse_relaxed_pressure(grid, type, source, diagonal, pressure, c, omega);
  }
};

struct CoarseGhostPhase {
  CoarseGrid grid;
  const uint8_t* type;
  const float* pressure;
  float* ghost;
  DFPBF_HD void operator()(uint32_t c) const { ghost[c] = coarse_ghost(grid, type, pressure, c); }
};

// Per particle.
struct CoarseDisplacementPhase {
  GridGeometry geometry;
  const float* ghost;
  const Vec3* xp;
  Vec3* delta;
  DFPBF_HD void operator()(uint32_t i) const { delta[i] = coarse_displacement(geometry, ghost, xp[i]); }
};

// Lane phase.
struct DensityChangePhase {
  Neighbourhood nb;
  const Vec3* delta;
  float* change;
  template <class Lanes>
  DFPBF_HD void operator()(uint32_t i, const Lanes& lanes, bool writes) const {
    const float d = linearised_density_change(i, nb, delta, lanes);
    if (writes) change[i] = d;
  }
};

// Per cell, into two arrays the backend sums in cell order.
struct CoarseFitPhase {
  CoarseGrid grid;
  const uint8_t* type;
  const float* source;
  const float* change;
  float* source_times_change;
  float* change_squared;
  DFPBF_HD void operator()(uint32_t c) const {
    const CoarseFit f = coarse_fit(grid, type, source, change, c);
    source_times_change[c] = f.source_times_change;
    change_squared[c] = f.change_squared;
  }
};

}  // namespace dfpbf
