// Turns a scene into particles: the fluid blocks on one cubic lattice, the container's walls as
// one layer of boundary particles. Used by the engine and the reference alike, so both start
// identical (docs/scenes.md, "Sampling").
#pragma once

#include "scene/mesh.h"
#include "scene/scene.h"

#include <glm/mat3x3.hpp>

#include <glm/vec3.hpp>

#include <cstddef>
#include <string>
#include <vector>

namespace dfpbf {

// What one fluid block got: its particles (a particle belongs to the first block, in file
// order, whose box holds its centre), the volume they stand for (one lattice cell s^3 each) and
// the block's own volume. Against a wall the lattice keeps one spacing free, so a block there
// always stands for less than its box.
struct BlockSample {
  std::size_t particles = 0;
  double particle_volume = 0.0;  // particles * s^3, m^3
  double block_volume = 0.0;     // of the block's box, m^3
};

// One rigid body as sampled (body_sampling.h): its placed mesh and, for the dynamics, its mass
// properties at t = 0, and where its boundary particles are.
struct BodySample {
  std::string name;
  bool dynamic = false;
  TriangleMesh mesh;             // placed: world coordinates at t = 0
  double volume = 0.0;           // of the mesh, m^3
  double mass = 0.0;             // kg (density times volume)
  glm::dvec3 centre{0.0};        // centre of mass at t = 0
  glm::dmat3 inertia{0.0};       // about the centre, world axes at t = 0, kg m^2
  glm::dvec3 velocity{0.0}, angular_velocity{0.0};
  double friction = 0.5;
  std::size_t first = 0;         // its boundary particles: boundary_positions[first, first + count)
  std::size_t count = 0;
};

struct InitialState {
  std::vector<glm::dvec3> fluid_positions;
  std::vector<glm::dvec3> fluid_velocities;
  // The container's lattice first (body 0), then each rigid body's samples (body k + 1 for
  // scene.bodies[k]).
  std::vector<glm::dvec3> boundary_positions;
  std::vector<uint32_t> boundary_bodies;  // one a boundary particle
  std::vector<BlockSample> blocks;  // one entry a scene block, in file order
  std::vector<BodySample> bodies;   // one a scene body, in file order
};

// One axis of the scene's fluid lattice: point k lies at origin + k * spacing, 0 <= k < count.
// Every point keeps at least one spacing from both walls of the container; the lattice starts
// exactly one spacing from the min wall, or from the max wall where the blocks touch only that
// wall on this axis, so that a resting block starts at rest density against the wall it stands
// on (the calibrated boundary, docs/physics.md).
struct LatticeAxis {
  double origin = 0.0;
  long count = 0;
};
LatticeAxis fluid_lattice_axis(const Scene& scene, int axis);

// Fluid particles: the lattice points whose cell (the cube of side s around the point) lies
// inside the union of the blocks. Blocks may have any size and position inside the container
// and may overlap; no point is taken twice. Listed block by block (each point with the first
// block holding its centre, with that block's velocity), within a block x fastest, then y, z.
void sample_fluid(const Scene& scene, InitialState& state);

// Boundary particles on the six faces of a box: per axis n = ceil(E/s) intervals of equal
// length E/n <= s, every lattice point on the surface once (edges and corners not repeated).
std::vector<glm::dvec3> sample_box_surface(const Box& box, double spacing);

// Both; throws SceneError (scene_loader.h) when no block holds a single particle.
InitialState sample_scene(const Scene& scene);

// One line a block for the run's log: how many particles it got and the volume they stand for
// against the block's own volume ("fluid block 0: 34,749 particles standing for 4.343 m^3 of
// its 5.000 m^3 (86.9 %)"), and a note for a block that got none.
std::vector<std::string> describe_fluid_sampling(const InitialState& state);

// The per-axis count of box-surface intervals, and the number of points sample_box_surface
// gives. E/s is read with a tolerance of 1e-9, so an extent meant as a multiple of s counts as
// that multiple even where floating point lands just above it (0.28 / 0.04 is 7.000000000000001).
int surface_interval_count(double extent, double spacing);   // max(ceil(E/s - 1e-9), 1)
std::size_t box_surface_count(const Box& box, double spacing);  // points sample_box_surface gives

}  // namespace dfpbf
