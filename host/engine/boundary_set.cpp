#include "engine/boundary_set.h"

#include "cuda/phases/grid_phases.cuh"
#include "engine/counting_sort_grid_cpu.h"
#include "engine/parallel_for.h"

#include <stdexcept>
#include <string>

namespace dfpbf {

BoundarySet prepare_boundary(const EngineConfig& config, const BoundaryInput& input) {
  const std::size_t n = input.x.size();
  if ((!input.v.empty() && input.v.size() != n) || (!input.body.empty() && input.body.size() != n))
    throw std::invalid_argument("prepare_boundary: positions, velocities and body ids differ in count");
  CountingSortGridCpu grid;
  const long outside = grid.sort(config.grid, input.x);
  if (outside >= 0) throw std::runtime_error("boundary particle " + std::to_string(outside) + " lies outside the grid");
  BoundarySet b;
  const auto& perm = grid.permutation();
  gather(perm, input.x, b.x);
  if (input.v.empty()) b.v.assign(n, Vec3{0, 0, 0});
  else gather(perm, input.v, b.v);
  if (input.body.empty()) b.body.assign(n, 0u);
  else gather(perm, input.body, b.body);
  if (input.surfaces && !input.surfaces->empty()) b.surfaces = input.surfaces;
  b.cell_start = grid.cell_start();
  b.volume.resize(n);
  const GridView view{config.grid, b.x.data(), b.cell_start.data()};
  parallel_for(static_cast<uint32_t>(n),
               BoundaryVolumePhase{view, b.body.data(), config.kernel, config.boundary_volume_scale, b.volume.data()});
  for (std::size_t k = 0; k < n; ++k) {
    b.body_count = b.body[k] + 1 > b.body_count ? b.body[k] + 1 : b.body_count;
    b.moving = b.moving || b.v[k].x != 0.0f || b.v[k].y != 0.0f || b.v[k].z != 0.0f;
  }
  return b;
}

BoundarySet posed_boundary(const EngineConfig& config, const BoundarySet& rest, const std::vector<BodyPose>& poses) {
  if (poses.size() != rest.body_count)
    throw std::invalid_argument("set_body_poses: " + std::to_string(poses.size()) + " poses for " +
                                std::to_string(rest.body_count) + " bodies");
  const std::size_t n = rest.x.size();
  std::vector<Vec3> x(n), v(n);
  parallel_for(static_cast<uint32_t>(n), RigidBoundaryPhase{rest.x.data(), rest.body.data(), poses.data(), x.data(), v.data()});
  CountingSortGridCpu grid;
  const long outside = grid.sort(config.grid, x);
  if (outside >= 0)
    throw std::runtime_error("boundary particle " + std::to_string(outside) + " of body " +
                             std::to_string(rest.body[static_cast<std::size_t>(outside)]) + " left the grid");
  BoundarySet b;
  const auto& perm = grid.permutation();
  gather(perm, x, b.x);
  gather(perm, v, b.v);
  gather(perm, rest.volume, b.volume);
  gather(perm, rest.body, b.body);
  b.surfaces = rest.surfaces;
  b.cell_start = grid.cell_start();
  b.body_count = rest.body_count;
  b.moving = true;
  return b;
}

}  // namespace dfpbf
