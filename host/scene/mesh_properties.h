// What the rigid bodies need of a closed, outward-oriented mesh (mesh.h): its mass properties
// (for the dynamics, docs/physics.md "Rigid bodies"), the surface moved inwards by a distance
// (where its boundary particles go, so that the fluid meets the mesh's own surface), and whether
// a point lies inside (for the tests and checks that no fluid particle enters a body).
#pragma once

#include "scene/mesh.h"

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

namespace dfpbf {

// The solid the mesh encloses, of uniform density (kg/m^3): volume (m^3), mass (kg), centre of
// mass and inertia tensor about it (kg m^2, the mesh's axes). Exact for the polyhedron (the
// divergence theorem over the tetrahedra of each triangle with the origin).
struct MassProperties {
  double volume = 0.0;
  double mass = 0.0;
  glm::dvec3 centre{0.0};
  glm::dmat3 inertia{0.0};
};
MassProperties mass_properties(const TriangleMesh& mesh, double density);

// The surface moved inwards by `distance` (m): each vertex moves so that the planes of the
// triangles around it move by `distance` along their normals, in the least-squares sense over the
// directions those normals span (a cube's corner moves along all three axes, a point of a smooth
// patch along its normal), by at most sqrt(3) distance (a cube's corner; a sharper wedge or spike
// is cut there). Exact for convex polyhedra whose vertices join at most three planes at angles no
// sharper than a cube's; for a curved surface, within the curvature's second order. Same
// triangles; where a part is thinner than 2 distance its vertices cross it (body_sampling.cpp
// refuses that).
TriangleMesh inset_mesh(const TriangleMesh& mesh, double distance);

// The generalised winding number of the closed mesh about p: 1 inside, 0 outside (Jacobson et
// al. 2013, the solid angle of each triangle, Van Oosterom & Strackee 1983), robust near the
// surface. inside_mesh: winding number > 0.5.
double winding_number(const TriangleMesh& mesh, const glm::dvec3& p);
bool inside_mesh(const TriangleMesh& mesh, const glm::dvec3& p);

// The nearest point of the surface to p (brute force over the triangles; the first of equal
// distances), and the distance to it.
glm::dvec3 nearest_point_on_mesh(const TriangleMesh& mesh, const glm::dvec3& p);
double distance_to_mesh(const TriangleMesh& mesh, const glm::dvec3& p);

// The axis-aligned bounds of the vertices.
struct MeshBounds {
  glm::dvec3 min{0.0}, max{0.0};
};
MeshBounds mesh_bounds(const TriangleMesh& mesh);

}  // namespace dfpbf
