#include "scene/body_sampling.h"

#include "scene/mesh_properties.h"
#include "scene/scene_loader.h"
#include "scene/surface_sampling.h"

#include <glm/glm.hpp>

#include <cmath>
#include <unordered_map>

namespace dfpbf {

namespace {

// The samples of all bodies in cells of the lattice spacing, for "is a fluid point within one
// spacing of a body's layer".
class SampleHash {
 public:
  SampleHash(const std::vector<glm::dvec3>& points, std::size_t first, double cell) : points_(points), cell_(cell) {
    for (std::size_t k = first; k < points.size(); ++k) cells_[key(cell_of(points[k]))].push_back(k);
  }
  bool any_within(const glm::dvec3& p, double d) const {
    const glm::ivec3 c = cell_of(p);
    for (int i = -1; i <= 1; ++i)
      for (int j = -1; j <= 1; ++j)
        for (int k = -1; k <= 1; ++k) {
          const auto it = cells_.find(key(c + glm::ivec3(i, j, k)));
          if (it == cells_.end()) continue;
          for (std::size_t s : it->second)
            if (glm::length(points_[s] - p) < d) return true;
        }
    return false;
  }

 private:
  glm::ivec3 cell_of(const glm::dvec3& p) const { return glm::ivec3(glm::floor(p / cell_)); }
  static long long key(const glm::ivec3& c) {
    return (static_cast<long long>(c.x) * 73856093LL) ^ (static_cast<long long>(c.y) * 19349663LL) ^
           (static_cast<long long>(c.z) * 83492791LL);
  }
  const std::vector<glm::dvec3>& points_;
  double cell_;
  std::unordered_map<long long, std::vector<std::size_t>> cells_;
};

// Removes the fluid lattice points a body takes: inside its mesh, or nearer than 1.5 r to its
// boundary particles. A resting fluid keeps 2r (one lattice spacing) from a layer; the lattice
// meets a face at any offset, so its first layer outside lies between t and t + 2r from the
// body's layer for a threshold t, and t = 1.5 r centres that on 2r (t = 2r would leave a void of
// r on average, into which a body placed in the water first falls).
void displace_fluid(const Scene& scene, std::size_t first_body_sample, InitialState& state) {
  const double s = scene.lattice_spacing();
  const SampleHash near(state.boundary_positions, first_body_sample, s);
  std::vector<glm::dvec3> x, v;
  std::vector<std::size_t> removed(state.blocks.size(), 0);
  // Block membership follows the listing order of sample_fluid: block by block.
  std::size_t block = 0, left_in_block = state.blocks.empty() ? 0 : state.blocks[0].particles;
  for (std::size_t i = 0; i < state.fluid_positions.size(); ++i) {
    while (left_in_block == 0 && block + 1 < state.blocks.size()) left_in_block = state.blocks[++block].particles;
    --left_in_block;
    const glm::dvec3 p = state.fluid_positions[i];
    bool taken = near.any_within(p, 0.75 * s);
    for (const BodySample& b : state.bodies) {
      if (taken) break;
      const MeshBounds box = mesh_bounds(b.mesh);
      if (glm::all(glm::greaterThanEqual(p, box.min)) && glm::all(glm::lessThanEqual(p, box.max)))
        taken = inside_mesh(b.mesh, p);
    }
    if (taken) {
      ++removed[block];
      continue;
    }
    x.push_back(p);
    v.push_back(state.fluid_velocities[i]);
  }
  state.fluid_positions = std::move(x);
  state.fluid_velocities = std::move(v);
  for (std::size_t k = 0; k < state.blocks.size(); ++k) {
    state.blocks[k].particles -= removed[k];
    state.blocks[k].particle_volume = static_cast<double>(state.blocks[k].particles) * s * s * s;
  }
}

}  // namespace

void sample_bodies(const Scene& scene, InitialState& state) {
  if (scene.bodies.empty()) return;
  const double spacing = scene.boundary_spacing * scene.particle_radius;
  const std::size_t first_body_sample = state.boundary_positions.size();
  state.boundary_bodies.resize(state.boundary_positions.size(), 0u);
  for (std::size_t k = 0; k < scene.bodies.size(); ++k) {
    const RigidBodySettings& rb = scene.bodies[k];
    const std::string key = "bodies[" + std::to_string(k) + "]";
    BodySample b;
    b.name = rb.name;
    b.dynamic = rb.dynamic;
    b.velocity = rb.velocity;
    b.angular_velocity = rb.angular_velocity;
    b.friction = rb.friction;
    std::vector<glm::dvec3> samples;
    try {
      b.mesh = placed(load_obj_mesh(rb.mesh_path), MeshPlacement{rb.position, rb.rotation, rb.scale});
      check_closed_and_oriented(b.mesh, rb.mesh_path);
      samples = poisson_disk_surface_samples(inset_mesh(b.mesh, scene.particle_radius), spacing,
                                             static_cast<uint32_t>(rb.seed));
    } catch (const MeshError& e) {
      throw SceneError(scene.source_path + ": key '" + key + ".mesh': " + e.what());
    }
    const MassProperties m = mass_properties(b.mesh, rb.density);
    b.volume = m.volume;
    b.mass = m.mass;
    b.centre = m.centre;
    b.inertia = m.inertia;
    b.first = state.boundary_positions.size();
    b.count = samples.size();
    state.boundary_positions.insert(state.boundary_positions.end(), samples.begin(), samples.end());
    state.boundary_bodies.resize(state.boundary_positions.size(), static_cast<uint32_t>(k + 1));
    state.bodies.push_back(std::move(b));
  }
  displace_fluid(scene, first_body_sample, state);
}

}  // namespace dfpbf
