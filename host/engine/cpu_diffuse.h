// The diffuse particles (spray, foam, bubbles) on the CPU backend: the phases of
// cuda/phases/diffuse_phases.cuh in OpenMP loops, the scans serial. Render-only: nothing here
// acts on the fluid.
#pragma once

#include "cuda/physics/diffuse_particles.cuh"

#include <cstdint>
#include <vector>

namespace dfpbf {

class CpuDiffuse {
 public:
  // One step of diffuse particles over n fluid particles (state in grid order, their neighbour
  // rows and grid).
  void update(const DiffuseParams& p, const Neighbourhood& nb, GridView grid, const Vec3* v, const uint32_t* id,
              uint32_t n);
  const std::vector<DiffuseParticle>& particles() const { return d_; }

 private:
  std::vector<DiffuseParticle> d_, scratch_;
  std::vector<Vec3> normal_;
  std::vector<uint32_t> alive_, slot_, count_, first_;
};

}  // namespace dfpbf
