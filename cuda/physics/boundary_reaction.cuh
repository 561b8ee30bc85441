// The force of the fluid on a body: the reaction of the boundary terms of the solvers
// (docs/physics.md, "Forces on bodies"). In a (sub-)step of dt each density iteration moves
// fluid particle i by (1 + omega) lambda_i sum_b V_b grad W_ib (eq. 12/13) and each velocity
// iteration changes its velocity by (1 + omega) lambda^v_i sum_b V_b grad W_ib (eq. 20/21). With
// Lambda_i and Lambda^v_i the sums of the multipliers as applied over the sub-step, boundary
// particle b takes the impulse
//   J_ib = -m (Lambda_i / dt + Lambda^v_i) V_b grad W_ib,    m = rho0 V,
// the momentum the fluid particle gained from it, with grad W_ib at the sub-step's final x*.
// Summed over the particles of one body: its impulse, and the moment sum x_b x J_ib about the
// origin.
#pragma once

#include "cuda/core/host_device.cuh"
#include "cuda/core/vec3.cuh"
#include "cuda/physics/neighbour_lanes.cuh"
#include "cuda/physics/neighbourhood.cuh"

#include <cstdint>

namespace dfpbf {

struct ReactionImpulse {
  Vec3 impulse;  // N s
  Vec3 moment;   // N m s, about the origin
};

// `weight` is m (Lambda_i / dt + Lambda^v_i) of particle i; only boundary particles of `body`.
template <class Lanes = SingleLane>
DFPBF_HD inline ReactionImpulse boundary_reaction(uint32_t i, const Neighbourhood& nb, const uint32_t* boundary_body,
                                                  uint32_t body, float weight, const Lanes& lanes = Lanes{}) {
  const Vec3 xi = nb.x[i];
  Vec3 impulse{0.0f, 0.0f, 0.0f}, moment{0.0f, 0.0f, 0.0f};
  for_each_neighbour(nb.boundary, i, lanes, [&](uint32_t b) {
    if (boundary_body[b] != body) return;
    const Vec3 xb = nb.boundary_x[b];
    const Vec3 xib = xi - xb;
    const Vec3 j = (-weight * nb.boundary_volume[b]) * nb.kernel.grad(xib, length_squared(xib));
    impulse += j;
    moment += cross(xb, j);
  });
  return ReactionImpulse{lanes.sum(impulse), lanes.sum(moment)};
}

}  // namespace dfpbf
