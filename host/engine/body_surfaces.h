// The rigid bodies' meshes as the body clamp reads them (cuda/physics/surface_distance.cuh):
// every body's triangles with their pseudo-normals, in its rest frame (the placed mesh at
// t = 0), and a grid per body that lists the triangles near each cell. Built once from the
// sampled scene (body_surface_builder.h); both backends hold it beside the boundary set,
// unchanged while bodies move. Plain data: the CUDA backend uploads it as it is.
#pragma once

#include "cuda/physics/surface_distance.cuh"

#include <cstdint>
#include <vector>

namespace dfpbf {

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

}  // namespace dfpbf
