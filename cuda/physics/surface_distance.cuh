// The signed distance from a point to a rigid body's closed mesh, for the body clamp
// (body_clamp.cuh, docs/physics.md step 4.7): the nearest point of the nearest triangle
// (Ericson, Real-Time Collision Detection, 2005, section 5.1.5), and the side from the
// angle-weighted pseudo-normal of the feature that point lies on (Baerentzen & Aanaes 2005: for
// a closed, consistently oriented mesh, p lies outside exactly where (p - q) . n_feature > 0).
// The triangles are those of the body's placed mesh at t = 0 (the rest frame); a point is
// brought into it by the inverse of the body's pose. A uniform grid over the mesh lists, for each
// cell, every triangle that comes within `band` of the cell, so that one cell's list holds the
// nearest triangle of any point in it whose distance to the surface is at most `band`.
#pragma once

#include "cuda/core/host_device.cuh"
#include "cuda/core/vec3.cuh"

#include <cstdint>

namespace dfpbf {

// Where on a triangle its nearest point to p lies: the face, an edge or a vertex.
enum SurfaceFeature : uint32_t {
  kFace = 0,
  kEdgeAB = 1,
  kEdgeBC = 2,
  kEdgeCA = 3,
  kVertexA = 4,
  kVertexB = 5,
  kVertexC = 6
};

struct SurfaceTriangle {
  Vec3 a, b, c;      // counter-clockwise seen from outside, rest frame
  Vec3 normal[7];    // unit pseudo-normals by SurfaceFeature: the face's; each edge's (the sum of
                     // its two faces' normals); each vertex's (its faces' normals weighted by
                     // their angles there)
};

// One body's grid: cells of `cell` metres from `origin`, dims[0] fastest; its cells are
// cell_start[first_cell ...] of the shared arrays.
struct SurfaceGrid {
  Vec3 origin{0.0f, 0.0f, 0.0f};
  float cell = 1.0f;
  uint32_t dims[3] = {0, 0, 0};
  uint32_t first_cell = 0;
  uint32_t body = 0;  // its id in the boundary set (scene body k is k + 1)
};

struct BodySurfacesView {
  const SurfaceTriangle* triangles = nullptr;
  const SurfaceGrid* grids = nullptr;
  const uint32_t* cell_start = nullptr;      // every grid's cells, then one more entry
  const uint32_t* cell_triangles = nullptr;  // triangle indices, ascending within a cell
  uint32_t count = 0;                        // grids
  float band = 0.0f;                         // m: distances beyond it are not resolved
};

struct ClosestOnTriangle {
  Vec3 q;
  uint32_t feature;
};

DFPBF_HD inline ClosestOnTriangle closest_on_triangle(Vec3 p, const SurfaceTriangle& t) {
  const Vec3 ab = t.b - t.a, ac = t.c - t.a, ap = p - t.a;
  const float d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0.0f && d2 <= 0.0f) return {t.a, kVertexA};
  const Vec3 bp = p - t.b;
  const float d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0.0f && d4 <= d3) return {t.b, kVertexB};
  const float vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0f && d1 >= 0.0f && d3 <= 0.0f) return {t.a + (d1 / (d1 - d3)) * ab, kEdgeAB};
  const Vec3 cp = p - t.c;
  const float d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0.0f && d5 <= d6) return {t.c, kVertexC};
  const float vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0f && d2 >= 0.0f && d6 <= 0.0f) return {t.a + (d2 / (d2 - d6)) * ac, kEdgeCA};
  const float va = d3 * d6 - d5 * d4;
  if (va <= 0.0f && d4 - d3 >= 0.0f && d5 - d6 >= 0.0f)
    return {t.b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (t.c - t.b), kEdgeBC};
  const float denom = 1.0f / (va + vb + vc);
  return {t.a + (vb * denom) * ab + (vc * denom) * ac, kFace};
}

struct SurfacePoint {
  bool found = false;               // the surface lies within `band` of the point
  float distance = 0.0f;            // signed: > 0 outside the body, < 0 inside
  Vec3 closest{0.0f, 0.0f, 0.0f};   // the nearest point of the surface
  Vec3 outward{0.0f, 0.0f, 0.0f};   // unit, from the surface there out of the body
};

// The surface of grid k's body nearest to p0 (rest frame), where it lies within the band. The
// nearest is the first of equal distances in the cell's order.
DFPBF_HD inline SurfacePoint nearest_surface_point(const BodySurfacesView& s, uint32_t k, Vec3 p0) {
  SurfacePoint out;
  const SurfaceGrid& g = s.grids[k];
  const Vec3 rel = (1.0f / g.cell) * (p0 - g.origin);
  if (!(rel.x >= 0.0f && rel.y >= 0.0f && rel.z >= 0.0f)) return out;
  const uint32_t cx = static_cast<uint32_t>(rel.x), cy = static_cast<uint32_t>(rel.y),
                 cz = static_cast<uint32_t>(rel.z);
  if (cx >= g.dims[0] || cy >= g.dims[1] || cz >= g.dims[2]) return out;
  const uint32_t cell = g.first_cell + (cz * g.dims[1] + cy) * g.dims[0] + cx;
  float best = s.band * s.band;
  uint32_t nearest = 0xffffffffu, feature = kFace;
  for (uint32_t j = s.cell_start[cell]; j < s.cell_start[cell + 1]; ++j) {
    const uint32_t t = s.cell_triangles[j];
    const ClosestOnTriangle c = closest_on_triangle(p0, s.triangles[t]);
    const float d2 = length_squared(p0 - c.q);
    if (d2 < best || (nearest == 0xffffffffu && d2 <= best)) {
      best = d2;
      nearest = t;
      feature = c.feature;
      out.closest = c.q;
    }
  }
  if (nearest == 0xffffffffu) return out;
  const Vec3 n = s.triangles[nearest].normal[feature];
  const Vec3 d = p0 - out.closest;
  const float dist = sqrtf(best);
  const float side = dot(d, n) >= 0.0f ? 1.0f : -1.0f;
  out.found = true;
  out.distance = side * dist;
  // On a face, its normal (p0 - q is along it, but rounded where p0 is near the surface). On an
  // edge or a vertex from outside, along p0 - q: it lies in the feature's cone of normals, so the
  // segment from q through p0 stays outside (where p0 is not so near that rounding turns it).
  // From inside, along the feature's pseudo-normal: q - p0 may run into the body again (under
  // the lighthouse's gallery the tower's wall leans in, and from a point just inside the wall's
  // top edge q - p0 points into the gallery); the pseudo-normal points out between the faces.
  const bool along = feature != kFace && side > 0.0f && dist > 1e-3f * s.band;
  out.outward = along ? (1.0f / dist) * d : n;
  return out;
}

}  // namespace dfpbf
