// The reference's rigid bodies: docs/physics.md, "Rigid bodies" (a dynamic body's step 1-5 and
// its contacts), read literally in double precision and written apart from the engine's, so
// that a mistake in one is not repeated in the other. The fluid's force and torque on each body
// come from the solver (ReferenceSolver::body_force(), body_torque()); this class only turns them
// into motion and places the bodies' boundary particles. Internal to host/reference/.
#pragma once

#include "reference/reference_neighbours.h"
#include "scene/sampling.h"
#include "scene/scene.h"

#include <glm/gtc/quaternion.hpp>
#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include <cstddef>
#include <memory>
#include <vector>

namespace dfpbf::reference {

// One body's pose and motion: c (centre of mass), q (unit quaternion relative to the placed
// mesh, 1 at t = 0), v and omega (world axes).
struct ReferenceBodyState {
  glm::dvec3 centre{0.0};
  glm::dquat orientation{1.0, 0.0, 0.0, 0.0};  // (w, x, y, z)
  glm::dvec3 velocity{0.0}, angular_velocity{0.0};
  // The added-mass term's memory (docs/physics.md, step 2): the last step's fluid force and the
  // accelerations step 2 gave.
  glm::dvec3 last_force{0.0}, acceleration{0.0}, angular_acceleration{0.0};
};

// R(q) of a unit quaternion, and the Hamilton product a (x) b, written out here rather than
// taken from glm so that the convention is the one docs/physics.md states.
glm::dmat3 rotation_matrix(const glm::dquat& q);
glm::dquat quaternion_product(const glm::dquat& a, const glm::dquat& b);

// A contact (docs/physics.md "Contacts"): a point p of the body (a mesh vertex for the
// container, one of its particles for a static body), a normal n and a depth d > 0.
struct BodyContact {
  glm::dvec3 point{0.0};
  glm::dvec3 normal{0.0};
  double depth = 0.0;
};

class ReferenceRigidBodies {
 public:
  // One body a scene body (initial.bodies, in scene order). Throws std::runtime_error where
  // initial.bodies does not match scene.bodies or a body's particles are out of range.
  ReferenceRigidBodies(const Scene& scene, const InitialState& initial);

  const std::vector<ReferenceBodyState>& states() const { return states_; }
  bool any_dynamic() const;

  // Steps 1-4 of every dynamic body over a step of dt, with force[k] and torque[k] (about the
  // origin) the fluid's on scene body k over the step before.
  void advance(double dt, const std::vector<glm::dvec3>& force, const std::vector<glm::dvec3>& torque);
  // Step 5: x_b = R (x0_b - c0) + c and v_b = v + omega x (x_b - c) for every dynamic body's
  // particles (indices into the solver's boundary arrays); static bodies' entries are untouched.
  void place_particles(std::vector<glm::dvec3>& xb, std::vector<glm::dvec3>& ub) const;
  // Body k's placed mesh's vertices where the body is now, x = R (x0 - c0) + c.
  std::vector<glm::dvec3> posed_vertices(std::size_t k) const;

  // Body k's contacts at `pose`, in the documented order: the container's vertex by vertex of
  // the placed mesh (axes x, y, z, min side then max), then the static bodies' particle by
  // particle (for each particle, the static bodies in scene order).
  std::vector<BodyContact> contacts(std::size_t k, const ReferenceBodyState& pose) const;

 private:
  struct Body {
    bool dynamic = false;
    double mass = 0.0, friction = 0.0;
    glm::dvec3 centre0{0.0};
    glm::dmat3 inertia0{0.0}, inertia0_inverse{0.0};  // I0 and its inverse, about c0, t = 0
    std::vector<glm::dvec3> offsets;                  // x0_b - c0, its particles
    std::vector<glm::dvec3> vertex_offsets;           // x0 - c0, its placed mesh's vertices
    std::size_t first = 0;                            // its particles in the boundary arrays
  };
  // A static body's particles, binned at 2r (a contact needs |p - q| < 2r). Shared, so that the
  // bins' reference to the points survives copies and moves of this object.
  struct StaticLayer {
    StaticLayer(std::vector<glm::dvec3> p, double cell) : points(std::move(p)), bins(points, cell) {}
    std::vector<glm::dvec3> points;
    Bins bins;
  };

  void integrate(std::size_t k, double dt, const glm::dvec3& force, const glm::dvec3& torque);
  void resolve_velocities(std::size_t k, const std::vector<BodyContact>& list);
  void push_out(std::size_t k, std::vector<BodyContact> list);
  void container_contacts(const glm::dvec3& p, std::vector<BodyContact>& out) const;
  void static_contact(const StaticLayer& layer, const glm::dvec3& p, std::vector<BodyContact>& out) const;
  glm::dmat3 inverse_world_inertia(const Body& b, const glm::dquat& q) const;

  double inset_ = 0.0;  // body_layer_inset: a layer lies this far inside its mesh
  Box container_;
  glm::dvec3 gravity_{0.0};
  std::vector<Body> bodies_;
  std::vector<ReferenceBodyState> states_;
  std::vector<std::shared_ptr<const StaticLayer>> static_layers_;  // in scene order
};

}  // namespace dfpbf::reference
