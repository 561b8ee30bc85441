// The explicit parts of Algorithm A4: gravity and the predicted position (lines 1-3), and the
// velocity from the corrected position (line 8).
#pragma once

#include "cuda/core/host_device.cuh"
#include "cuda/core/vec3.cuh"

namespace dfpbf {

DFPBF_HD inline void predict_position(Vec3& v, Vec3 x, Vec3& x_pred, Vec3 gravity, float dt) {
  v += dt * gravity;
  x_pred = x + dt * v;
}

DFPBF_HD inline Vec3 velocity_from_positions(Vec3 x_old, Vec3 x_new, float inv_dt) {
  return inv_dt * (x_new - x_old);
}

}  // namespace dfpbf
