// The size estimate and the size refusal (scene_size.h). The counts mirror the samplers
// (scene/sampling.h) and the neighbour grid (make_solver_grid, host/engine/counting_sort_grid_cpu.h)
// but are computed in double, where a radius of 1e-9 m or a box of 1e30 m only gives large numbers.
#include "scene/scene_size.h"

#include "scene/mesh.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace dfpbf {

namespace {

// Lattice points of spacing s on a closed interval of length L: at most floor(L / s) + 1. The
// small allowance covers the sampler's tolerance at faces (a share 1e-7 of a spacing).
double lattice_points(double length, double s) {
  if (!(length >= -1e-6 * s)) return 0.0;
  return std::floor(std::max(length, 0.0) / s + 1e-6) + 1.0;
}

// An upper bound on the fluid particles. The fluid is one lattice of spacing s = 2r whose points
// keep at least one spacing from every wall (sampling.h, LatticeAxis), and each particle belongs
// to a block that holds its centre. So a block contributes at most the lattice points of its box
// clipped to the container shrunk by s; summed over the blocks, points in two overlapping blocks
// count twice, which only makes the bound larger.
double fluid_upper_bound(const Scene& scene) {
  const double s = scene.lattice_spacing();
  double total = 0.0;
  for (const FluidBlock& b : scene.fluid_blocks) {
    double points = 1.0;
    for (int a = 0; a < 3; ++a) {
      const double lo = std::max(b.box.min[a], scene.container.min[a] + s);
      const double hi = std::min(b.box.max[a], scene.container.max[a] - s);
      points *= lattice_points(hi - lo, s);
    }
    total += points;
  }
  return total;
}

// sample_box_surface's count: per axis n = max(ceil(E/d - 1e-9), 1) intervals, and the points of
// the (nx + 1)(ny + 1)(nz + 1) lattice on the surface. (nx + 1)(ny + 1)(nz + 1) - (nx - 1)(ny - 1)(nz - 1)
// is written out as 2 (nx ny + ny nz + nz nx) + 2: the same number, without subtracting two
// cubes that in double would cancel to noise for a huge box.
double boundary_count(const Box& box, double d) {
  double n[3];
  for (int a = 0; a < 3; ++a) {
    const double e = box.max[a] - box.min[a];
    n[a] = (e > 0.0 && d > 0.0) ? std::max(std::ceil(e / d - 1e-9), 1.0) : 1.0;
  }
  return 2.0 * (n[0] * n[1] + n[1] * n[2] + n[2] * n[0]) + 2.0;
}

// The bodies' boundary particles, roughly (body_sampling.h): Poisson-disk samples no two closer
// than b = bodies[i].spacing r cover at most what a hexagonal packing would, one a (sqrt 3 / 2) b^2
// = 0.87 b^2 of surface. The area is the placed mesh's (the sampled surface, moved inwards by r,
// is a little smaller), so the count errs high: on the shipped scenes the sampler's dart throwing
// takes 2.3 to 2.7 times fewer, and tests/test_scene_size.cpp holds the estimate within 1 to 3
// times the count. A mesh that cannot be read counts nothing: the loader has refused it already
// (scene_sections.cpp, read_body).
double body_count_estimate(const Scene& scene) {
  double total = 0.0;
  for (const RigidBodySettings& body : scene.bodies) {
    const double b = body.spacing * scene.particle_radius;
    if (!(b > 0.0)) continue;
    try {
      const TriangleMesh mesh =
          placed(load_obj_mesh(body.mesh_path), MeshPlacement{body.position, body.rotation, body.scale});
      total += mesh_area(mesh) / (0.87 * b * b);
    } catch (const MeshError&) {
    }
  }
  return total;
}

// make_solver_grid: cells of edge h (1 + 1e-4) over the container, plus two margin cells on each
// side of every axis. (The engine computes it in float; the count here may differ by a row.)
double grid_cell_count(const Scene& scene) {
  const double cell = scene.support_radius() * (1.0 + 1e-4);
  double cells = 1.0;
  for (int a = 0; a < 3; ++a) {
    cells *= std::ceil((scene.container.max[a] - scene.container.min[a]) / cell) + 4.0;
  }
  return cells;
}

// Bytes of the CPU backend (host/engine/cpu_backend.h) and of the host copies around it, counted
// from its arrays; floats and uint32 are 4 bytes, a Vec3 12, a glm::dvec3 24. An estimate: the
// neighbour lists are taken at kFluidNeighbours + kBoundaryNeighbours entries a particle (26
// fluid neighbours inside a resting lattice at h = 4r; boundary ones near walls only, so 60 is
// generous), and transient copies count as if all lived at once.
constexpr double kFluidNeighbours = 30.0;
constexpr double kBoundaryNeighbours = 60.0;
constexpr double kBytesPerFluid =
    4 * 12.0                                             // x, x*, v, delta
    + 4.0 + 4 * 4.0 + 2 * 4.0                            // id; alpha, lambda, density, divergence; warm start
    + 4.0 + 12.0 + 4.0                                   // gather scratch (float, Vec3, id)
    + 2 * 4.0                                            // grid sort: keys, permutation
    + 4 * 4.0                                            // neighbour offsets and counts, fluid and boundary
    + 4.0 * (kFluidNeighbours + kBoundaryNeighbours)     // neighbour indices
    + 2 * 24.0                                           // the sampled positions and velocities (double)
    + 2 * 12.0;                                          // their float copies handed to the backend
constexpr double kBytesPerBoundary =
    12.0 + 4.0                                           // positions, volumes
    + 24.0 + 12.0                                        // sampled (double) and float copies
    + 2 * 4.0;                                           // the one-time sort: keys, permutation
constexpr double kBytesPerCell =
    2 * 4.0                                              // fluid grid: cell start, cursor
    + 4.0                                                // boundary cell start
    + 2 * 4.0;                                           // the boundary's one-time sort: cell start, cursor

std::string about(double x) {
  if (!std::isfinite(x)) return "more than 1e+308";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3g", x);
  return buf;
}

std::string plain(double x) {
  if (!std::isfinite(x)) return "more than 1e+308";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

std::string gib(double bytes) {
  if (!std::isfinite(bytes)) return "more than 1e+308 bytes";
  const double g = bytes / 1073741824.0;
  char buf[64];
  if (g < 1.0) std::snprintf(buf, sizeof buf, "%.0f MiB", bytes / 1048576.0);
  else std::snprintf(buf, sizeof buf, g < 1e4 ? "%.1f GiB" : "%.3g GiB", g);
  return buf;
}

std::string limit(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.0f", x);
  return buf;
}

bool over(double value, double lim) { return lim > 0.0 && !(value <= lim); }

}  // namespace

SceneSize estimate_scene_size(const Scene& scene) {
  SceneSize z;
  z.fluid_particles = fluid_upper_bound(scene);
  z.boundary_particles = boundary_count(scene.container, scene.boundary_spacing * scene.particle_radius) +
                         body_count_estimate(scene);
  z.grid_cells = grid_cell_count(scene);
  z.fluid_neighbour_entries = kFluidNeighbours * z.fluid_particles;
  z.host_bytes = kBytesPerFluid * z.fluid_particles + kBytesPerBoundary * z.boundary_particles +
                 kBytesPerCell * z.grid_cells;
  return z;
}

double physical_memory_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long page_size = sysconf(_SC_PAGESIZE);
  if (pages <= 0 || page_size <= 0) return 0.0;
  return static_cast<double>(pages) * static_cast<double>(page_size);
}

