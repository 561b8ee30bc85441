// The coarse correction of the density solve (docs/physics.md, "The coarse correction"): before
// the Jacobi iterations, the density error summed over the cells of the neighbour grid is the
// source of a pressure problem on that grid, solved as an obstacle problem (pressure >= 0, the
// inequality of eq. 8 at the coarse level); every particle then moves down the interpolated
// pressure gradient, scaled so that the cells' error falls most to first order. One smooth move
// carries what relaxed Jacobi would carry one particle layer an iteration.
#pragma once

#include "cuda/core/host_device.cuh"
#include "cuda/core/vec3.cuh"
#include "cuda/physics/grid_cell.cuh"
#include "cuda/physics/neighbour_lanes.cuh"
#include "cuda/physics/neighbourhood.cuh"

#include <cstdint>

namespace dfpbf {

enum : uint8_t { kAirCell = 0, kFluidCell = 1, kSolidCell = 2 };

// Everything a per-cell function reads, passed by value.
struct CoarseGrid {
  GridGeometry geometry;
  const uint32_t* fluid_start;     // the fluid grid's cell ranges (particles in cell order)
  const uint32_t* boundary_start;  // the boundary grid's
  const uint32_t* boundary_body;   // each boundary particle's body, 0 the container
  Vec3 box_min, box_max;           // the container: cells that reach past a face are walls
  float full;                      // fluid particles that fill a cell: H^3 / V
  const Vec3* x = nullptr;         // the fluid particles' x*, in cell order
  const float* fill = nullptr;     // each cell's fill (coarse_fill_and_source), once the source phase wrote it
};

DFPBF_HD inline void cell_coords(const GridGeometry& g, uint32_t c, int& x, int& y, int& z) {
  x = static_cast<int>(c % static_cast<uint32_t>(g.nx));
  y = static_cast<int>((c / static_cast<uint32_t>(g.nx)) % static_cast<uint32_t>(g.ny));
  z = static_cast<int>(c / (static_cast<uint32_t>(g.nx) * static_cast<uint32_t>(g.ny)));
}

// The face neighbour f (0..5: +x, -x, +y, -y, +z, -z) of cell (x, y, z), or false past the grid.
DFPBF_HD inline bool face_cell(const GridGeometry& g, int x, int y, int z, int f, uint32_t& k) {
  const int a = f >> 1, s = (f & 1) ? -1 : 1;
  x += a == 0 ? s : 0;
  y += a == 1 ? s : 0;
  z += a == 2 ? s : 0;
  if (!g.inside(x, y, z)) return false;
  k = g.key(x, y, z);
  return true;
}

// Particle i's share of cell (x, y, z): the trilinear (cloud-in-cell) weight of its x* about the
// cell's centre, nonzero within one cell of it on every axis. Shares, unlike membership, change
// continuously as a particle moves, so rounding (float against double, one order of operations
// against another) moves the cells' sums by as little as it moves the particles.
DFPBF_HD inline float cic_weight(const GridGeometry& g, int x, int y, int z, Vec3 p) {
  const float wx = 1.0f - fabsf((p.x - g.origin.x) * g.inv_cell_size - (static_cast<float>(x) + 0.5f));
  const float wy = 1.0f - fabsf((p.y - g.origin.y) * g.inv_cell_size - (static_cast<float>(y) + 0.5f));
  const float wz = 1.0f - fabsf((p.z - g.origin.z) * g.inv_cell_size - (static_cast<float>(z) + 0.5f));
  return wx > 0.0f && wy > 0.0f && wz > 0.0f ? wx * wy * wz : 0.0f;  // no libm call on the host
}

// A cell's sums over the fluid particles' shares w: of w, and of w value(i).
struct CellShares {
  float weight;
  float value;
};

// Gathered from the 27 cells around c in key order, each cell's particles in their order: the
// same bits on every backend and for any number of threads. The 27 cells hold every particle with
// a share in c as long as no particle has moved more than half a cell from the cell the step's
// sort put it in; the correction runs right after the sort, and only the warm start's first
// correction (within the trust region, 0.5 r = an eighth of a cell by default) moves them between. A
// particle moved further would lose shares here but not in the reference, which spreads from
// each particle's position.
template <class Value>
DFPBF_HD inline CellShares cic_gather(const CoarseGrid& cg, uint32_t c, Value value) {
  const GridGeometry& g = cg.geometry;
  int x, y, z;
  cell_coords(g, c, x, y, z);
  CellShares s{0.0f, 0.0f};
  for (int Z = z - 1; Z <= z + 1; ++Z)
    for (int Y = y - 1; Y <= y + 1; ++Y)
      for (int X = x - 1; X <= x + 1; ++X) {
        if (!g.inside(X, Y, Z)) continue;
        const uint32_t k = g.key(X, Y, Z);
        for (uint32_t i = cg.fluid_start[k]; i < cg.fluid_start[k + 1]; ++i) {
          const float w = cic_weight(g, x, y, z, cg.x[i]);
          if (w <= 0.0f) continue;
          s.weight += w;
          s.value += w * value(i);
        }
      }
  return s;
}

// The part of a share's tent (1 - |t|, t in cells from the centre) below t.
DFPBF_HD inline float tent_below(float t) {
  t = fminf(fmaxf(t, -1.0f), 1.0f);
  return t <= 0.0f ? 0.5f * (1.0f + t) * (1.0f + t) : 1.0f - 0.5f * (1.0f - t) * (1.0f - t);
}

// The part of cell c's shares that can hold fluid: its tent's weight inside the container.
DFPBF_HD inline float coarse_accessible(const CoarseGrid& cg, uint32_t c) {
  const GridGeometry& g = cg.geometry;
  int x, y, z;
  cell_coords(g, c, x, y, z);
  const float centre[3] = {g.origin.x + (x + 0.5f) * g.cell_size, g.origin.y + (y + 0.5f) * g.cell_size,
                           g.origin.z + (z + 0.5f) * g.cell_size};
  const float lo[3] = {cg.box_min.x, cg.box_min.y, cg.box_min.z}, hi[3] = {cg.box_max.x, cg.box_max.y, cg.box_max.z};
  float a = 1.0f;
  for (int k = 0; k < 3; ++k)
    a *= tent_below((hi[k] - centre[k]) * g.inv_cell_size) - tent_below((lo[k] - centre[k]) * g.inv_cell_size);
  return a;
}

// How full cell c is (1 inside the fluid: its particles' shares over those of a full cell, of the
// part of the cell inside the container, so that a cell a wall cuts, full of water, counts as
// full; with shares a cell is half full exactly when the free surface passes its centre), and its
// source: the share-weighted sum of rho_i / rho0 - 1, signed, so that the lattice's
// particle-scale noise cancels within a cell. One gather for both.
DFPBF_HD inline CellShares coarse_fill_and_source(const CoarseGrid& cg, uint32_t c, const float* density_ratio) {
  const float a = coarse_accessible(cg, c);
  const CellShares s = cic_gather(cg, c, [density_ratio](uint32_t i) { return density_ratio[i] - 1.0f; });
  return CellShares{a > 0.0f ? s.weight / (cg.full * a) : 0.0f, s.value};
}

// Fluid where the cell's centre lies in the fluid (fill >= 1/2, the ghost-fluid reading of a
// cell) and the cell overlaps the container by more than 1 % of a cell; else a wall where a rigid
// body's boundary particles are, or where the cell reaches more than 1 % of a cell past a face of
// the container (the cells on or beyond the container's walls); air elsewhere. The container's own
// particles are not counted: they lie on its faces, and where a face is a cell face (the grid
// starts two cells before the container) which cell holds them is a matter of rounding.
DFPBF_HD inline uint8_t coarse_cell_type(const CoarseGrid& cg, uint32_t c, float fill) {
  int x, y, z;
  cell_coords(cg.geometry, c, x, y, z);
  const GridGeometry& g = cg.geometry;
  const float h = g.cell_size, slack = 0.01f * h;
  const Vec3 lo{g.origin.x + x * h, g.origin.y + y * h, g.origin.z + z * h};
  const bool outside = lo.x + h < cg.box_min.x + slack || lo.y + h < cg.box_min.y + slack ||
                       lo.z + h < cg.box_min.z + slack || lo.x > cg.box_max.x - slack ||
                       lo.y > cg.box_max.y - slack || lo.z > cg.box_max.z - slack;
  if (fill >= 0.5f && !outside) return kFluidCell;
  for (uint32_t b = cg.boundary_start[c]; b < cg.boundary_start[c + 1]; ++b)
    if (cg.boundary_body[b] != 0) return kSolidCell;
  const bool past = lo.x < cg.box_min.x - slack || lo.y < cg.box_min.y - slack || lo.z < cg.box_min.z - slack ||
                    lo.x + h > cg.box_max.x + slack || lo.y + h > cg.box_max.y + slack ||
                    lo.z + h > cg.box_max.z + slack;
  return past ? kSolidCell : kAirCell;
}

// Ghost fluid at the free surface: the distance, in cells, from the centre of a fluid cell to
// the surface on its way to the air cell a, from a's fill. Beside a flat surface at distance d
// past a's centre a holds (1 - d)^2 / 2, so the surface lies sqrt(2 fill_a) cells from the fluid
// cell's centre: 1 as a fills to a half and turns fluid (with p = 0 there: no jump), at least 0.1.
DFPBF_HD inline float surface_gap(const CoarseGrid& cg, uint32_t a) {
  return fminf(fmaxf(sqrtf(2.0f * fmaxf(cg.fill[a], 0.0f)), 0.1f), 1.0f);
}

// The diagonal of the 7-point Laplacian at a fluid cell: 1 a fluid face, 1 / gap an air face
// (pressure 0 at the surface), 0 a wall face (no flow through it); a small floor keeps a cell
// walled in on every side solvable.
DFPBF_HD inline float coarse_diagonal(const CoarseGrid& cg, const uint8_t* type, uint32_t c) {
  int x, y, z;
  cell_coords(cg.geometry, c, x, y, z);
  float d = 1e-4f;
  for (int f = 0; f < 6; ++f) {
    uint32_t k;
    if (!face_cell(cg.geometry, x, y, z, f, k)) continue;
    if (type[k] == kFluidCell) d += 1.0f;
    else if (type[k] == kAirCell) d += 1.0f / surface_gap(cg, k);
  }
  return d;
}

// One projected SOR update of fluid cell c (red-black: the cells of one colour read only the
// other's): the obstacle problem A p >= b, p >= 0, (A p - b) p = 0.
DFPBF_HD inline float coarse_relaxed_pressure(const CoarseGrid& cg, const uint8_t* type, const float* source,
                                              const float* diagonal, const float* pressure, uint32_t c,
                                              float omega) {
  int x, y, z;
  cell_coords(cg.geometry, c, x, y, z);
  float s = source[c];
  for (int f = 0; f < 6; ++f) {
    uint32_t k;
    if (face_cell(cg.geometry, x, y, z, f, k) && type[k] == kFluidCell) s += pressure[k];
  }
  return fmaxf(0.0f, (1.0f - omega) * pressure[c] + omega * s / diagonal[c]);
}

DFPBF_HD inline bool coarse_colour(const GridGeometry& g, uint32_t c, int colour) {
  int x, y, z;
  cell_coords(g, c, x, y, z);
  return ((x + y + z) & 1) == colour;
}

// The value the interpolation reads at a cell's centre: the pressure in fluid; in air, the
// pressure of its fluid faces carried linearly through 0 at the surface; in a wall, the fluid
// face's pressure extrapolated along the face's direction, so that the fluid next to a wall is
// pushed as hard as the fluid above it (the wall's reaction is in the cell's source).
DFPBF_HD inline float coarse_ghost(const CoarseGrid& cg, const uint8_t* type, const float* pressure, uint32_t c) {
  if (type[c] == kFluidCell) return pressure[c];
  int x, y, z;
  cell_coords(cg.geometry, c, x, y, z);
  float s = 0.0f;
  int m = 0;
  for (int f = 0; f < 6; ++f) {
    uint32_t k;
    if (!face_cell(cg.geometry, x, y, z, f, k) || type[k] != kFluidCell) continue;
    if (type[c] == kAirCell) {
      s += pressure[k] * (1.0f - 1.0f / surface_gap(cg, c));
    } else {
      int kx, ky, kz;
      cell_coords(cg.geometry, k, kx, ky, kz);
      uint32_t beyond;
      const float far = !face_cell(cg.geometry, kx, ky, kz, f, beyond) ? pressure[k]
                        : type[beyond] == kFluidCell                   ? pressure[beyond]
                        : type[beyond] == kAirCell                     ? 0.0f
                                                                       : pressure[k];
      s += 2.0f * pressure[k] - far;
    }
    ++m;
  }
  return m > 0 ? s / static_cast<float>(m) : 0.0f;
}

DFPBF_HD inline int held_to(int i, int n) { return i < 0 ? 0 : i >= n ? n - 1 : i; }

// -grad p at p, from the trilinear interpolation of the cells' centre values (indices held to
// the grid), per metre.
DFPBF_HD inline Vec3 coarse_displacement(const GridGeometry& g, const float* ghost, Vec3 p) {
  const float ux = (p.x - g.origin.x) * g.inv_cell_size - 0.5f, uy = (p.y - g.origin.y) * g.inv_cell_size - 0.5f,
              uz = (p.z - g.origin.z) * g.inv_cell_size - 0.5f;
  const int x0 = static_cast<int>(floorf(ux)), y0 = static_cast<int>(floorf(uy)), z0 = static_cast<int>(floorf(uz));
  const float tx = ux - x0, ty = uy - y0, tz = uz - z0;
  Vec3 grad{0.0f, 0.0f, 0.0f};
  for (int corner = 0; corner < 8; ++corner) {
    const int ox = corner & 1, oy = (corner >> 1) & 1, oz = (corner >> 2) & 1;
    const int x = held_to(x0 + ox, g.nx), y = held_to(y0 + oy, g.ny), z = held_to(z0 + oz, g.nz);
    const float v = ghost[g.key(x, y, z)];
    const float wx = ox ? tx : 1.0f - tx, wy = oy ? ty : 1.0f - ty, wz = oz ? tz : 1.0f - tz;
    grad.x += v * (ox ? 1.0f : -1.0f) * wy * wz;
    grad.y += v * wx * (oy ? 1.0f : -1.0f) * wz;
    grad.z += v * wx * wy * (oz ? 1.0f : -1.0f);
  }
  return -g.inv_cell_size * grad;
}

// The first-order change of rho_i / rho0 (eq. 5) when every fluid particle j moves by d_j and
// the boundary stays.
template <class Lanes = SingleLane>
DFPBF_HD inline float linearised_density_change(uint32_t i, const Neighbourhood& nb, const Vec3* d,
                                                const Lanes& lanes = Lanes{}) {
  const Vec3 xi = nb.x[i], di = d[i];
  float fluid = 0.0f;
  for_each_neighbour(nb.fluid, i, lanes, [&](uint32_t j) {
    const Vec3 xij = xi - nb.x[j];
    fluid += dot(nb.kernel.grad(xij, length_squared(xij)), di - d[j]);
  });
  float boundary = 0.0f;
  for_each_neighbour(nb.boundary, i, lanes, [&](uint32_t b) {
    const Vec3 xib = xi - nb.boundary_x[b];
    boundary += nb.boundary_volume[b] * dot(nb.kernel.grad(xib, length_squared(xib)), di);
  });
  return nb.volume * lanes.sum(fluid) + lanes.sum(boundary);
}

// A compressed fluid cell's share of the step's least-squares fit: its source B_c and the
// share-weighted sum of its particles' first-order change dB_c give B_c dB_c and dB_c^2; the step is -sum/sum.
struct CoarseFit {
  float source_times_change;
  float change_squared;
};

DFPBF_HD inline CoarseFit coarse_fit(const CoarseGrid& cg, const uint8_t* type, const float* source,
                                     const float* change, uint32_t c) {
  if (type[c] != kFluidCell || source[c] <= 0.0f) return CoarseFit{0.0f, 0.0f};
  const float dc = cic_gather(cg, c, [change](uint32_t i) { return change[i]; }).value;
  return CoarseFit{source[c] * dc, dc * dc};
}

}  // namespace dfpbf
