#include "render/mesh_normals.h"
#include "render/render_error.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace dfpbf::render {

namespace {

void check_indices(const RenderMesh& mesh, const std::string& what) {
  const std::size_t n = mesh.triangles.size();
  if (n % 3 != 0)
    throw RenderError(what + ": " + std::to_string(n) + " triangle indices, not a multiple of 3");
  for (std::size_t i = 0; i < n; ++i)
    if (mesh.triangles[i] >= mesh.vertices.size())
      throw RenderError(what + ": triangle " + std::to_string(i / 3) + " uses vertex " +
                        std::to_string(mesh.triangles[i]) + " of " + std::to_string(mesh.vertices.size()));
}

Vec3 unit_or_zero(const Vec3& v) {
  const float len = length(v);
  return len > 1e-20f ? (1.0f / len) * v : Vec3{0, 0, 0};
}

// The angle of triangle (a, b, c) at a, in radians (0 when an edge has no length).
float corner_angle(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 u = unit_or_zero(b - a), w = unit_or_zero(c - a);
  if (length_squared(u) == 0.0f || length_squared(w) == 0.0f) return 0.0f;
  return std::acos(std::clamp(dot(u, w), -1.0f, 1.0f));
}

// Per triangle: its unit normal (zero when degenerate) and its angle at each corner, the weight
// of its normal in a corner's smoothed one (angle weights do not depend on how finely a
// surface happens to be cut into triangles).
struct Faces {
  std::vector<Vec3> normal;
  std::vector<float> angle;  // 3 a triangle
};

Faces faces_of(const RenderMesh& mesh) {
  const std::size_t nt = mesh.triangles.size() / 3;
  Faces f;
  f.normal.resize(nt);
  f.angle.resize(3 * nt);
  for (std::size_t t = 0; t < nt; ++t) {
    const Vec3* p[3];
    for (int k = 0; k < 3; ++k) p[k] = &mesh.vertices[mesh.triangles[3 * t + k]];
    f.normal[t] = unit_or_zero(cross(*p[1] - *p[0], *p[2] - *p[0]));
    for (int k = 0; k < 3; ++k) f.angle[3 * t + k] = corner_angle(*p[k], *p[(k + 1) % 3], *p[(k + 2) % 3]);
  }
  return f;
}

// The corners around each vertex (3 * triangle + k), vertex v's from start[v] to start[v + 1].
struct Corners {
  std::vector<std::size_t> start;
  std::vector<std::size_t> corner;
};

Corners corners_of(const RenderMesh& mesh) {
  Corners c;
  c.start.assign(mesh.vertices.size() + 1, 0);
  for (uint32_t v : mesh.triangles) ++c.start[v + 1];
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) c.start[v + 1] += c.start[v];
  c.corner.resize(mesh.triangles.size());
  std::vector<std::size_t> next(c.start.begin(), c.start.end() - 1);
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) c.corner[next[mesh.triangles[i]]++] = i;
  return c;
}

// The normal of corner i of vertex v: the angle-weighted mean of the normals of the faces at v
// within the crease angle of corner i's face. Summed in the same order for every corner of v,
// so corners with the same set of faces get bit-identical normals (and share a vertex).
Vec3 corner_normal(std::size_t i, uint32_t v, const Faces& f, const Corners& c, float cos_crease) {
  const Vec3& own = f.normal[i / 3];
  Vec3 sum{0, 0, 0};
  for (std::size_t k = c.start[v]; k < c.start[v + 1]; ++k) {
    const std::size_t j = c.corner[k];
    if (dot(own, f.normal[j / 3]) >= cos_crease) sum += f.angle[j] * f.normal[j / 3];
  }
  const Vec3 n = unit_or_zero(sum);
  // A degenerate triangle covers no pixels; any unit normal does for it.
  return length_squared(n) > 0.0f ? n : Vec3{0, 0, 1};
}

bool same_bits(const Vec3& a, const Vec3& b) { return std::memcmp(&a, &b, sizeof(Vec3)) == 0; }

}  // namespace

MeshWithNormals with_normals(const RenderMesh& mesh, const std::string& what, float crease_angle_deg) {
  check_indices(mesh, what);
  const Faces faces = faces_of(mesh);
  const Corners corners = corners_of(mesh);
  const float cos_crease = std::cos(crease_angle_deg * 3.14159265f / 180.0f);
  MeshWithNormals out;
  out.triangles.resize(mesh.triangles.size());
  // The output vertices made from each input vertex: one a distinct normal.
  std::vector<std::vector<uint32_t>> made(mesh.vertices.size());
  auto normal_of = [&](uint32_t o) {
    const float* p = out.vertices.data() + MeshWithNormals::kFloatsPerVertex * o + 3;
    return Vec3{p[0], p[1], p[2]};
  };
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const uint32_t v = mesh.triangles[i];
    const Vec3 n = corner_normal(i, v, faces, corners, cos_crease);
    const auto found = std::find_if(made[v].begin(), made[v].end(), [&](uint32_t o) { return same_bits(normal_of(o), n); });
    if (found != made[v].end()) {
      out.triangles[i] = *found;
      continue;
    }
    const uint32_t o = static_cast<uint32_t>(out.vertex_count());
    const Vec3& p = mesh.vertices[v];
    out.vertices.insert(out.vertices.end(), {p.x, p.y, p.z, n.x, n.y, n.z});
    made[v].push_back(o);
    out.triangles[i] = o;
  }
  return out;
}

}  // namespace dfpbf::render
