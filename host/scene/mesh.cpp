#include "scene/mesh.h"

#include <glm/glm.hpp>
#include <tiny_obj_loader.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <utility>

namespace dfpbf {

namespace {

std::string vertex_text(const TriangleMesh& m, uint32_t v) {
  char buf[160];
  const glm::dvec3& p = m.vertices[v];
  std::snprintf(buf, sizeof buf, "v%u (%.6g, %.6g, %.6g)", v + 1, p.x, p.y, p.z);
  return buf;
}

std::string edge_text(const TriangleMesh& m, uint32_t a, uint32_t b) {
  return vertex_text(m, a) + " - " + vertex_text(m, b);
}

glm::dmat3 rotation(const glm::dvec3& degrees) {
  const glm::dvec3 r = glm::radians(degrees);
  const double cx = std::cos(r.x), sx = std::sin(r.x), cy = std::cos(r.y), sy = std::sin(r.y);
  const double cz = std::cos(r.z), sz = std::sin(r.z);
  // glm matrices are column-major: columns listed.
  const glm::dmat3 rx(1, 0, 0, 0, cx, sx, 0, -sx, cx);
  const glm::dmat3 ry(cy, 0, -sy, 0, 1, 0, sy, 0, cy);
  const glm::dmat3 rz(cz, sz, 0, -sz, cz, 0, 0, 0, 1);
  return rz * ry * rx;
}

}  // namespace

TriangleMesh load_obj_mesh(const std::string& path) {
  tinyobj::ObjReaderConfig config;
  config.triangulate = true;
  tinyobj::ObjReader reader;
  if (!reader.ParseFromFile(path, config)) {
    std::string why = reader.Error();
    while (!why.empty() && (why.back() == '\n' || why.back() == '\r')) why.pop_back();
    throw MeshError(path + ": cannot read the mesh: " + (why.empty() ? "not an OBJ file" : why));
  }
  TriangleMesh m;
  const auto& v = reader.GetAttrib().vertices;
  for (std::size_t k = 0; k + 2 < v.size(); k += 3) m.vertices.emplace_back(v[k], v[k + 1], v[k + 2]);
  for (const tinyobj::shape_t& shape : reader.GetShapes()) {
    const auto& idx = shape.mesh.indices;
    for (std::size_t k = 0; k + 2 < idx.size(); k += 3) {
      std::array<uint32_t, 3> t{};
      for (int c = 0; c < 3; ++c) {
        const int i = idx[k + static_cast<std::size_t>(c)].vertex_index;
        if (i < 0 || static_cast<std::size_t>(i) >= m.vertices.size())
          throw MeshError(path + ": a face names vertex " + std::to_string(i + 1) + " of " +
                          std::to_string(m.vertices.size()));
        t[static_cast<std::size_t>(c)] = static_cast<uint32_t>(i);
      }
      m.triangles.push_back(t);
    }
  }
  if (m.triangles.empty()) throw MeshError(path + ": the mesh has no faces");
  return m;
}

void check_closed_and_oriented(const TriangleMesh& m, const std::string& origin) {
  std::map<std::pair<uint32_t, uint32_t>, int> directed;
  for (const auto& t : m.triangles) {
    const glm::dvec3 n = glm::cross(m.vertices[t[1]] - m.vertices[t[0]], m.vertices[t[2]] - m.vertices[t[0]]);
    if (!(glm::length(n) > 0.0))
      throw MeshError(origin + ": degenerate triangle (no area) at edge " + edge_text(m, t[0], t[1]));
    for (int c = 0; c < 3; ++c) ++directed[{t[c], t[(c + 1) % 3]}];
  }
  for (const auto& t : m.triangles) {
    for (int c = 0; c < 3; ++c) {
      const uint32_t a = t[c], b = t[(c + 1) % 3];
      if (directed[{a, b}] > 1)
        throw MeshError(origin + ": not consistently oriented: edge " + edge_text(m, a, b) + " runs the same way in " +
                        std::to_string(directed[{a, b}]) + " triangles (each edge must run once each way)");
      const auto reverse = directed.find({b, a});
      if (reverse == directed.end())
        throw MeshError(origin + ": not closed: edge " + edge_text(m, a, b) +
                        " belongs to one triangle only (or its neighbour faces the other way)");
    }
  }
}

TriangleMesh placed(const TriangleMesh& mesh, const MeshPlacement& p) {
  TriangleMesh out = mesh;
  const glm::dmat3 r = rotation(p.rotation_degrees);
  for (glm::dvec3& v : out.vertices) v = r * (p.scale * v) + p.translation;
  return out;
}

double mesh_volume(const TriangleMesh& m) {
  double six_v = 0.0;
  for (const auto& t : m.triangles)
    six_v += glm::dot(m.vertices[t[0]], glm::cross(m.vertices[t[1]], m.vertices[t[2]]));
  return six_v / 6.0;
}

double mesh_area(const TriangleMesh& m) {
  double a = 0.0;
  for (const auto& t : m.triangles)
    a += 0.5 * glm::length(glm::cross(m.vertices[t[1]] - m.vertices[t[0]], m.vertices[t[2]] - m.vertices[t[0]]));
  return a;
}

}  // namespace dfpbf
