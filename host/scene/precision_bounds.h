// Bounds that the engine's single precision sets on a scene's lengths (docs/scenes.md, "What
// the loader checks"). The engine keeps positions, velocities and kernel factors as floats; a
// scene outside these bounds loads in double but runs as NaN from its first step, or as a
// lattice that float cannot tell apart, or overflows the grid set-up.
#pragma once

#include "scene/scene.h"
#include "scene/scene_problem.h"

#include <vector>

namespace dfpbf {

// particle_radius, m. Measured by scaling the resting column (r, box and block together, no
// gravity) until the first step turned NaN: the cubic kernel ran at r = 2.5e-8 m and failed at
// 2.5e-9 m, Poly6/Spiky (whose 1/h^9 leaves the float range first) ran at 2.5e-5 m and failed at
// 2.5e-6 m, and both ran at 2.5e4 m and failed at 2.5e5 m. The bounds keep a factor of at least
// 4 inside the last radius that ran; every water scene of sense lies far inside them.
constexpr double kMinRadiusCubic = 1e-6;
constexpr double kMinRadiusPoly6 = 1e-4;
constexpr double kMaxRadius = 1e3;

// The farthest a container coordinate may lie from the origin, in particle radii: 2^17 r. A float
// of magnitude below 2^17 r has a spacing of at most r/64, so the lattice and the boundary layer
// keep their shape; a container at 1e7 m with r = 0.025 m would have positions 1 m (40 r) apart.
constexpr double kMaxCoordinateRadii = 131072.0;

// The bounds the scene breaks (particle_radius, container.min, container.max).
std::vector<SceneProblem> precision_problems(const Scene& scene);

}  // namespace dfpbf
