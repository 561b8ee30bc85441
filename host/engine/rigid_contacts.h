// Contacts of a dynamic body with the container and the static bodies (docs/physics.md, "Rigid
// bodies", contacts): found at the body's particles, resolved by velocity impulses (restitution 0,
// Coulomb friction) and position pushes, so that a body never passes a wall.
#pragma once

#include "scene/point_hash.h"

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include <cstddef>
#include <vector>

namespace dfpbf {

struct Contact {
  glm::dvec3 point, normal;  // normal points from the obstacle into the body
  double depth = 0.0;        // > 0
};

// What the bodies can touch: the container's walls and the static bodies' particles.
class ContactObstacles {
 public:
  // inset: how far a layer lies inside its mesh (body_layer_inset); a body's particles stay
  // twice that from a static body's particles (the meshes touch there), its mesh's vertices
  // inside the container.
  ContactObstacles(const glm::dvec3& container_min, const glm::dvec3& container_max, double inset,
                   std::vector<glm::dvec3> static_particles);
  // The contacts in the documented order: the mesh's vertices with the container (vertex by
  // vertex, axes x, y, z, min side then max), then the particles with their nearest static
  // particle.
  std::vector<Contact> find(const std::vector<glm::dvec3>& vertices, const std::vector<glm::dvec3>& particles) const;

 private:
  glm::dvec3 min_, max_;
  double inset_;
  std::vector<glm::dvec3> static_;
  PointHash near_;  // cells of twice the inset
};

// The state the contact response changes.
struct ContactBody {
  glm::dvec3 centre, velocity, angular_velocity;
  double mass;
  glm::dmat3 inverse_inertia;  // world axes, at the current orientation
  double friction;
};

// Step 1 of the response: kContactSweeps sweeps of impulses over the contacts in order.
constexpr int kContactSweeps = 20;
void resolve_contact_velocities(ContactBody& body, const std::vector<Contact>& contacts);

}  // namespace dfpbf
