// A rigid body as the renderer draws it: a closed triangle mesh in its own coordinates, in one
// colour, placed in the world each frame by a model matrix (FrameRenderer::set_meshes and
// set_mesh_transforms). No GL types here.
#pragma once

#include "cuda/core/vec3.cuh"
#include "render/colour_map.h"

#include <array>
#include <cstdint>
#include <vector>

namespace dfpbf::render {

struct RenderMesh {
  std::vector<Vec3> vertices;       // mesh coordinates, m
  std::vector<uint32_t> triangles;  // 3 indices a triangle, counter-clockwise seen from outside
  Rgb colour = kBodyColour;
};

// A 4x4 column-major model matrix as 16 floats (glm's layout: element [4 * column + row]),
// mapping mesh coordinates to world. Rigid with a uniform positive scale: its upper 3x3 also
// turns the normals.
using ModelMatrix = std::array<float, 16>;

constexpr ModelMatrix kIdentityModelMatrix{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};

}  // namespace dfpbf::render
