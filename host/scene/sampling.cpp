// The fluid lattice and the box-surface lattice (sampling.h, docs/scenes.md "Sampling"). Engine
// and reference both start from these positions, so the order of the points is fixed and
// documented: block by block, within a block x varies fastest, then y, then z.
#include "scene/sampling.h"

#include "scene/body_sampling.h"
#include "scene/scene_loader.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace dfpbf {

namespace {

// Comparisons of coordinates against faces allow this share of a spacing, so that a block meant
// to end on a lattice plane or a half-way plane does so although floating point lands a little
// off it (0.28 / 0.04 is 7.000000000000001).
constexpr double kTolerance = 1e-7;

// E/s read with a small tolerance, so that an extent meant as k spacings counts as k even when
// the division lands just above k in floating point (ceil would then give k + 1).
double spacings_in(double extent, double spacing) { return extent / spacing - 1e-9; }

// The coordinate of lattice point i of n intervals on [lo, hi]. The last point is hi itself,
// not lo + n * (hi - lo) / n, so that points on the max faces lie exactly on them.
double surface_coordinate(double lo, double hi, int i, int n) {
  if (i == n) return hi;
  return lo + (hi - lo) * static_cast<double>(i) / static_cast<double>(n);
}

bool inside_closure(const Box& b, const glm::dvec3& p, double tol) {
  for (int a = 0; a < 3; ++a)
    if (p[a] < b.min[a] - tol || p[a] > b.max[a] + tol) return false;
  return true;
}

// Whether the lattice cell of side s around p lies inside the union of the blocks: the cell's 27
// corner, edge, face and centre points each lie in some block. (Exact for one block and for
// blocks that meet along faces; a gap between blocks thinner than half a spacing may pass.)
bool cell_inside_union(const std::vector<FluidBlock>& blocks, const glm::dvec3& p, double s, double tol) {
  for (int i = -1; i <= 1; ++i)
    for (int j = -1; j <= 1; ++j)
      for (int k = -1; k <= 1; ++k) {
        const glm::dvec3 q = p + 0.5 * s * glm::dvec3(i, j, k);
        bool covered = false;
        for (const FluidBlock& b : blocks)
          if (inside_closure(b.box, q, tol)) {
            covered = true;
            break;
          }
        if (!covered) return false;
      }
  return true;
}

std::string thousands(std::size_t n) {
  std::string digits = std::to_string(n), out;
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) out += ',';
    out += digits[i];
  }
  return out;
}

}  // namespace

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

LatticeAxis fluid_lattice_axis(const Scene& scene, int a) {
  const double s = scene.lattice_spacing();
  const double lo = scene.container.min[a], hi = scene.container.max[a];
  LatticeAxis axis;
  const double free_spacings = (hi - lo) / s - 2.0;  // room between the two one-spacing margins
  if (!(s > 0.0) || !(free_spacings > -kTolerance)) return axis;
  axis.count = static_cast<long>(std::floor(free_spacings + kTolerance)) + 1;
  bool touches_min = false, touches_max = false;
  for (const FluidBlock& b : scene.fluid_blocks) {
    touches_min = touches_min || std::abs(b.box.min[a] - lo) <= kTolerance * s;
    touches_max = touches_max || std::abs(b.box.max[a] - hi) <= kTolerance * s;
  }
  // A block standing only against the max wall gets its layer one spacing from that wall; in
  // every other case (min wall, both, neither) the lattice starts one spacing from the min wall,
  // and the gap at the max wall is between one and two spacings.
  axis.origin = (touches_max && !touches_min) ? hi - s - static_cast<double>(axis.count - 1) * s : lo + s;
  return axis;
}

