// Kinetic + potential energy per unit mass, summed over the fluid (potential from the box's floor
// along gravity): what a closed box without wind may only lose (tests of energy gain).
#pragma once

#include "engine/backend.h"
#include "scene/scene.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <vector>

namespace dfpbf::test {

inline double mechanical_energy(Backend& b, const Scene& s) {
  std::vector<Vec3> x, v;
  std::vector<uint32_t> id;
  b.download(x, v, id);
  double e = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const glm::dvec3 p(x[i].x, x[i].y, x[i].z), u(v[i].x, v[i].y, v[i].z);
    e += 0.5 * glm::dot(u, u) - glm::dot(s.gravity, p - s.container.min);
  }
  return e;
}

// Kinetic energy per unit mass, summed over the fluid.
inline double kinetic_energy(Backend& b) {
  std::vector<Vec3> x, v;
  std::vector<uint32_t> id;
  b.download(x, v, id);
  double e = 0.0;
  for (const Vec3& u : v) e += 0.5 * (static_cast<double>(u.x) * u.x + static_cast<double>(u.y) * u.y +
                                      static_cast<double>(u.z) * u.z);
  return e;
}

}  // namespace dfpbf::test
