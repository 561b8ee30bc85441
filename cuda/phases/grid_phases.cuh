// The neighbour sets of a step (A4 line 5) as compressed rows, built by two phases: count each
// particle's neighbours into its offset slot (scanned afterwards), then fill the rows in the
// grid's scan order, so the rows do not depend on the number of threads or lanes. Plus the bare pass
// and the boundary volumes, which walk the grid directly.
#pragma once

#include "cuda/core/host_device.cuh"
#include "cuda/physics/bare_neighbour_pass.cuh"
#include "cuda/physics/boundary_volume.cuh"
#include "cuda/physics/grid_cell.cuh"
#include "cuda/physics/rigid_pose.cuh"

#include <cstdint>

namespace dfpbf {

// Lane phases (neighbour_row_phases.cuh): on the GPU L threads share a particle's walk of the
// grid, so the reads of a row's candidates are coalesced. Run over n + 1 particles: slot n gets
// 0, so that the exclusive scan's last value is the total.
struct CountNeighboursPhase {
  GridView fluid, boundary;
  uint32_t n;
  float h2;
  uint32_t* fluid_count;
  uint32_t* boundary_count;
  template <class Lanes>
  DFPBF_HD void operator()(uint32_t i, const Lanes& lanes, bool writes) const {
    if (i == n) {
      if (writes) {
        fluid_count[n] = 0;
        boundary_count[n] = 0;
      }
      return;
    }
    const Vec3 p = fluid.x[i];
    const auto none = [](uint32_t, uint32_t) {};
    const uint32_t cf = for_each_point_near_numbered(fluid, p, h2, lanes, [&](uint32_t j) { return j != i; }, none);
    const uint32_t cb = for_each_point_near_numbered(boundary, p, h2, lanes, [](uint32_t) { return true; }, none);
    if (!writes) return;
    fluid_count[i] = cf;
    boundary_count[i] = cb;
  }
};

// Every lane writes its own hits, at their numbers in the row: the rows are the same entries in
// the same order as one thread's walk.
struct FillNeighboursPhase {
  GridView fluid, boundary;
  float h2;
  const uint32_t* fluid_offsets;
  uint32_t* fluid_indices;
  const uint32_t* boundary_offsets;
  uint32_t* boundary_indices;
  template <class Lanes>
  DFPBF_HD void operator()(uint32_t i, const Lanes& lanes, bool writes) const {
    const bool group_writes = lanes.group_writes(writes);  // false: a group repeating the last particle
    const Vec3 p = fluid.x[i];
    uint32_t* const frow = fluid_indices + fluid_offsets[i];
    uint32_t* const brow = boundary_indices + boundary_offsets[i];
    for_each_point_near_numbered(fluid, p, h2, lanes, [&](uint32_t j) { return j != i; },
                                 [&](uint32_t j, uint32_t k) { if (group_writes) frow[k] = j; });
    for_each_point_near_numbered(boundary, p, h2, lanes, [](uint32_t) { return true; },
                                 [&](uint32_t b, uint32_t k) { if (group_writes) brow[k] = b; });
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