void sample_fluid(const Scene& scene, InitialState& state) {
  const double s = scene.lattice_spacing();
  const double tol = kTolerance * s;
  const LatticeAxis axes[3] = {fluid_lattice_axis(scene, 0), fluid_lattice_axis(scene, 1),
                               fluid_lattice_axis(scene, 2)};
  const std::vector<FluidBlock>& blocks = scene.fluid_blocks;
  state.blocks.assign(blocks.size(), BlockSample{});
  for (std::size_t bi = 0; bi < blocks.size(); ++bi) {
    const Box& box = blocks[bi].box;
    BlockSample& report = state.blocks[bi];
    const glm::dvec3 e = box.max - box.min;
    report.block_volume = e.x * e.y * e.z;
    // The index range of the lattice points whose centre lies in the block (closure).
    long first[3], last[3];
    bool empty = false;
    for (int a = 0; a < 3; ++a) {
      const double o = axes[a].origin;
      first[a] = std::max(0L, static_cast<long>(std::ceil((box.min[a] - o) / s - kTolerance)));
      last[a] = std::min(axes[a].count - 1, static_cast<long>(std::floor((box.max[a] - o) / s + kTolerance)));
      empty = empty || first[a] > last[a];
    }
    if (empty) continue;
    for (long k = first[2]; k <= last[2]; ++k) {
      for (long j = first[1]; j <= last[1]; ++j) {
        for (long i = first[0]; i <= last[0]; ++i) {
          const glm::dvec3 p(axes[0].origin + static_cast<double>(i) * s, axes[1].origin + static_cast<double>(j) * s,
                             axes[2].origin + static_cast<double>(k) * s);
          // A point whose centre an earlier block holds is that block's, taken there or refused there.
          bool earlier = false;
          for (std::size_t o = 0; o < bi && !earlier; ++o) earlier = inside_closure(blocks[o].box, p, tol);
          if (earlier) continue;
          // The common case first: the whole cell inside this block.
          bool take = true;
          for (int a = 0; a < 3 && take; ++a)
            take = p[a] - 0.5 * s >= box.min[a] - tol && p[a] + 0.5 * s <= box.max[a] + tol;
          if (!take) take = cell_inside_union(blocks, p, s, tol);
          if (!take) continue;
          state.fluid_positions.push_back(p);
          state.fluid_velocities.push_back(blocks[bi].velocity);
          ++report.particles;
        }
      }
    }
    report.particle_volume = static_cast<double>(report.particles) * s * s * s;
  }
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
  sample_fluid(scene, state);
  if (state.fluid_positions.empty()) {
    throw SceneError(scene.source_path + ": key 'fluid_blocks': no block holds a single particle: a lattice cell (2r = " +
                     std::to_string(scene.lattice_spacing()) +
                     " m on a side) fits inside no block at one spacing or more from the walls; make a block larger "
                     "or particle_radius smaller");
  }
  state.boundary_positions = sample_box_surface(scene.container, scene.boundary_spacing * scene.particle_radius);
  state.boundary_bodies.assign(state.boundary_positions.size(), 0u);
  sample_bodies(scene, state);
  if (state.fluid_positions.empty())
    throw SceneError(scene.source_path + ": key 'bodies': the bodies take every fluid particle of the blocks");
  return state;
}

std::vector<std::string> describe_fluid_sampling(const InitialState& state) {
  std::vector<std::string> out;
  for (std::size_t b = 0; b < state.blocks.size(); ++b) {
    const BlockSample& r = state.blocks[b];
    char buf[300];
    if (r.particles == 0) {
      std::snprintf(buf, sizeof buf,
                    "fluid block %zu: no particles (earlier blocks hold its box, or no lattice cell fits in it "
                    "one spacing from the walls)",
                    b);
    } else {
      std::snprintf(buf, sizeof buf, "fluid block %zu: %s particles standing for %.4g m^3 of its %.4g m^3 (%.1f %%)", b,
                    thousands(r.particles).c_str(), r.particle_volume, r.block_volume,
                    100.0 * r.particle_volume / r.block_volume);
    }
    out.emplace_back(buf);
  }
  return out;
}

}  // namespace dfpbf
