// The rigid bodies' meshes as the body clamp reads them (cuda/physics/surface_distance.cuh):
// every body's triangles with their pseudo-normals, in its rest frame (the placed mesh at
// t = 0), and a grid per body that lists the triangles near each cell. Built once from the
// sampled scene; both backends hold it beside the boundary set, unchanged while bodies move.
#pragma once

#include "cuda/physics/surface_distance.cuh"
#include <cstdint>
#include <vector>

namespace dfpbf {

struct TriangleMesh;  // scene/mesh.h

struct BodySurfaces {
  std::vector<SurfaceTriangle> triangles;
  std::vector<SurfaceGrid> grids;
  std::vector<uint32_t> cell_start;
  std::vector<uint32_t> cell_triangles;
  float band = 0.0f;

  bool empty() const { return grids.empty(); }
  BodySurfacesView view() const {
    return BodySurfacesView{triangles.data(), grids.data(), cell_start.data(), cell_triangles.data(),
                            static_cast<uint32_t>(grids.size()), band};
  }
};

struct BodyMesh {
  uint32_t body;              // its id in the boundary set
  const TriangleMesh* mesh;   // closed and consistently oriented (the scene loader checks)
};

// `band` (m): how far from a surface the distance is resolved; each grid's cells are at least
// that large and at most 64^3 a body.
BodySurfaces build_body_surfaces(const std::vector<BodyMesh>& meshes, float band);

}  // namespace dfpbf
