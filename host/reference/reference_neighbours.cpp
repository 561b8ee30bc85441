// The reference's neighbour search (reference_neighbours.h) and step 2 of docs/physics.md.
#include "reference/reference_neighbours.h"

#include "reference/reference_solver.h"

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>

namespace dfpbf::reference {

namespace {
CellKey cell_of(const glm::dvec3& p, double h) {
  return CellKey{static_cast<std::int64_t>(std::floor(p.x / h)),
                 static_cast<std::int64_t>(std::floor(p.y / h)),
                 static_cast<std::int64_t>(std::floor(p.z / h))};
}
}  // namespace

std::size_t CellKeyHash::operator()(const CellKey& k) const {
  // Large odd multipliers mix the three coordinates; collisions only cost speed.
  const std::uint64_t a = static_cast<std::uint64_t>(k.x) * 73856093ULL;
  const std::uint64_t b = static_cast<std::uint64_t>(k.y) * 19349663ULL;
  const std::uint64_t c = static_cast<std::uint64_t>(k.z) * 83492791ULL;
  return static_cast<std::size_t>(a ^ b ^ c);
}

Bins::Bins(const std::vector<glm::dvec3>& points, double h) : points_(points), h_(h) {
  for (int i = 0; i < static_cast<int>(points.size()); ++i) {
    cells_[cell_of(points[i], h)].push_back(i);
  }
}

std::vector<int> Bins::within(const glm::dvec3& p) const {
  std::vector<int> out;
  const CellKey c = cell_of(p, h_);
  for (std::int64_t dz = -1; dz <= 1; ++dz) {
    for (std::int64_t dy = -1; dy <= 1; ++dy) {
      for (std::int64_t dx = -1; dx <= 1; ++dx) {
        const auto it = cells_.find(CellKey{c.x + dx, c.y + dy, c.z + dz});
        if (it == cells_.end()) continue;
        for (int k : it->second) {
          const glm::dvec3 d = p - points_[k];
          if (glm::dot(d, d) < h_ * h_) out.push_back(k);
        }
      }
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Step 2: N_i = { j != i : |x*_i - x*_j| < h }, B_i = { b : |x*_i - x_b| < h }, at the predicted
// positions (Algorithm A4 line 5). The sets then stay fixed for the rest of the step.
void ReferenceSolver::find_neighbours() {
  const std::size_t n = xp_.size();
  nf_.assign(n, {});
  nb_.assign(n, {});
  const Bins fluid(xp_, h_);
  const Bins boundary(xb_, h_);
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<int> f = fluid.within(xp_[i]);
    f.erase(std::remove(f.begin(), f.end(), static_cast<int>(i)), f.end());
    nf_[i] = std::move(f);
    nb_[i] = boundary.within(xp_[i]);
  }
}

}  // namespace dfpbf::reference
