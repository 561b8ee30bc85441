// Triangle meshes of rigid bodies (issue 17, paper section 4.2): read from Wavefront OBJ through
// tinyobjloader (the Debian package), checked to be closed and consistently oriented, since a
// body's volume, mass and inertia come from its surface, and placed with a translation, a
// rotation and a scale from the scene.
#pragma once

#include <glm/vec3.hpp>

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace dfpbf {

class MeshError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct TriangleMesh {
  std::vector<glm::dvec3> vertices;
  std::vector<std::array<uint32_t, 3>> triangles;  // counter-clockwise seen from outside
};

// Every face triangulated (fans). Throws MeshError naming the file: unreadable, not OBJ, no
// triangles, an index out of range.
TriangleMesh load_obj_mesh(const std::string& path);

// Closed (every edge shared by exactly two triangles) and consistently oriented (each directed
// edge once, so that its reverse belongs to the neighbour), with no degenerate triangle. Throws
// MeshError naming `origin` and the first bad edge in the file's triangle order, with its
// vertices' 1-based OBJ indices and positions.
void check_closed_and_oriented(const TriangleMesh& mesh, const std::string& origin);

// Scale about the origin, then rotate (degrees about x, then y, then z), then translate.
struct MeshPlacement {
  glm::dvec3 translation{0.0};
  glm::dvec3 rotation_degrees{0.0};
  double scale = 1.0;
};
TriangleMesh placed(const TriangleMesh& mesh, const MeshPlacement& placement);

// Signed volume enclosed (divergence theorem: positive for an outward orientation), m^3, and the
// surface area, m^2.
double mesh_volume(const TriangleMesh& mesh);
double mesh_area(const TriangleMesh& mesh);

}  // namespace dfpbf
