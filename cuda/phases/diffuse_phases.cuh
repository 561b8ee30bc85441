// The diffuse particles' phases (cuda/physics/diffuse_particles.cuh), the same functors for the
// OpenMP loops (host/engine/cpu_diffuse.cpp) and the CUDA kernels (cuda/diffuse_device.cu).
#pragma once

#include "cuda/core/host_device.cuh"
#include "cuda/physics/diffuse_particles.cuh"

#include <cstdint>

namespace dfpbf {

// Step 1: every fluid particle's outward surface normal.
struct SurfaceNormalPhase {
  Neighbourhood nb;
  Vec3* normal;
  DFPBF_HD void operator()(uint32_t i) const { normal[i] = surface_normal(i, nb); }
};

// Step 2: how many diffuse particles fluid particle i emits (count has n + 1 entries; the
// last, 0, becomes the total under the exclusive scan).
struct EmissionCountPhase {
  Neighbourhood nb;
  const Vec3* v;
  const Vec3* normal;
  const uint32_t* id;
  DiffuseParams p;
  uint32_t* count;
  uint32_t n;
  DFPBF_HD void operator()(uint32_t i) const {
    count[i] = i < n ? emission_count(expected_emission(i, nb, v, normal, p), id[i], p.step) : 0u;
  }
};

// Step 3: diffuse particle k classified and moved; alive[k] 1 if it stays (alive has count + 1
// entries, the last 0, for the scan that gives each survivor its slot).
struct AdvanceDiffusePhase {
  GridView fluid;
  const Vec3* v;
  SphKernel kernel;
  DiffuseParams p;
  DiffuseParticle* d;
  uint32_t* alive;
  uint32_t count;
  DFPBF_HD void operator()(uint32_t k) const {
    alive[k] = k < count && advance_diffuse(d[k], fluid, v, kernel, p) ? 1u : 0u;
  }
};

// The survivors, in their order, to the front of `out`.
struct CompactDiffusePhase {
  const DiffuseParticle* in;
  const uint32_t* alive;
  const uint32_t* slot;  // the exclusive scan of alive
  DiffuseParticle* out;
  DFPBF_HD void operator()(uint32_t k) const {
    if (alive[k]) out[slot[k]] = in[k];
  }
};

// Step 4: fluid particle i's emissions at base + first[i] + k, those from `capacity` on dropped.
struct EmitPhase {
  const Vec3* x;
  const Vec3* v;
  const uint32_t* id;
  const uint32_t* count;
  const uint32_t* first;  // the exclusive scan of count
  uint32_t base;          // diffuse particles alive before the emission
  DiffuseParams p;
  DiffuseParticle* out;
  DFPBF_HD void operator()(uint32_t i) const {
    for (uint32_t k = 0; k < count[i]; ++k) {
      const uint32_t slot = base + first[i] + k;
      if (slot >= p.capacity) return;
      out[slot] = emitted_particle(x[i], v[i], id[i], k, p);
    }
  }
};

}  // namespace dfpbf
