// Points binned in cubic cells for "which points lie near p" (body sampling's fluid removal, the
// rigid bodies' contacts with static bodies): a hash map from cell to the indices of its points,
// in the order they were added, so that a search visits them in a fixed order.
#pragma once

#include <glm/glm.hpp>

#include <cstddef>
#include <unordered_map>
#include <vector>

namespace dfpbf {

class PointHash {
 public:
  // Points [first, end) of `points` in cells of side `cell` (which a search's reach must not exceed).
  PointHash(const std::vector<glm::dvec3>& points, std::size_t first, double cell) : cell_(cell) {
    for (std::size_t k = first; k < points.size(); ++k) cells_[key(cell_of(points[k]))].push_back(k);
  }
  // Calls f(index) for every point in the 27 cells around p; stops early when f returns true.
  template <class F>
  bool any_near(const glm::dvec3& p, F&& f) const {
    const glm::ivec3 c = cell_of(p);
    for (int i = -1; i <= 1; ++i)
      for (int j = -1; j <= 1; ++j)
        for (int k = -1; k <= 1; ++k) {
          const auto it = cells_.find(key(c + glm::ivec3(i, j, k)));
          if (it == cells_.end()) continue;
          for (std::size_t s : it->second)
            if (f(s)) return true;
        }
    return false;
  }

 private:
  glm::ivec3 cell_of(const glm::dvec3& p) const { return glm::ivec3(glm::floor(p / cell_)); }
  static long long key(const glm::ivec3& c) {
    return (static_cast<long long>(c.x) * 73856093LL) ^ (static_cast<long long>(c.y) * 19349663LL) ^
           (static_cast<long long>(c.z) * 83492791LL);
  }
  double cell_;
  std::unordered_map<long long, std::vector<std::size_t>> cells_;
};

}  // namespace dfpbf
