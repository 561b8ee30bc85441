// The fluid kept outside the rigid bodies (docs/physics.md, step 4.7): their collision response,
// as the container clamp is the walls'. A single layer of boundary particles pushes through its
// density terms only, and a wave that hits a body hard leaves particles between or behind its
// samples. After the density solve, each fluid centre x*_i within the band of a body's mesh is
// measured against the mesh itself (surface_distance.cuh: the exact signed distance in the
// body's rest frame); where it lies inside the mesh or less than the margin outside it, it moves
// out along the surface's outward direction there to the margin. A margin of 0.05 r keeps a
// clamped centre clearly outside despite float rounding; water under load keeps about 0.65 r out
// of the mesh, so the clamp touches only what the density solve let in.
// (The clamp before this one stood each body sample's face plane for the surface, which is the
// surface only near the sample: it left centres up to 0.12 r inside the lifebuoy's inner ring,
// whose faces meet at concave edges, 0.74 r inside the lighthouse, and moved water that stood
// outside the hull and the lighthouse: BodyClamp.KeepsTheWaterBeside*.)
// The move is a projection, not a force: the particle's start moves with it, so its velocity this
// step is what it was, less the part that ran into the surface relative to the body there (an
// inelastic contact: dv = -min(0, (v_i - v_b) . n) n). That velocity change is the momentum m dv
// the fluid takes from the body; BoundaryReactionPhase adds its reaction to the body's impulse.
// (The first clamp gave the particle the velocity of its move, dx / dt, and the body its reaction
// -m dx / dt: a stiff contact felt a step late, which made floating bodies bounce.)
#pragma once

#include "cuda/core/host_device.cuh"
#include "cuda/core/vec3.cuh"
#include "cuda/physics/rigid_pose.cuh"
#include "cuda/physics/surface_distance.cuh"

#include <cstdint>

namespace dfpbf {

constexpr uint32_t kNoBody = 0xffffffffu;

struct BodyPush {
  Vec3 dx{0.0f, 0.0f, 0.0f};  // the move of x*_i
  Vec3 dv{0.0f, 0.0f, 0.0f};  // the change of the particle's velocity this step
  uint32_t body = kNoBody;    // the body pushed against; kNoBody where nothing moved
};

// x in the rest frame of the body posed by p (the inverse of posed_position: R^T (x - t)).
DFPBF_HD inline Vec3 rest_position(const BodyPose& p, Vec3 x) {
  const Vec3 d = x - p.translation;
  return p.row[0] * d.x + p.row[1] * d.y + p.row[2] * d.z;
}

constexpr int kBodyClampPasses = 3;

// The push of fluid centre xi (velocity vi this step) out of every body, in body order; poses
// are indexed by body id. Each body measures again after its push, up to kBodyClampPasses
// times: near a concave edge or corner a push out of one face can end less than the margin from
// the other (or, where the faces meet at less than a right angle, inside it). Where two bodies
// push one centre in one step (water caught between them), both moves and velocity changes add,
// and `body` names the last, which takes their sum.
DFPBF_HD inline BodyPush body_clamp_push(Vec3 xi, Vec3 vi, const BodySurfacesView& s, const BodyPose* poses,
                                         float margin) {
  BodyPush p;
  for (uint32_t k = 0; k < s.count; ++k) {
    const BodyPose& pose = poses[s.grids[k].body];
    for (int pass = 0; pass < kBodyClampPasses; ++pass) {
      const Vec3 x0 = rest_position(pose, xi);
      const SurfacePoint sp = nearest_surface_point(s, k, x0);
      if (!sp.found || sp.distance >= margin) break;
      // To the margin out from the surface point, along the outward direction there.
      const Vec3 n = posed_direction(pose, sp.outward);
      const Vec3 dx = posed_direction(pose, sp.closest + margin * sp.outward - x0);
      xi += dx;
      p.dx += dx;
      const Vec3 vb = posed_velocity(pose, posed_position(pose, sp.closest));
      const float approach = dot(vi - vb, n);
      if (approach < 0.0f) {
        p.dv += (-approach) * n;
        vi += (-approach) * n;
      }
      p.body = s.grids[k].body;
    }
  }
  return p;
}

}  // namespace dfpbf
