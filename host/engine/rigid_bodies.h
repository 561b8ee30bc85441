// The scene's rigid bodies as the engine moves them (docs/physics.md, "Rigid bodies"): each
// dynamic body's state in double on the host, advanced once a step from the fluid's force and
// torque of the step before, its weight and its contacts; the result is one pose a boundary body
// for Backend::set_body_poses, which moves the particles on the backend's side.
#pragma once

#include "engine/backend.h"
#include "engine/rigid_contacts.h"
#include "scene/sampling.h"
#include "scene/scene.h"

#include <glm/gtc/quaternion.hpp>
#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include <string>
#include <vector>

namespace dfpbf {

struct RigidBodyState {
  glm::dvec3 centre{0.0};                      // of mass, m
  glm::dquat orientation{1.0, 0.0, 0.0, 0.0};  // relative to the placed mesh
  glm::dvec3 velocity{0.0}, angular_velocity{0.0};
  // What the added-mass term of step 2 remembers of the step before (docs/physics.md): the
  // fluid's force and the accelerations the integration gave.
  glm::dvec3 last_force{0.0}, acceleration{0.0}, angular_acceleration{0.0};
};

// Roll, pitch and yaw in degrees of R = R_z(yaw) R_y(pitch) R_x(roll) (docs/physics.md).
glm::dvec3 roll_pitch_yaw_degrees(const glm::dquat& q);

class RigidBodies {
 public:
  RigidBodies(const Scene& scene, const InitialState& initial);

  std::size_t count() const { return samples_.size(); }   // the scene's bodies
  bool any_dynamic() const;
  const BodySample& sample(std::size_t k) const { return samples_[k]; }
  const RigidBodyState& state(std::size_t k) const { return states_[k]; }
  // Steps 1-5 for a step of dt. `last`: the fluid's force on each boundary body over the step
  // before (index = body id, 0 the container; empty before the first step or where not
  // collected). Returns one pose a boundary body (the container's and the static bodies' the
  // identity).
  std::vector<BodyPose> advance(double dt, const std::vector<BodyForce>& last);
  // The poses of the states as they are (the first step's set-up and the tests).
  std::vector<BodyPose> poses() const;
  // The body's particles at its current pose (world coordinates, double).
  std::vector<glm::dvec3> particles(std::size_t k) const;
  // The body's mesh vertices at its current pose.
  std::vector<glm::dvec3> vertices(std::size_t k) const;
  // Where the body's mesh vertex v is now.
  glm::dvec3 placed(std::size_t k, const glm::dvec3& rest_point) const;

 private:
  glm::dmat3 inverse_world_inertia(std::size_t k) const;
  void resolve_contacts(std::size_t k);

  std::vector<BodySample> samples_;
  std::vector<RigidBodyState> states_;
  std::vector<std::vector<glm::dvec3>> rest_;  // each body's particles at t = 0
  glm::dvec3 gravity_;
  ContactObstacles obstacles_;
};

}  // namespace dfpbf
