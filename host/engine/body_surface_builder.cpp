#include "engine/body_surface_builder.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <stdexcept>
#include <utility>

namespace dfpbf {
namespace {

Vec3 to_vec3(const glm::dvec3& v) { return Vec3{static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z)}; }

Vec3 unit(const glm::dvec3& v) {
  const double l = glm::length(v);
  if (!(l > 0.0)) throw std::invalid_argument("build_body_surfaces: a triangle or feature without a normal");
  return to_vec3(v / l);
}

// The pseudo-normals of Baerentzen & Aanaes (2005): each face's unit normal; each edge's, the sum
// of its two faces'; each vertex's, its faces' weighted by their angles at it.
void append_triangles(const TriangleMesh& m, std::vector<SurfaceTriangle>& out) {
  const std::size_t nt = m.triangles.size();
  std::vector<glm::dvec3> face(nt), vertex(m.vertices.size(), glm::dvec3(0.0));
  std::map<std::pair<uint32_t, uint32_t>, glm::dvec3> edge;
  for (std::size_t t = 0; t < nt; ++t) {
    const auto& tri = m.triangles[t];
    const glm::dvec3 n = glm::cross(m.vertices[tri[1]] - m.vertices[tri[0]], m.vertices[tri[2]] - m.vertices[tri[0]]);
    face[t] = glm::normalize(n);
    for (int e = 0; e < 3; ++e) {
      const uint32_t u = tri[e], w = tri[(e + 1) % 3], o = tri[(e + 2) % 3];
      edge[{std::min(u, w), std::max(u, w)}] += face[t];
      const glm::dvec3 d1 = glm::normalize(m.vertices[w] - m.vertices[u]);
      const glm::dvec3 d2 = glm::normalize(m.vertices[o] - m.vertices[u]);
      vertex[u] += std::acos(std::clamp(glm::dot(d1, d2), -1.0, 1.0)) * face[t];
    }
  }
  for (std::size_t t = 0; t < nt; ++t) {
    const auto& tri = m.triangles[t];
    SurfaceTriangle s;
    s.a = to_vec3(m.vertices[tri[0]]);
    s.b = to_vec3(m.vertices[tri[1]]);
    s.c = to_vec3(m.vertices[tri[2]]);
    s.normal[kFace] = to_vec3(face[t]);
    const auto edge_normal = [&](uint32_t u, uint32_t w) { return unit(edge.at({std::min(u, w), std::max(u, w)})); };
    s.normal[kEdgeAB] = edge_normal(tri[0], tri[1]);
    s.normal[kEdgeBC] = edge_normal(tri[1], tri[2]);
    s.normal[kEdgeCA] = edge_normal(tri[2], tri[0]);
    for (int v = 0; v < 3; ++v) s.normal[kVertexA + v] = unit(vertex[tri[v]]);
    out.push_back(s);
  }
}

}  // namespace

BodySurfaces build_body_surfaces(const std::vector<BodyMesh>& meshes, float band) {
  if (!(band > 0.0f)) throw std::invalid_argument("build_body_surfaces: the band must be positive");
  BodySurfaces s;
  s.band = band;
  std::vector<std::vector<uint32_t>> cells;  // every grid's, in order
  for (const BodyMesh& bm : meshes) {
    const TriangleMesh& m = *bm.mesh;
    const uint32_t first_triangle = static_cast<uint32_t>(s.triangles.size());
    append_triangles(m, s.triangles);
    glm::dvec3 lo(1e300), hi(-1e300);
    for (const glm::dvec3& v : m.vertices) lo = glm::min(lo, v), hi = glm::max(hi, v);
    // A cell's margin of two bands beyond the mesh, so that every point within the band of the
    // surface lies in a cell, with room for rounding.
    lo -= glm::dvec3(2.0 * band);
    hi += glm::dvec3(2.0 * band);
    const glm::dvec3 extent = hi - lo;
    const double cell = std::max(static_cast<double>(band), std::max({extent.x, extent.y, extent.z}) / 64.0);
    SurfaceGrid g;
    g.origin = to_vec3(lo);
    g.cell = static_cast<float>(cell);
    for (int a = 0; a < 3; ++a) g.dims[a] = static_cast<uint32_t>(std::ceil(extent[a] / cell)) + 1;
    g.first_cell = static_cast<uint32_t>(cells.size());
    g.body = bm.body;
    cells.resize(cells.size() + std::size_t(g.dims[0]) * g.dims[1] * g.dims[2]);
    // Each triangle into every cell that a point within the band (and a little) of it can lie
    // in: of the cells its bounds grown so touch, those whose centre lies within that distance
    // and half a cell's diagonal of it (a long slanted triangle's bounds hold many cells far
    // from it, which would lengthen the lists the clamp scans).
    const double grow = 1.01 * band;
    const float reach = static_cast<float>(grow + 0.5 * std::sqrt(3.0) * cell) * 1.001f;
    for (std::size_t t = 0; t < m.triangles.size(); ++t) {
      glm::dvec3 tlo(1e300), thi(-1e300);
      for (uint32_t v : m.triangles[t]) tlo = glm::min(tlo, m.vertices[v]), thi = glm::max(thi, m.vertices[v]);
      std::array<uint32_t, 3> c0{}, c1{};
      for (int a = 0; a < 3; ++a) {
        c0[a] = static_cast<uint32_t>(std::max(0.0, std::floor((tlo[a] - grow - lo[a]) / cell)));
        c1[a] = std::min(g.dims[a] - 1, static_cast<uint32_t>(std::max(0.0, std::floor((thi[a] + grow - lo[a]) / cell))));
      }
      const SurfaceTriangle& tri = s.triangles[first_triangle + t];
      for (uint32_t z = c0[2]; z <= c1[2]; ++z)
        for (uint32_t y = c0[1]; y <= c1[1]; ++y)
          for (uint32_t x = c0[0]; x <= c1[0]; ++x) {
            const Vec3 centre = to_vec3(lo + cell * (glm::dvec3(x, y, z) + 0.5));
            if (length_squared(centre - closest_on_triangle(centre, tri).q) > reach * reach) continue;
            cells[g.first_cell + (std::size_t(z) * g.dims[1] + y) * g.dims[0] + x].push_back(
                first_triangle + static_cast<uint32_t>(t));
          }
    }
    s.grids.push_back(g);
  }
  s.cell_start.reserve(cells.size() + 1);
  s.cell_start.push_back(0);
  for (const auto& c : cells) {
    s.cell_triangles.insert(s.cell_triangles.end(), c.begin(), c.end());
    s.cell_start.push_back(static_cast<uint32_t>(s.cell_triangles.size()));
  }
  return s;
}

}  // namespace dfpbf
