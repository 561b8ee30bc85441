// The fluid kept outside the static bodies (docs/physics.md, step 4.7): their collision
// response, as the container clamp is the walls'. A single layer of boundary particles pushes
// through its density terms only, and a wave that hits a body hard leaves particles between or
// behind its samples. After the density solve, the body particle b nearest to fluid particle i in
// its boundary row stands for the body's surface there: f_b, its to_surface, runs from x_b to its
// mesh face along the face's outward normal n_b (|f_b| is about the layer's inset), so the face is
// the plane (x - x_b) . n_b = |f_b|. Where x*_i lies inside that plane, it moves out along n_b to
// the margin beyond it. A margin of 0.05 r puts a clamped centre clearly outside the mesh despite
// float rounding and the curvature between samples; water under load keeps about 0.65 r out of
// the face, so the clamp touches only what the density solve let in (pushing what lay less than
// 0.1 r out as well held the loaded water away from a submerged box's bottom). A zero f_b
// (the container's, a dynamic body's particles) means no clamp there: against a moving body the
// clamp is a stiff contact felt a step late, which made floating bodies bounce. The push is a
// momentum m dx / dt the fluid takes from the body: BoundaryReactionPhase adds its reaction to
// the body's impulse.
#pragma once

#include "cuda/core/host_device.cuh"
#include "cuda/core/vec3.cuh"
#include "cuda/physics/neighbour_lanes.cuh"
#include "cuda/physics/neighbourhood.cuh"

#include <cstdint>

namespace dfpbf {

constexpr uint32_t kNoBody = 0xffffffffu;

struct BodyPush {
  Vec3 dx{0.0f, 0.0f, 0.0f};
  uint32_t body = kNoBody;  // the body pushed against; kNoBody where nothing moved
};

// `to_surface` and `boundary_body` are the boundary set's (grid order); the container (body 0)
// has its own clamp. The nearest is the first of equal distances in the row's order.
DFPBF_HD inline BodyPush body_clamp_push(uint32_t i, const Neighbourhood& nb, const Vec3* to_surface,
                                         const uint32_t* boundary_body, float margin) {
  const Vec3 xi = nb.x[i];
  float best = 3.4e38f;
  uint32_t nearest = kNoBody;
  for_each_neighbour(nb.boundary, i, SingleLane{}, [&](uint32_t b) {
    if (boundary_body[b] == 0) return;
    const float d2 = length_squared(xi - nb.boundary_x[b]);
    if (d2 < best) {
      best = d2;
      nearest = b;
    }
  });
  BodyPush p;
  if (nearest == kNoBody) return p;
  const Vec3 f = to_surface[nearest];
  const float offset = sqrtf(length_squared(f));
  if (!(offset > 0.0f)) return p;
  const Vec3 n = (1.0f / offset) * f;
  const float s = dot(xi - nb.boundary_x[nearest], n) - offset;  // out of the face
  if (s >= 0.0f) return p;
  p.dx = (margin - s) * n;
  p.body = boundary_body[nearest];
  return p;
}

}  // namespace dfpbf
