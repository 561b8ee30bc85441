// The coarse correction on the CPU (coarse_pressure.cuh, docs/physics.md "The coarse
// correction"): the phases of cuda/phases/coarse_phases.cuh run with the OpenMP launcher, the
// fit summed over cells in their order (the same bits for any number of threads).
#pragma once

#include "cuda/physics/container_clamp.cuh"
#include "cuda/physics/coarse_pressure.cuh"

#include <cstdint>
#include <vector>

namespace dfpbf {

struct CoarseCorrectionInput {
  CoarseGrid grid;
  Neighbourhood nb;       // nb.x is x*, which the correction moves
  uint32_t n;
  int sweeps;
  float omega;
  ContainerClamp clamp;
  float max_correction;   // the trust region, as for every correction
  bool density_current;   // density already holds rho / rho0 at x*: no walk to form it
};

class CpuCoarseCorrection {
 public:
  // Moves x* (nb.x, which must be writable: xp) and writes each particle's rho / rho0 before
  // the move into density (or takes it from there: in.density_current). Returns the move's
  // scale, and adds the trust region's shortened corrections to bound_count.
  double apply(const CoarseCorrectionInput& in, Vec3* xp, float* density, Vec3* delta, uint32_t& bound_count,
               uint32_t& bound_first);

 private:
  std::vector<uint8_t> type_;
  std::vector<float> fill_, source_, diagonal_, ghost_, change_, fit_a_, fit_b_;
  std::vector<float> pressure_;  // kept from step to step: the next solve starts from it
  std::vector<uint32_t> colour_cells_[2];  // the fluid cells of each colour, in key order
};

}  // namespace dfpbf
