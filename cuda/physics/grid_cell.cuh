// Cell coordinates and keys of the counting-sort grid. The grid covers a fixed box (the
// container grown by a margin) with cells of the support radius, so the 27 cells around a
// particle's cell hold every neighbour. Cell coordinates use floor: an int cast would round
// negative coordinates toward zero and put two rows of points into one cell.
#pragma once

#include "cuda/core/host_device.cuh"
#include "cuda/core/vec3.cuh"

#include <cstdint>

namespace dfpbf {

struct GridGeometry {
  Vec3 origin;      // the corner of cell (0, 0, 0)
  float cell_size;
  float inv_cell_size;
  int nx, ny, nz;   // cells per axis

  DFPBF_HD uint32_t cell_count() const {
    return static_cast<uint32_t>(nx) * static_cast<uint32_t>(ny) * static_cast<uint32_t>(nz);
  }
  DFPBF_HD int cell_coord(float p, float o) const {
    return static_cast<int>(floorf((p - o) * inv_cell_size));
  }
  DFPBF_HD bool inside(int ix, int iy, int iz) const {
    return ix >= 0 && iy >= 0 && iz >= 0 && ix < nx && iy < ny && iz < nz;
  }
  DFPBF_HD uint32_t key(int ix, int iy, int iz) const {
    return (static_cast<uint32_t>(iz) * static_cast<uint32_t>(ny) + static_cast<uint32_t>(iy)) *
               static_cast<uint32_t>(nx) + static_cast<uint32_t>(ix);
  }
  // The key of the cell holding p, or cell_count() when p lies outside the grid (or is NaN).
  DFPBF_HD uint32_t key_of(Vec3 p) const {
    const float fx = floorf((p.x - origin.x) * inv_cell_size);
    const float fy = floorf((p.y - origin.y) * inv_cell_size);
    const float fz = floorf((p.z - origin.z) * inv_cell_size);
    if (!(fx >= 0.0f && fy >= 0.0f && fz >= 0.0f && fx < nx && fy < ny && fz < nz)) return cell_count();
    return key(static_cast<int>(fx), static_cast<int>(fy), static_cast<int>(fz));
  }
};

// Sorted particles and the first particle of each cell: cell c holds [cell_start[c], cell_start[c+1]).
struct GridView {
  GridGeometry geometry;
  const Vec3* x;               // positions in cell order
  const uint32_t* cell_start;  // cell_count() + 1 entries
};

// Calls row(begin, end) for each of the 9 rows of 3 cells around p: the three cells of a row
// along x are adjacent in key order, so each row is one contiguous range of the grid's points.
template <class Row>
DFPBF_HD inline void for_each_row_near(GridView g, Vec3 p, Row&& row) {
  const GridGeometry& geo = g.geometry;
  const int cx = geo.cell_coord(p.x, geo.origin.x);
  const int cy = geo.cell_coord(p.y, geo.origin.y);
  const int cz = geo.cell_coord(p.z, geo.origin.z);
  const int x0 = cx - 1 < 0 ? 0 : cx - 1;
  const int x1 = cx + 1 >= geo.nx ? geo.nx - 1 : cx + 1;
  if (x0 > x1) return;
  for (int iz = cz - 1; iz <= cz + 1; ++iz) {
    if (iz < 0 || iz >= geo.nz) continue;
    for (int iy = cy - 1; iy <= cy + 1; ++iy) {
      if (iy < 0 || iy >= geo.ny) continue;
      row(g.cell_start[geo.key(x0, iy, iz)], g.cell_start[geo.key(x1, iy, iz) + 1]);
    }
  }
}

// Calls f(j) for every particle j of the grid with |x_j - p| < radius.
template <class F>
DFPBF_HD inline void for_each_point_near(GridView g, Vec3 p, float radius2, F&& f) {
  for_each_row_near(g, p, [&](uint32_t begin, uint32_t end) {
    for (uint32_t j = begin; j < end; ++j) {
      if (length_squared(p - g.x[j]) < radius2) f(j);
    }
  });
}

// The same walk shared by the lanes of a group (neighbour_lanes.cuh): a row's candidates go in
// rounds of `stride`, lane l testing the l-th of each round, and f(j, k) gets each hit j (within
// the radius and kept by keep(j)) with its number k among all hits in for_each_point_near's
// order, so a row filled at k comes out the same for any number of lanes. Every lane of the
// group must call it; each returns the number of hits.
template <class Lanes, class Keep, class F>
DFPBF_HD inline uint32_t for_each_point_near_numbered(GridView g, Vec3 p, float radius2, const Lanes& lanes,
                                                      Keep&& keep, F&& f) {
  uint32_t found = 0;
  for_each_row_near(g, p, [&](uint32_t begin, uint32_t end) {
    for (uint32_t round = begin; round < end; round += lanes.stride()) {
      const uint32_t j = round + lanes.first();
      const bool hit = j < end && length_squared(p - g.x[j]) < radius2 && keep(j);
      uint32_t hits = 0;
      const uint32_t below = lanes.hits_below(hit, &hits);
      if (hit) f(j, found + below);
      found += hits;
    }
  });
  return found;
}

// One thread's walk that stores its hits as it counts them: every candidate is stored at the
// row's next free slot and the slot advances on a hit, so the loop has no branch on the hit (a
// branch a candidate, taken at random about one time in six, made the fill twice the count's
// time on the CPU). A miss's store is overwritten by the next hit; past `capacity` stores go to
// a sink, so nothing is written outside the row, and the count is still exact. Same entries, same
// order as for_each_point_near_numbered. `skip` is a point to leave out (the particle itself).
DFPBF_HD inline uint32_t store_points_near(GridView g, Vec3 p, float radius2, uint32_t skip, uint32_t* row,
                                           uint32_t capacity) {
  uint32_t found = 0, sink = 0;
  for_each_row_near(g, p, [&](uint32_t begin, uint32_t end) {
    for (uint32_t j = begin; j < end; ++j) {
      const bool hit = (length_squared(p - g.x[j]) < radius2) & (j != skip);
      uint32_t* const slot = found < capacity ? row + found : &sink;
      *slot = j;
      found += hit ? 1u : 0u;
    }
  });
  return found;
}

}  // namespace dfpbf
