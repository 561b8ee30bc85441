// The neighbour sets of a step (A4 line 5) as compressed rows, built by two phases: count each
// particle's neighbours into its offset slot (scanned afterwards), then fill the rows in the
// grid's scan order, so the rows do not depend on the number of threads or lanes. On the CPU
// (and on the GPU with DFPBF_CUDA_ROW_SCRATCH=1) the count keeps the hits it walks and the fill
// copies them (RowScratch). Plus the bare pass and the boundary volumes, which walk the grid
// directly.
#pragma once

#include "cuda/core/host_device.cuh"
#include "cuda/physics/bare_neighbour_pass.cuh"
#include "cuda/physics/boundary_volume.cuh"
#include "cuda/physics/grid_cell.cuh"
#include "cuda/physics/neighbour_lanes.cuh"
#include "cuda/physics/rigid_pose.cuh"

#include <cstdint>
#include <type_traits>

namespace dfpbf {

// Lane phases (neighbour_row_phases.cuh): on the GPU L threads share a particle's walk of the
// grid, so the reads of a row's candidates are coalesced. Run over n + 1 particles: slot n gets
// 0, so that the exclusive scan's last value is the total.
// With a scratch, the count also keeps each particle's first `capacity` hits in a scratch row of
// its own, so that the fill copies them instead of walking the cells again (the walk is most of
// the fill's time); a row longer than that is walked again by the fill. The CPU's scratch holds
// one block of particles; the GPU's, where DFPBF_CUDA_ROW_SCRATCH=1, every particle.
struct RowScratch {
  uint32_t* fluid = nullptr;     // block * fluid_capacity, row k for particle first + k; null: none
  uint32_t* boundary = nullptr;  // block * boundary_capacity
  uint32_t fluid_capacity = 0, boundary_capacity = 0;
};

// The scratch rows' lengths, on both backends (a particle at rest density has about 34 fluid
// neighbours, h = 4 r).
constexpr uint32_t kRowScratchFluid = 48, kRowScratchBoundary = 64;

// Particle first + k, into its counts at fluid_count[k] and boundary_count[k].
struct CountNeighboursPhase {
  GridView fluid, boundary;
  uint32_t n;
  float h2;
  uint32_t* fluid_count;
  uint32_t* boundary_count;
  RowScratch scratch{};
  uint32_t first = 0;
  template <class Lanes>
  DFPBF_HD void operator()(uint32_t k, const Lanes& lanes, bool writes) const {
    const uint32_t i = first + k;
    if (i == n) {
      if (writes) {
        fluid_count[k] = 0;
        boundary_count[k] = 0;
      }
      return;
    }
    const Vec3 p = fluid.x[i];
    if constexpr (std::is_same_v<Lanes, SingleLane>) {
      if (scratch.fluid) {
        fluid_count[k] = store_points_near(fluid, p, h2, i, scratch.fluid + std::size_t{k} * scratch.fluid_capacity,
                                           scratch.fluid_capacity);
        boundary_count[k] = store_points_near(boundary, p, h2, 0xffffffffu,
                                              scratch.boundary + std::size_t{k} * scratch.boundary_capacity,
                                              scratch.boundary_capacity);
        return;
      }
    }
    // Each lane keeps its own hits at their numbers in the row (a group repeating the last
    // particle keeps none); the test of `scratch.fluid` is the same for every lane of a group.
    uint32_t *fs = nullptr, *bs = nullptr;
    if (scratch.fluid && lanes.group_writes(writes)) {
      fs = scratch.fluid + std::size_t{k} * scratch.fluid_capacity;
      bs = scratch.boundary + std::size_t{k} * scratch.boundary_capacity;
    }
    const uint32_t fcap = scratch.fluid_capacity, bcap = scratch.boundary_capacity;
    const uint32_t cf = for_each_point_near_numbered(fluid, p, h2, lanes, [&](uint32_t j) { return j != i; },
                                                     [&](uint32_t j, uint32_t m) { if (fs && m < fcap) fs[m] = j; });
    const uint32_t cb = for_each_point_near_numbered(boundary, p, h2, lanes, [](uint32_t) { return true; },
                                                     [&](uint32_t b, uint32_t m) { if (bs && m < bcap) bs[m] = b; });
    if (!writes) return;
    fluid_count[k] = cf;
    boundary_count[k] = cb;
  }
};

DFPBF_HD inline void copy_row(const uint32_t* from, uint32_t length, uint32_t* to) {
  for (uint32_t k = 0; k < length; ++k) to[k] = from[k];
}

// Every lane writes its own hits, at their numbers in the row: the rows are the same entries in
// the same order as one thread's walk.
struct FillNeighboursPhase {
  GridView fluid, boundary;
  float h2;
  const uint32_t* fluid_offsets;
  uint32_t* fluid_indices;
  const uint32_t* boundary_offsets;
  uint32_t* boundary_indices;
  RowScratch scratch{};
  uint32_t first = 0;  // the phase's k is particle first + k
  template <class Lanes>
  DFPBF_HD void operator()(uint32_t k, const Lanes& lanes, bool writes) const {
    const uint32_t i = first + k;
    const bool group_writes = lanes.group_writes(writes);  // false: a group repeating the last particle
    const Vec3 p = fluid.x[i];
    uint32_t* const frow = fluid_indices + fluid_offsets[i];
    uint32_t* const brow = boundary_indices + boundary_offsets[i];
    if constexpr (std::is_same_v<Lanes, SingleLane>) {
      if (scratch.fluid) {
        const uint32_t lf = fluid_offsets[i + 1] - fluid_offsets[i], lb = boundary_offsets[i + 1] - boundary_offsets[i];
        if (lf <= scratch.fluid_capacity)
          copy_row(scratch.fluid + std::size_t{k} * scratch.fluid_capacity, lf, frow);
        else
          store_points_near(fluid, p, h2, i, frow, lf);
        if (lb <= scratch.boundary_capacity)
          copy_row(scratch.boundary + std::size_t{k} * scratch.boundary_capacity, lb, brow);
        else
          store_points_near(boundary, p, h2, 0xffffffffu, brow, lb);
        return;
      }
    }
    // A row that fit its scratch is copied, lane l taking entries l, l + L, ...; the others are
    // walked again. Both tests give the same answer on every lane of a group (one particle).
    const uint32_t lf = fluid_offsets[i + 1] - fluid_offsets[i], lb = boundary_offsets[i + 1] - boundary_offsets[i];
    if (scratch.fluid && lf <= scratch.fluid_capacity) {
      const uint32_t* const from = scratch.fluid + std::size_t{k} * scratch.fluid_capacity;
      for (uint32_t m = lanes.first(); m < lf; m += lanes.stride())
        if (group_writes) frow[m] = from[m];
    } else {
      for_each_point_near_numbered(fluid, p, h2, lanes, [&](uint32_t j) { return j != i; },
                                   [&](uint32_t j, uint32_t m) { if (group_writes) frow[m] = j; });
    }
    if (scratch.boundary && lb <= scratch.boundary_capacity) {
      const uint32_t* const from = scratch.boundary + std::size_t{k} * scratch.boundary_capacity;
      for (uint32_t m = lanes.first(); m < lb; m += lanes.stride())
        if (group_writes) brow[m] = from[m];
    } else {
      for_each_point_near_numbered(boundary, p, h2, lanes, [](uint32_t) { return true; },
                                   [&](uint32_t b, uint32_t m) { if (group_writes) brow[m] = b; });
    }
  }
};

// Benchmarks: the least any solver iteration can cost (bare_neighbour_pass.cuh).
struct BareNeighbourPhase {
  GridView fluid;
  SphKernel kernel;
  float* out;
  DFPBF_HD void operator()(uint32_t i) const { out[i] = bare_neighbour_sum(i, fluid, kernel); }
};

// gamma / sum_k W_bk (boundary_volume.cuh, docs/physics.md "Boundary volume").
struct BoundaryVolumePhase {
  GridView boundary;
  const uint32_t* body;
  SphKernel kernel;
  float gamma;
  float* volume;
  DFPBF_HD void operator()(uint32_t b) const { volume[b] = gamma * boundary_volume(b, boundary, body, kernel); }
};

// A rigid body's boundary particles at their body's pose (docs/physics.md, "Rigid bodies", step
// 5; rigid_pose.cuh), from their positions x0 in the set as it was given.
struct RigidBoundaryPhase {
  const Vec3* x0;
  const uint32_t* body;
  const BodyPose* poses;
  Vec3* x;
  Vec3* v;
  DFPBF_HD void operator()(uint32_t b) const {
    const BodyPose& p = poses[body[b]];
    const Vec3 xb = posed_position(p, x0[b]);
    x[b] = xb;
    v[b] = posed_velocity(p, xb);
  }
};

}  // namespace dfpbf
