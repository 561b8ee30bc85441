// The reference's neighbour search: a uniform binning into cells of edge h, keyed by the integer
// cell coordinates floor(x/h), written apart from the engine's counting-sort grid. Any pair
// closer than h lies in the same or adjacent cells, so the 27 cells around a point hold every
// candidate. Internal to host/reference/.
#pragma once

#include <glm/vec3.hpp>

#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace dfpbf::reference {

struct CellKey {
  std::int64_t x, y, z;
  bool operator==(const CellKey& o) const { return x == o.x && y == o.y && z == o.z; }
};

struct CellKeyHash {
  std::size_t operator()(const CellKey& k) const;
};

class Bins {
 public:
  // Keeps a reference to `points`: they must outlive the bins and stay where they are.
  Bins(const std::vector<glm::dvec3>& points, double h);

  // Indices k with |p - points[k]| < h (strict, as in the definition of N_i and B_i), sorted
  // ascending so that every sum over a neighbour set runs in one well-defined order.
  std::vector<int> within(const glm::dvec3& p) const;

 private:
  const std::vector<glm::dvec3>& points_;
  double h_;
  std::unordered_map<CellKey, std::vector<int>, CellKeyHash> cells_;
};

}  // namespace dfpbf::reference
