#include "scene/surface_sampling.h"

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <unordered_map>

namespace dfpbf {

namespace {

// A double in [0, 1) from 53 random bits of two 32-bit draws: the same on every machine.
double unit(std::mt19937& rng) {
  const uint64_t a = rng() >> 5, b = rng() >> 6;  // 27 and 26 bits
  return (static_cast<double>(a) * 67108864.0 + static_cast<double>(b)) * (1.0 / 9007199254740992.0);
}

// A uniform point of the surface: a triangle by area (its index to *triangle), then a point of it
// (Osada et al. 2002).
glm::dvec3 surface_point(const TriangleMesh& m, const std::vector<double>& cumulative, std::mt19937& rng,
                         std::size_t* triangle) {
  const double u = unit(rng) * cumulative.back();
  const std::size_t t = std::min(static_cast<std::size_t>(std::upper_bound(cumulative.begin(), cumulative.end(), u) -
                                                          cumulative.begin()),
                                 cumulative.size() - 1);
  *triangle = t;
  const auto& tri = m.triangles[t];
  const double r1 = std::sqrt(unit(rng)), r2 = unit(rng);
  return (1.0 - r1) * m.vertices[tri[0]] + r1 * (1.0 - r2) * m.vertices[tri[1]] + r1 * r2 * m.vertices[tri[2]];
}

// Samples taken so far, binned in cells of the spacing: a candidate's rivals lie in 27 cells.
class SampleGrid {
 public:
  explicit SampleGrid(double spacing) : cell_(spacing), d2_(spacing * spacing) {}
  bool free_at(const glm::dvec3& p) const {
    const Key c = key(p);
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = cells_.find(pack(Key{c.x + dx, c.y + dy, c.z + dz}));
          if (it == cells_.end()) continue;
          for (const glm::dvec3& q : it->second) {
            const glm::dvec3 d = p - q;
            if (glm::dot(d, d) < d2_) return false;
          }
        }
    return true;
  }
  void add(const glm::dvec3& p) { cells_[pack(key(p))].push_back(p); }

 private:
  struct Key {
    long long x, y, z;
  };
  Key key(const glm::dvec3& p) const {
    return Key{static_cast<long long>(std::floor(p.x / cell_)), static_cast<long long>(std::floor(p.y / cell_)),
               static_cast<long long>(std::floor(p.z / cell_))};
  }
  static unsigned long long pack(const Key& k) {
    const auto part = [](long long v) { return static_cast<unsigned long long>(v + (1ll << 20)) & 0x1fffffull; };
    return part(k.x) | (part(k.y) << 21) | (part(k.z) << 42);
  }
  double cell_, d2_;
  std::unordered_map<unsigned long long, std::vector<glm::dvec3>> cells_;
};

}  // namespace

std::vector<glm::dvec3> poisson_disk_surface_samples(const TriangleMesh& mesh, double spacing, uint32_t seed,
                                                     double candidates_per_sample,
                                                     std::vector<std::size_t>* triangle_of) {
  if (triangle_of) triangle_of->clear();
  if (!(spacing > 0.0)) throw MeshError("Poisson-disk sampling: the spacing must be positive");
  std::vector<double> cumulative;
  double area = 0.0;
  for (const auto& t : mesh.triangles) {
    area += 0.5 * glm::length(glm::cross(mesh.vertices[t[1]] - mesh.vertices[t[0]],
                                         mesh.vertices[t[2]] - mesh.vertices[t[0]]));
    cumulative.push_back(area);
  }
  if (!(area > 0.0)) return {};
  const double per_sample = 0.5 * std::sqrt(3.0) * spacing * spacing;  // a hexagonal packing's cell
  const double count = std::ceil(candidates_per_sample * area / per_sample);
  if (count > 5e7)
    throw MeshError("Poisson-disk sampling: " + std::to_string(static_cast<long long>(count)) +
                    " candidates for a surface of " + std::to_string(area) + " m^2 at spacing " +
                    std::to_string(spacing) + " m: too fine for the mesh's size");
  std::mt19937 rng(seed);
  SampleGrid grid(spacing);
  std::vector<glm::dvec3> out;
  for (long long k = 0; k < static_cast<long long>(count); ++k) {
    std::size_t t = 0;
    const glm::dvec3 p = surface_point(mesh, cumulative, rng, &t);
    if (!grid.free_at(p)) continue;
    grid.add(p);
    out.push_back(p);
    if (triangle_of) triangle_of->push_back(t);
  }
  return out;
}

}  // namespace dfpbf
