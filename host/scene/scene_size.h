// How big a scene would be, estimated from r, the blocks and the container before anything is
// sampled or allocated, and the refusal of a scene this engine or this machine cannot hold
// (docs/scenes.md, "What the loader checks"). Everything is counted in double, so that an absurd
// radius or box gives an absurd number instead of an integer overflow or a failed allocation
// deep inside the sampler.
#pragma once

#include "scene/scene.h"
#include "scene/scene_problem.h"

#include <optional>

namespace dfpbf {

struct SceneSize {
  double fluid_particles = 0.0;     // an upper bound on the count sample_scene gives
  double boundary_particles = 0.0;  // the container's exact count (box_surface_count) plus a rough, high
                                    // count of the bodies' samples (area / (0.87 b^2))
  double grid_cells = 0.0;          // cells of the neighbour grid (make_solver_grid)
  double fluid_neighbour_entries = 0.0;  // entries of the fluid neighbour lists, about 30 a particle
  double host_bytes = 0.0;          // an estimate of the CPU backend's memory, host side included
};

SceneSize estimate_scene_size(const Scene& scene);

// What an engine of uint32 indices and this machine can hold. A limit of 0 is not checked.
struct SizeLimits {
  double max_particles = 4294967295.0;           // of each kind: fluid and boundary indices are uint32
  double max_grid_cells = 4294967295.0;          // cell keys are uint32
  double max_neighbour_entries = 4294967295.0;   // neighbour-list offsets are uint32
  double memory_bytes = 0.0;                     // physical memory
};

// The uint32 limits and this machine's physical memory (sysconf; 0 where it cannot be read).
SizeLimits machine_size_limits();
double physical_memory_bytes();

// The scene's size against the limits: nothing when it fits, else one problem naming the key
// most likely responsible, every count, and what would fit.
std::optional<SceneProblem> size_problem(const Scene& scene, const SceneSize& size, const SizeLimits& limits);

}  // namespace dfpbf
