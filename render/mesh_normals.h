// A RenderMesh with a normal at every vertex, as the mesh renderer uploads it. Normals are
// smoothed across edges whose faces meet at less than the crease angle and split where they
// meet at more: a torus or a lighthouse tower looks round while a box keeps its flat faces and
// sharp edges (a vertex on a crease is repeated, once with each side's normal). No GL here.
#pragma once

#include "render/render_mesh.h"

#include <cstdint>
#include <string>
#include <vector>

namespace dfpbf::render {

// Faces meeting at more than this (degrees between their normals) keep their own normals.
constexpr float kCreaseAngleDeg = 40.0f;

struct MeshWithNormals {
  std::vector<float> vertices;      // x, y, z, nx, ny, nz a vertex (unit normals)
  std::vector<uint32_t> triangles;  // into vertices, the input's winding kept
  static constexpr int kFloatsPerVertex = 6;
  std::size_t vertex_count() const { return vertices.size() / kFloatsPerVertex; }
};

// Throws RenderError (naming `what` and the first bad triangle) when the index count is not a
// multiple of 3 or an index is past the vertices.
MeshWithNormals with_normals(const RenderMesh& mesh, const std::string& what, float crease_angle_deg = kCreaseAngleDeg);

}  // namespace dfpbf::render
