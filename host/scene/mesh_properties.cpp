#include "scene/mesh_properties.h"

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>

namespace dfpbf {

namespace {

// The eigen-decomposition of a symmetric 3x3 matrix by cyclic Jacobi rotations: eigenvalues in
// `w`, the eigenvectors as the columns of `v`.
void symmetric_eigen(glm::dmat3 a, glm::dvec3& w, glm::dmat3& v) {
  v = glm::dmat3(1.0);
  for (int sweep = 0; sweep < 50; ++sweep) {
    const double off = a[1][0] * a[1][0] + a[2][0] * a[2][0] + a[2][1] * a[2][1];
    if (off < 1e-30) break;
    for (int p = 0; p < 2; ++p) {
      for (int q = p + 1; q < 3; ++q) {
        if (std::abs(a[q][p]) < 1e-300) continue;
        const double theta = (a[q][q] - a[p][p]) / (2.0 * a[q][p]);
        const double t = (theta >= 0 ? 1.0 : -1.0) / (std::abs(theta) + std::sqrt(theta * theta + 1.0));
        const double c = 1.0 / std::sqrt(t * t + 1.0), s = t * c;
        glm::dmat3 j(1.0);  // rotation in the (p, q) plane; glm indexes [column][row]
        j[p][p] = c, j[q][q] = c, j[q][p] = s, j[p][q] = -s;
        a = glm::transpose(j) * a * j;
        v = v * j;
      }
    }
  }
  w = glm::dvec3(a[0][0], a[1][1], a[2][2]);
}

}  // namespace

MassProperties mass_properties(const TriangleMesh& m, double density) {
  // Per tetrahedron (0, a, b, c): volume det/6, first moment det/24 (a + b + c), second moment
  // (covariance about the origin) det/120 (sum_i x_i x_i^T + (sum_i x_i)(sum_i x_i)^T).
  double six_v = 0.0;
  glm::dvec3 first(0.0);
  glm::dmat3 second(0.0);
  for (const auto& t : m.triangles) {
    const glm::dvec3 a = m.vertices[t[0]], b = m.vertices[t[1]], c = m.vertices[t[2]];
    const double det = glm::dot(a, glm::cross(b, c));
    six_v += det;
    first += det / 24.0 * (a + b + c);
    const glm::dvec3 s = a + b + c;
    second += det / 120.0 * (glm::outerProduct(a, a) + glm::outerProduct(b, b) + glm::outerProduct(c, c) +
                             glm::outerProduct(s, s));
  }
  MassProperties p;
  p.volume = six_v / 6.0;
  if (!(p.volume > 0.0)) return p;
  p.mass = density * p.volume;
  p.centre = first / p.volume;
  // Covariance about the centre, then I = tr(C) 1 - C.
  const glm::dmat3 c = density * (second - p.volume * glm::outerProduct(p.centre, p.centre));
  const double trace = c[0][0] + c[1][1] + c[2][2];
  p.inertia = trace * glm::dmat3(1.0) - c;
  return p;
}

TriangleMesh inset_mesh(const TriangleMesh& mesh, double distance) {
  const std::size_t n = mesh.vertices.size();
  // Per vertex: A = sum w n n^T and b = sum w n (-distance) over its triangles, w the angle of
  // the triangle at the vertex, so that a finely split face counts as much as a coarse one.
  std::vector<glm::dmat3> a(n, glm::dmat3(0.0));
  std::vector<glm::dvec3> b(n, glm::dvec3(0.0));
  for (const auto& t : mesh.triangles) {
    const glm::dvec3 p[3] = {mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]};
    const glm::dvec3 nrm = glm::normalize(glm::cross(p[1] - p[0], p[2] - p[0]));
    for (int c = 0; c < 3; ++c) {
      const glm::dvec3 e1 = glm::normalize(p[(c + 1) % 3] - p[c]), e2 = glm::normalize(p[(c + 2) % 3] - p[c]);
      const double w = std::acos(std::clamp(glm::dot(e1, e2), -1.0, 1.0));
      a[t[c]] += w * glm::outerProduct(nrm, nrm);
      b[t[c]] += -w * distance * nrm;
    }
  }
  TriangleMesh out = mesh;
  for (std::size_t k = 0; k < n; ++k) {
    glm::dvec3 w;
    glm::dmat3 v;
    symmetric_eigen(a[k], w, v);
    const double top = std::max({w.x, w.y, w.z});
    // The pseudo-inverse over the directions the normals span: an eigenvalue below 1 % of the
    // largest belongs to a direction along the surface (a smooth patch, an edge's length), where
    // the vertex must not move.
    glm::dvec3 d(0.0);
    for (int e = 0; e < 3; ++e) {
      if (!(w[e] > 0.01 * top)) continue;
      const glm::dvec3 axis = v[e];
      d += glm::dot(axis, b[k]) / w[e] * axis;
    }
    // At most a cube corner's sqrt(3) distance: at a sharper wedge or spike (a bow, a cone's tip)
    // the planes meet far inside and the vertex would cross the opposite side.
    const double limit = std::sqrt(3.0) * distance * (1.0 + 1e-9), len = glm::length(d);
    if (len > limit) d *= limit / len;
    out.vertices[k] += d;
  }
  return out;
}

double winding_number(const TriangleMesh& m, const glm::dvec3& p) {
  double omega = 0.0;
  for (const auto& t : m.triangles) {
    const glm::dvec3 a = m.vertices[t[0]] - p, b = m.vertices[t[1]] - p, c = m.vertices[t[2]] - p;
    const double la = glm::length(a), lb = glm::length(b), lc = glm::length(c);
    const double num = glm::dot(a, glm::cross(b, c));
    const double den = la * lb * lc + glm::dot(a, b) * lc + glm::dot(b, c) * la + glm::dot(c, a) * lb;
    omega += 2.0 * std::atan2(num, den);
  }
  return omega / (4.0 * M_PI);
}

bool inside_mesh(const TriangleMesh& mesh, const glm::dvec3& p) { return winding_number(mesh, p) > 0.5; }

namespace {
// The point of triangle abc nearest p (Ericson, Real-Time Collision Detection, 5.1.5).
glm::dvec3 nearest_on_triangle(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
  const glm::dvec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const glm::dvec3 bp = p - b;
  const double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + d1 / (d1 - d3) * ab;
  const glm::dvec3 cp = p - c;
  const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}
}  // namespace

glm::dvec3 nearest_point_on_mesh(const TriangleMesh& m, const glm::dvec3& p) {
  double best = 1e300;
  glm::dvec3 q(0.0);
  for (const auto& t : m.triangles) {
    const glm::dvec3 c = nearest_on_triangle(p, m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]]);
    const double d = glm::length(p - c);
    if (d < best) best = d, q = c;
  }
  return q;
}

double distance_to_mesh(const TriangleMesh& m, const glm::dvec3& p) { return glm::length(p - nearest_point_on_mesh(m, p)); }

MeshBounds mesh_bounds(const TriangleMesh& mesh) {
  MeshBounds b{glm::dvec3(1e300), glm::dvec3(-1e300)};
  for (const glm::dvec3& v : mesh.vertices) b.min = glm::min(b.min, v), b.max = glm::max(b.max, v);
  return b;
}

}  // namespace dfpbf
