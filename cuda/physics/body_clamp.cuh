// The fluid kept outside the rigid bodies (docs/physics.md, step 4.7): their collision response,
// as the container clamp is the walls'. A single layer of boundary particles pushes through its
// density terms only, and a wave that hits a body hard leaves particles between or behind its
// samples. After the density solve, a body particle b near fluid particle i in its boundary row
// stands for the body's surface there (which one: body_clamp_push): f_b, its to_surface, runs
// from x_b to its mesh face along the face's outward normal n_b (|f_b| is about the layer's
// inset), so the face is the plane (x - x_b) . n_b = |f_b|. Where x*_i lies inside that plane or
// less than the margin beyond it, it moves out along n_b to the margin. A margin of 0.05 r keeps a clamped centre
// clearly outside the mesh despite float rounding and the curvature between samples (on the
// lifebuoy's saddle-shaped inner side a centre just outside the nearest sample's plane was
// 4e-5 m inside the mesh); water under load keeps about 0.65 r out of the face, so the clamp
// touches only what the density solve let in. A zero f_b (the container's particles) means no
// clamp there.
// The move is a projection, not a force: the particle's start moves with it, so its velocity this
// step is what it was, less the part that ran into the face relative to the body (an inelastic
// contact: dv = -min(0, (v_i - v_b) . n_b) n_b). That velocity change is the momentum m dv the
// fluid takes from the body; BoundaryReactionPhase adds its reaction to the body's impulse. (The
// first clamp gave the particle the velocity of its move, dx / dt, and the body its reaction
// -m dx / dt: a stiff contact felt a step late, which made floating bodies bounce, so it was kept
// off dynamic bodies, and the water that got into the lifebuoy stayed there.)
#pragma once

#include "cuda/core/host_device.cuh"
#include "cuda/core/vec3.cuh"
#include "cuda/physics/neighbour_lanes.cuh"
#include "cuda/physics/neighbourhood.cuh"

#include <cstdint>

namespace dfpbf {

constexpr uint32_t kNoBody = 0xffffffffu;

struct BodyPush {
  Vec3 dx{0.0f, 0.0f, 0.0f};  // the move of x*_i
  Vec3 dv{0.0f, 0.0f, 0.0f};  // the change of the particle's velocity this step
  uint32_t body = kNoBody;    // the body pushed against; kNoBody where nothing moved
};

// How far x_i lies out of sample b's face: the plane (x - x_b) . n_b = |f_b|.
DFPBF_HD inline float out_of_face(Vec3 xi, Vec3 xb, Vec3 f) {
  const float offset = sqrtf(length_squared(f));
  return dot(xi - xb, (1.0f / offset) * f) - offset;
}

// `to_surface` and `boundary_body` are the boundary set's (grid order); the container (body 0)
// has its own clamp. `vi` is particle i's velocity this step, (x*_i - x_i) / dt. The nearest is
// the first of equal distances in the row's order. Near an edge the nearest sample may be one of
// the other face's, whose plane runs through the water beside the body: a particle there, well
// outside, lay a third of r inside that plane, and pushing it round the edge shook a dynamic cube
// at 0.1 m/s on the floor. So the face is that of the sample, among the nearest's body's within
// `reach` (r) more than the nearest's distance, that leaves x_i furthest out, counting only the
// samples on or behind the nearest's plane whose normal turns less than about 95 degrees from
// the nearest's: where the surface turns away from the water (a convex edge or curve) the body
// is the intersection of its faces' half-spaces, and a point is in it only if inside all of them.
// Samples in front of that plane (a concave corner, where the body is the union) do not count:
// the nearest's face decides there. Nor does the far side of a sharper edge: the hull's skin
// curves, and 1.3 r from its sample the plane of the other side of the keel's V (normals 104
// degrees apart) ran 0.14 r off the mesh and left a particle 0.085 r deep in the hull "outside".
DFPBF_HD inline BodyPush body_clamp_push(uint32_t i, const Neighbourhood& nb, const Vec3* to_surface,
                                         const uint32_t* boundary_body, float margin, float reach, Vec3 vi) {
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
  if (nearest == kNoBody || !(length_squared(to_surface[nearest]) > 0.0f)) return p;
  const Vec3 x0 = nb.boundary_x[nearest], f0 = to_surface[nearest];
  const uint32_t body = boundary_body[nearest];
  const float within = sqrtf(best) + reach;
  uint32_t face = nearest;
  float s = out_of_face(xi, x0, f0);
  for_each_neighbour(nb.boundary, i, SingleLane{}, [&](uint32_t b) {
    if (b == nearest || boundary_body[b] != body || !(length_squared(to_surface[b]) > 0.0f)) return;
    if (length_squared(xi - nb.boundary_x[b]) > within * within || dot(nb.boundary_x[b] - x0, f0) > 0.0f) return;
    if (dot(to_surface[b], f0) < -0.1f * sqrtf(length_squared(to_surface[b]) * length_squared(f0))) return;
    const float sb = out_of_face(xi, nb.boundary_x[b], to_surface[b]);
    if (sb > s) {
      s = sb;
      face = b;
    }
  });
  if (s >= margin) return p;
  const Vec3 n = (1.0f / sqrtf(length_squared(to_surface[face]))) * to_surface[face];
  p.dx = (margin - s) * n;
  const Vec3 vb = nb.boundary_v ? nb.boundary_v[face] : Vec3{0.0f, 0.0f, 0.0f};
  const float approach = dot(vi - vb, n);
  if (approach < 0.0f) p.dv = (-approach) * n;
  p.body = body;
  return p;
}

}  // namespace dfpbf
