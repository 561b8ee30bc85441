#include "scene/body_sampling.h"

#include "scene/mesh_properties.h"
#include "scene/point_hash.h"
#include "scene/scene_loader.h"
#include "scene/surface_sampling.h"

#include <glm/glm.hpp>

#include <cmath>
#include <cstdio>

namespace dfpbf {

namespace {

// Removes the fluid lattice points a body takes: inside its mesh, or nearer than 1.5 r to its
// boundary particles. The lattice meets a face at any offset, so its first layer outside lies
// between t and t + 2r from the body's layer for a threshold t: t = 1.5 r keeps every lattice
// particle at least 1.5 r from the layer, above the 1.2-1.4 r that water under load keeps, so no
// shipped scene starts compressed against a body (t = r threw particles off the hull at 2 m/s in
// the first steps of boat_in_wind; EngineSimulation.ShippedScenesStartCalmly).
void displace_fluid(const Scene& scene, std::size_t first_body_sample, InitialState& state) {
  const double s = scene.lattice_spacing();
  const std::vector<glm::dvec3>& samples = state.boundary_positions;
  const PointHash near(samples, first_body_sample, s);
  std::vector<glm::dvec3> x, v;
  std::vector<std::size_t> removed(state.blocks.size(), 0);
  // Block membership follows the listing order of sample_fluid: block by block.
  std::size_t block = 0, left_in_block = state.blocks.empty() ? 0 : state.blocks[0].particles;
  for (std::size_t i = 0; i < state.fluid_positions.size(); ++i) {
    while (left_in_block == 0 && block + 1 < state.blocks.size()) left_in_block = state.blocks[++block].particles;
    --left_in_block;
    const glm::dvec3 p = state.fluid_positions[i];
    bool taken = near.any_near(p, [&](std::size_t k) { return glm::length(samples[k] - p) < 0.75 * s; });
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

// A part thinner than twice the inset d has no inside left once moved in by d: its moved vertices
// come out near (or past) the other side. Each must stay inside, at least d / 4 from the surface
// (a vertex next to a crease but not on it, moved along its own normal only, may end nearer than
// d: the per-vertex inset of mesh_properties.h is not an exact offset surface).
void check_thick_enough(const TriangleMesh& mesh, const TriangleMesh& inset, double r, double d_inset,
                        const std::string& path) {
  for (std::size_t k = 0; k < inset.vertices.size(); ++k) {
    const glm::dvec3 p = inset.vertices[k];
    const double d = distance_to_mesh(mesh, p);
    if (inside_mesh(mesh, p) && d >= 0.25 * d_inset) continue;
    char buf[400];
    std::snprintf(buf, sizeof buf,
                  ": too thin for particle_radius %g m: vertex v%zu moved inwards by the layer's inset %.3g m lies "
                  "%.3g m from the surface%s (every part must be thicker than %.3g m, twice the inset; scale the mesh "
                  "up or make r smaller)",
                  r, k + 1, d_inset, d, inside_mesh(mesh, p) ? "" : ", outside the mesh", 2.0 * d_inset);
    throw MeshError(path + buf);
  }
}

}  // namespace

double body_layer_inset(double particle_radius) { return 0.65 * particle_radius; }

void sample_bodies(const Scene& scene, InitialState& state) {
  if (scene.bodies.empty()) return;
  const std::size_t first_body_sample = state.boundary_positions.size();
  state.boundary_bodies.resize(state.boundary_positions.size(), 0u);
  for (std::size_t k = 0; k < scene.bodies.size(); ++k) {
    const RigidBodySettings& rb = scene.bodies[k];
    const double spacing = rb.spacing * scene.particle_radius;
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
      const double d_inset = body_layer_inset(scene.particle_radius);
      const TriangleMesh inset = inset_mesh(b.mesh, d_inset);
      check_thick_enough(b.mesh, inset, scene.particle_radius, d_inset, rb.mesh_path);
      samples = poisson_disk_surface_samples(inset, spacing, static_cast<uint32_t>(rb.seed), 30.0);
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
