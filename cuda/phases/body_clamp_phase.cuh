// Step 4.7 (body_clamp.cuh): x*_i moved out of the rigid bodies, x_i with it less dt dv, so that
// step 5's velocity (x*_i - x_i) / dt is the particle's velocity plus dv. Where `push` is set
// (forces collected) dt dv and its body are kept for BoundaryReactionPhase, one a sub-step.
#pragma once

#include "cuda/core/host_device.cuh"
#include "cuda/core/vec3.cuh"
#include "cuda/physics/body_clamp.cuh"

#include <cstdint>

namespace dfpbf {

struct BodyClampPhase {
  Vec3* xp;
  Vec3* x;
  BodySurfacesView surfaces;
  const BodyPose* poses;  // by body id
  float margin, dt;
  Vec3* push;
  uint32_t* push_body;
  DFPBF_HD void operator()(uint32_t i) const {
    const Vec3 vi = (1.0f / dt) * (xp[i] - x[i]);
    const BodyPush p = body_clamp_push(xp[i], vi, surfaces, poses, margin);
    if (p.body != kNoBody) {
      xp[i] += p.dx;
      x[i] += p.dx - dt * p.dv;
    }
    if (push) {
      push[i] = dt * p.dv;
      push_body[i] = p.body;
    }
  }
};

}  // namespace dfpbf
