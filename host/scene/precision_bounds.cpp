// The single-precision bounds (precision_bounds.h).
#include "scene/precision_bounds.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace dfpbf {

namespace {

std::string num(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4g", x);
  return buf;
}

}  // namespace

std::vector<SceneProblem> precision_problems(const Scene& scene) {
  std::vector<SceneProblem> out;
  const double r = scene.particle_radius;
  const bool cubic = scene.solver.kernel == KernelKind::cubic;
  const double lo = cubic ? kMinRadiusCubic : kMinRadiusPoly6;
  if (r < lo || r > kMaxRadius) {
    out.push_back({"particle_radius", "expected a radius from " + num(lo) + " m to " + num(kMaxRadius) + " m with the " +
                                          (cubic ? "cubic" : "poly6_spiky") +
                                          " kernel (the engine computes in single precision, and outside "
                                          "these radii the kernel's factors leave the float range: the first step "
                                          "would be NaN), got " + num(r)});
    return out;  // the coordinate bound is in radii: meaningless for a radius out of range
  }
  const double reach = kMaxCoordinateRadii * r;
  for (const char* side : {"min", "max"}) {
    const glm::dvec3& c = side[1] == 'i' ? scene.container.min : scene.container.max;
    const double far = std::max({std::abs(c.x), std::abs(c.y), std::abs(c.z)});
    if (far > reach) {
      // The spacing of floats near `far`: 2^(exponent - 23).
      const double ulp = std::ldexp(1.0, std::ilogb(far) - 23);
      out.push_back({std::string("container.") + side,
                     "a corner " + num(far) + " m from the origin is more than " + std::to_string(static_cast<long>(kMaxCoordinateRadii)) +
                         " particle radii (" + num(reach) + " m) away: in the engine's single precision, "
                         "positions there are " + num(ulp) + " m (" + num(ulp / r) +
                         " r) apart, too coarse for the lattice; move the container toward the origin"});
    }
  }
  return out;
}

}  // namespace dfpbf
