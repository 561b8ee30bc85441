// The one conversion between the scene's points (glm::dvec3, double precision: positions as
// the scene file gives them) and the float point everything after it uses: dfpbf::Vec3
// (cuda/core/vec3.cuh), the engine's point, which the renderer and the writers take as is.
#pragma once

#include "cuda/core/vec3.cuh"

#include <glm/vec3.hpp>

#include <cstddef>
#include <vector>

namespace dfpbf {

// Rounded to the nearest float a component.
inline Vec3 to_vec3(const glm::dvec3& p) {
  return Vec3{static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)};
}

// Exact: every float is a double.
inline glm::dvec3 to_dvec3(const Vec3& p) { return glm::dvec3(p.x, p.y, p.z); }

inline std::vector<Vec3> to_vec3s(const std::vector<glm::dvec3>& points) {
  std::vector<Vec3> out(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) out[i] = to_vec3(points[i]);
  return out;
}

}  // namespace dfpbf
