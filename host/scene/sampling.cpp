// Fluid lattices and box-surface lattices (sampling.h, docs/scenes.md "Sampling"). Engine and
// reference both start from these positions, so the order of the points is fixed and documented:
// x varies fastest, then y, then z.
#include "scene/sampling.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace dfpbf {

namespace {

// E/s read with a small tolerance, so that an extent meant as k spacings counts as k even when
// the division lands just above k in floating point (ceil would then give k + 1).
double spacings_in(double extent, double spacing) { return extent / spacing - 1e-9; }

// The coordinate of lattice point i of n intervals on [lo, hi]. The last point is hi itself,
// not lo + n * (hi - lo) / n, so that points on the max faces lie exactly on them.
double surface_coordinate(double lo, double hi, int i, int n) {
  if (i == n) return hi;
  return lo + (hi - lo) * static_cast<double>(i) / static_cast<double>(n);
}

}  // namespace

int fluid_lattice_count(double extent, double spacing) {
  if (!(extent > 0.0) || !(spacing > 0.0)) return 0;
  return std::max(static_cast<int>(std::ceil(spacings_in(extent, spacing))) - 1, 0);
}

int surface_interval_count(double extent, double spacing) {
  if (!(extent > 0.0) || !(spacing > 0.0)) return 1;
  return std::max(static_cast<int>(std::ceil(spacings_in(extent, spacing))), 1);
}

std::size_t box_surface_count(const Box& box, double spacing) {
  const glm::dvec3 e = box.max - box.min;
  const std::size_t nx = surface_interval_count(e.x, spacing);
  const std::size_t ny = surface_interval_count(e.y, spacing);
  const std::size_t nz = surface_interval_count(e.z, spacing);
  // All lattice points minus the interior ones (one interval is a box with no interior).
  return (nx + 1) * (ny + 1) * (nz + 1) - (nx - 1) * (ny - 1) * (nz - 1);
}

std::vector<glm::dvec3> sample_fluid_block(const Box& block, double spacing) {
  const glm::dvec3 e = block.max - block.min;
  const int n[3] = {fluid_lattice_count(e.x, spacing), fluid_lattice_count(e.y, spacing),
                    fluid_lattice_count(e.z, spacing)};
  std::vector<glm::dvec3> points;
  if (n[0] <= 0 || n[1] <= 0 || n[2] <= 0) return points;
  points.reserve(static_cast<std::size_t>(n[0]) * n[1] * n[2]);
  // The first point sits (n - 1) s / 2 below the block's centre, so the margins left at the
  // two faces of an axis are equal.
  glm::dvec3 first;
  for (int a = 0; a < 3; ++a) {
    first[a] = 0.5 * (block.min[a] + block.max[a]) - 0.5 * (n[a] - 1) * spacing;
  }
  for (int k = 0; k < n[2]; ++k) {
    for (int j = 0; j < n[1]; ++j) {
      for (int i = 0; i < n[0]; ++i) {
        points.emplace_back(first.x + i * spacing, first.y + j * spacing, first.z + k * spacing);
      }
    }
  }
  return points;
}

std::vector<std::string> wall_gap_warnings(const Scene& scene) {
  std::vector<std::string> out;
  const double s = scene.lattice_spacing();
  const char* axis = "xyz";
  for (std::size_t b = 0; b < scene.fluid_blocks.size(); ++b) {
    const Box& block = scene.fluid_blocks[b].box;
    for (int a = 0; a < 3; ++a) {
      const double extent = block.max[a] - block.min[a];
      const int n = fluid_lattice_count(extent, s);
      if (n <= 0) continue;
      const double first = 0.5 * (block.min[a] + block.max[a]) - 0.5 * (n - 1) * s;
      const double last = first + (n - 1) * s;
      const double tol = 1e-9 * std::max(1.0, std::abs(extent));
      const struct { bool on_wall; double gap; const char* side; } faces[2] = {
          {std::abs(block.min[a] - scene.container.min[a]) <= tol, first - scene.container.min[a], "min"},
          {std::abs(block.max[a] - scene.container.max[a]) <= tol, scene.container.max[a] - last, "max"}};
      for (const auto& f : faces) {
        if (!f.on_wall || f.gap >= 0.75 * s) continue;
        char buf[400];
        std::snprintf(buf, sizeof buf,
                      "fluid block %zu: its first layer on the container's %s %c wall sits %.2f lattice spacings "
                      "from it (the block is %.4f spacings 2r = %.6g m across, not a whole number), so it starts "
                      "compressed and may blow up; make the extent a whole multiple of 2r (or r a little larger)",
                      b, f.side, axis[a], f.gap / s, extent / s, s);
        out.emplace_back(buf);
      }
    }
  }
  return out;
}

std::vector<glm::dvec3> sample_box_surface(const Box& box, double spacing) {
  const glm::dvec3 e = box.max - box.min;
  const int nx = surface_interval_count(e.x, spacing);
  const int ny = surface_interval_count(e.y, spacing);
  const int nz = surface_interval_count(e.z, spacing);
  std::vector<glm::dvec3> points;
  points.reserve(box_surface_count(box, spacing));
  for (int k = 0; k <= nz; ++k) {
    const double z = surface_coordinate(box.min.z, box.max.z, k, nz);
    for (int j = 0; j <= ny; ++j) {
      const double y = surface_coordinate(box.min.y, box.max.y, j, ny);
      // On a z or y face the whole row lies on the surface; elsewhere only its two ends do.
      // Visiting each lattice point at most once is what keeps edges and corners single.
      const bool whole_row = (k == 0 || k == nz || j == 0 || j == ny);
      const int step = whole_row ? 1 : nx;
      for (int i = 0; i <= nx; i += step) {
        points.emplace_back(surface_coordinate(box.min.x, box.max.x, i, nx), y, z);
      }
    }
  }
  return points;
}

InitialState sample_scene(const Scene& scene) {
  InitialState state;
  const double s = scene.lattice_spacing();
  for (const FluidBlock& block : scene.fluid_blocks) {
    std::vector<glm::dvec3> points = sample_fluid_block(block.box, s);
    state.fluid_positions.insert(state.fluid_positions.end(), points.begin(), points.end());
    state.fluid_velocities.insert(state.fluid_velocities.end(), points.size(), block.velocity);
  }
  state.boundary_positions =
      sample_box_surface(scene.container, scene.boundary_spacing * scene.particle_radius);
  return state;
}

}  // namespace dfpbf
