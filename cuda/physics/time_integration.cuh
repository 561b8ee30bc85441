// The explicit parts of Algorithm A4: gravity and the predicted position (lines 1-3), and the
// velocity from the corrected position (line 8).
#pragma once

#include "cuda/core/host_device.cuh"
#include "cuda/core/vec3.cuh"
#include "cuda/physics/container_clamp.cuh"

namespace dfpbf {

// v += dt g; x* = x + dt v, kept inside the container (docs/physics.md step 1). Why the clamp
// here and not only after the density iterations: alpha (eq. 11) is computed once a step at x*,
// and reused by every density and velocity iteration. A fast particle predicted onto or through
// a wall sees the wall's boundary gradients cancel there (no fluid neighbours, |sum_b V_b grad
// W_ib| ~ 0), gets alpha ~ -1/epsilon, is then put back one radius inside by the clamp, where its
// real gradient is some hundred times larger, and the velocity solver's lambda^v = C^v alpha
// throws it out at hundreds of m/s (seen with two blocks thrown at each other at 4 m/s:
// alpha D0 = -95, 59 boundary neighbours, Delta v dt = 78 r in one iteration).
DFPBF_HD inline void predict_position(Vec3& v, Vec3 x, Vec3& x_pred, Vec3 gravity, float dt,
                                      const ContainerClamp& clamp) {
  v += dt * gravity;
  x_pred = clamp_to_container(x + dt * v, clamp);
}

// DFSPH's position update, x* = x + dt v ([BK17] Algorithm 1), with the same container clamp; a
// particle the clamp held back keeps the velocity it actually moved with, so that it does not
// press on into the wall step after step. (Only there: (x* - x) / dt everywhere would add the
// float rounding of x to every velocity.)
DFPBF_HD inline void advect_position(Vec3& v, Vec3 x, Vec3& x_pred, float dt, const ContainerClamp& clamp) {
  const Vec3 free = x + dt * v;
  const Vec3 held = clamp_to_container(free, clamp);
  if (held.x != free.x || held.y != free.y || held.z != free.z) v = (1.0f / dt) * (held - x);
  x_pred = held;
}

DFPBF_HD inline Vec3 velocity_from_positions(Vec3 x_old, Vec3 x_new, float inv_dt) {
  return inv_dt * (x_new - x_old);
}

}  // namespace dfpbf
