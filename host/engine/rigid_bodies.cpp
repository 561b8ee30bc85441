#include "engine/rigid_bodies.h"

#include "engine/point_conversion.h"
#include "scene/body_sampling.h"

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <cmath>

namespace dfpbf {

namespace {

std::vector<glm::dvec3> static_particles(const InitialState& initial) {
  std::vector<glm::dvec3> out;
  for (const BodySample& b : initial.bodies)
    if (!b.dynamic)
      out.insert(out.end(), initial.boundary_positions.begin() + static_cast<long>(b.first),
                 initial.boundary_positions.begin() + static_cast<long>(b.first + b.count));
  return out;
}

glm::dvec3 component(const double (&v)[3]) { return glm::dvec3(v[0], v[1], v[2]); }

}  // namespace

glm::dvec3 roll_pitch_yaw_degrees(const glm::dquat& q) {
  const glm::dmat3 r = glm::mat3_cast(q);  // r[column][row]
  const double roll = std::atan2(r[2][1], r[2][2]);
  const double pitch = -std::asin(std::clamp(r[0][2], -1.0, 1.0));
  const double yaw = std::atan2(r[0][1], r[0][0]);
  return glm::degrees(glm::dvec3(roll, pitch, yaw));
}

RigidBodies::RigidBodies(const Scene& scene, const InitialState& initial)
    : samples_(initial.bodies), gravity_(scene.gravity),
      obstacles_(scene.container.min, scene.container.max, body_layer_inset(scene.particle_radius),
                 static_particles(initial)) {
  for (const BodySample& b : samples_) {
    RigidBodyState s;
    s.centre = b.centre;
    if (b.dynamic) s.velocity = b.velocity, s.angular_velocity = b.angular_velocity;
    states_.push_back(s);
    rest_.emplace_back(initial.boundary_positions.begin() + static_cast<long>(b.first),
                       initial.boundary_positions.begin() + static_cast<long>(b.first + b.count));
  }
}

bool RigidBodies::any_dynamic() const {
  for (const BodySample& b : samples_)
    if (b.dynamic) return true;
  return false;
}

glm::dmat3 RigidBodies::inverse_world_inertia(std::size_t k) const {
  const glm::dmat3 r = glm::mat3_cast(states_[k].orientation);
  return r * glm::inverse(samples_[k].inertia) * glm::transpose(r);
}

glm::dvec3 RigidBodies::placed(std::size_t k, const glm::dvec3& rest_point) const {
  return glm::mat3_cast(states_[k].orientation) * (rest_point - samples_[k].centre) + states_[k].centre;
}

std::vector<glm::dvec3> RigidBodies::particles(std::size_t k) const {
  std::vector<glm::dvec3> out;
  out.reserve(rest_[k].size());
  for (const glm::dvec3& p : rest_[k]) out.push_back(placed(k, p));
  return out;
}

std::vector<glm::dvec3> RigidBodies::vertices(std::size_t k) const {
  std::vector<glm::dvec3> out;
  out.reserve(samples_[k].mesh.vertices.size());
  for (const glm::dvec3& p : samples_[k].mesh.vertices) out.push_back(placed(k, p));
  return out;
}

// docs/physics.md, "Rigid bodies", steps 1-4.
std::vector<BodyPose> RigidBodies::advance(double dt, const std::vector<BodyForce>& last) {
  for (std::size_t k = 0; k < samples_.size(); ++k) {
    if (!samples_[k].dynamic) continue;
    RigidBodyState& s = states_[k];
    const std::size_t id = k + 1;
    const glm::dvec3 f = id < last.size() ? component(last[id].force) : glm::dvec3(0.0);
    const glm::dvec3 tau = id < last.size() ? component(last[id].torque) : glm::dvec3(0.0);
    const glm::dvec3 tau_c = tau - glm::cross(s.centre, f);                                 // step 1
    const glm::dmat3 r = glm::mat3_cast(s.orientation);
    const glm::dmat3 inertia = r * samples_[k].inertia * glm::transpose(r);
    // Step 2 with the added-mass term: the fluid answers the last step's acceleration, so a
    // share M~ of it is carried as (M + M~) a = F + M g + M~ a_last, M~ the mass of the water
    // whose weight the fluid's mean force over the last two steps carries.
    const double mass = samples_[k].mass;
    const double g2 = glm::dot(gravity_, gravity_);
    const double added = g2 > 0.0 ? std::max(0.0, -glm::dot(0.5 * (f + s.last_force), gravity_)) / g2 : 0.0;
    const double share = added / mass;  // the inertia's added share, I~ = share I_w
    s.acceleration = (f + mass * gravity_ + added * s.acceleration) / (mass + added);
    s.angular_acceleration =
        (glm::inverse(inertia) * (tau_c - glm::cross(s.angular_velocity, inertia * s.angular_velocity)) +
         share * s.angular_acceleration) /
        (1.0 + share);
    s.last_force = f;
    s.velocity += dt * s.acceleration;
    s.angular_velocity += dt * s.angular_acceleration;
    s.centre += dt * s.velocity;                                                            // step 3
    const glm::dquat spin(0.0, s.angular_velocity.x, s.angular_velocity.y, s.angular_velocity.z);
    s.orientation = glm::normalize(s.orientation + (0.5 * dt) * (spin * s.orientation));
    resolve_contacts(k);                                                                    // step 4
  }
  return poses();
}

void RigidBodies::resolve_contacts(std::size_t k) {
  RigidBodyState& s = states_[k];
  std::vector<Contact> contacts = obstacles_.find(vertices(k), particles(k));
  if (contacts.empty()) return;
  ContactBody body{s.centre, s.velocity, s.angular_velocity, samples_[k].mass, inverse_world_inertia(k),
                   samples_[k].friction};
  resolve_contact_velocities(body, contacts);
  s.velocity = body.velocity;
  s.angular_velocity = body.angular_velocity;
  for (int push = 0; push < 10 && !contacts.empty(); ++push) {
    const Contact* deepest = &contacts[0];
    for (const Contact& c : contacts)
      if (c.depth > deepest->depth) deepest = &c;
    s.centre += deepest->depth * deepest->normal;
    contacts = obstacles_.find(vertices(k), particles(k));
  }
}

std::vector<BodyPose> RigidBodies::poses() const {
  std::vector<BodyPose> out(samples_.size() + 1);
  for (std::size_t k = 0; k < samples_.size(); ++k) {
    if (!samples_[k].dynamic) continue;
    const RigidBodyState& s = states_[k];
    const glm::dmat3 r = glm::mat3_cast(s.orientation);  // r[column][row]
    BodyPose& p = out[k + 1];
    for (int row = 0; row < 3; ++row)
      p.row[row] = Vec3{static_cast<float>(r[0][row]), static_cast<float>(r[1][row]), static_cast<float>(r[2][row])};
    p.translation = to_vec3(s.centre - r * samples_[k].centre);
    p.velocity = to_vec3(s.velocity);
    p.angular_velocity = to_vec3(s.angular_velocity);
    p.centre = to_vec3(s.centre);
  }
  return out;
}

}  // namespace dfpbf