SizeLimits machine_size_limits() {
  SizeLimits l;
  l.memory_bytes = physical_memory_bytes();
  return l;
}

std::optional<SceneProblem> size_problem(const Scene& scene, const SceneSize& z, const SizeLimits& l) {
  const bool fluid_over = over(z.fluid_particles, l.max_particles) ||
                          over(z.fluid_neighbour_entries, l.max_neighbour_entries);
  const bool boundary_over = over(z.boundary_particles, l.max_particles);
  const bool cells_over = over(z.grid_cells, l.max_grid_cells);
  const bool memory_over = over(z.host_bytes, l.memory_bytes);
  if (!fluid_over && !boundary_over && !cells_over && !memory_over) return std::nullopt;

  // The key to name. Every count grows as r shrinks, so r is named wherever the fluid is too
  // large. Otherwise r suits the blocks, and a box too large for its grid or its walls is the
  // container's size, or the boundary spacing where that is finer than r (at spacing >= r the
  // walls outgrow the limit only after the grid has). For memory alone: the largest share.
  const bool fine_walls = scene.boundary_spacing < 1.0;
  std::string key;
  if (fluid_over) {
    key = "particle_radius";
  } else if (cells_over) {
    key = "container";
  } else if (boundary_over) {
    key = fine_walls ? "boundary.spacing" : "container";
  } else {
    const double fluid = kBytesPerFluid * z.fluid_particles, walls = kBytesPerBoundary * z.boundary_particles,
                 cells = kBytesPerCell * z.grid_cells;
    if (fluid >= walls && fluid >= cells) key = "particle_radius";
    else if (walls >= cells) key = fine_walls ? "boundary.spacing" : "container";
    else key = "container";
  }

  const double r = scene.particle_radius;
  std::string lead;
  if (key == "particle_radius") {
    lead = "r = " + plain(r) + " m";
  } else if (key == "container") {
    const glm::dvec3 e = scene.container.max - scene.container.min;
    lead = "a container of " + plain(e.x) + " x " + plain(e.y) + " x " + plain(e.z) + " m at r = " + plain(r) + " m";
  } else {
    lead = "a boundary spacing of " + plain(scene.boundary_spacing) + " r (" +
           plain(scene.boundary_spacing * r) + " m)";
  }

  std::string exceeded;
  const auto add = [&exceeded](bool is_over, const char* what) {
    if (is_over) exceeded += std::string(exceeded.empty() ? "" : ", ") + what;
  };
  add(over(z.fluid_particles, l.max_particles), "fluid particles");
  add(over(z.fluid_neighbour_entries, l.max_neighbour_entries), "neighbour-list entries");
  add(boundary_over, "boundary particles");
  add(cells_over, "grid cells");
  add(memory_over, "memory");

  std::string text = lead + " would need about " + about(z.fluid_particles) + " fluid particles (fluid_blocks), " +
                     about(z.boundary_particles) + " boundary particles (container, " +
                     "boundary.spacing" + (scene.bodies.empty() ? "" : ", bodies, bodies[i].spacing") + "), " +
                     about(z.grid_cells) + " grid cells of h = 4r (container) and about " + gib(z.host_bytes) +
                     " of memory (an estimate for the CPU backend); too much: " + exceeded +
                     ". This engine holds at most " + limit(l.max_particles) + " particles of each kind, " +
                     limit(l.max_grid_cells) + " grid cells and " + limit(l.max_neighbour_entries) +
                     " neighbour-list entries (about 30 a fluid particle)";
  text += l.memory_bytes > 0.0 ? ", and this machine has " + gib(l.memory_bytes) + " of memory" : "";
  return SceneProblem{key, text};
}

}  // namespace dfpbf
