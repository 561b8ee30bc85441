// Builds the body clamp's surfaces (body_surfaces.h) from the bodies' placed meshes.
#pragma once

#include "engine/body_surfaces.h"
#include "scene/mesh.h"

#include <cstdint>
#include <vector>

namespace dfpbf {

struct BodyMesh {
  uint32_t body;              // its id in the boundary set
  const TriangleMesh* mesh;   // closed and consistently oriented (the scene loader checks)
};

// `band` (m): how far from a surface the distance is resolved; each grid's cells are at least
// that large and at most 64^3 a body.
BodySurfaces build_body_surfaces(const std::vector<BodyMesh>& meshes, float band);

}  // namespace dfpbf
