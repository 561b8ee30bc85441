// The reference's rigid bodies (reference_rigid_bodies.h): docs/physics.md, "Rigid bodies",
// "A dynamic body's step" 1-5 and "Contacts", in the documented order, with plain loops.
#include "reference/reference_rigid_bodies.h"
#include "scene/body_sampling.h"

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

namespace dfpbf::reference {

glm::dmat3 rotation_matrix(const glm::dquat& q) {
  const double w = q.w, x = q.x, y = q.y, z = q.z;
  glm::dmat3 m;  // glm is column-major: m[column][row]
  m[0][0] = 1.0 - 2.0 * (y * y + z * z);
  m[1][0] = 2.0 * (x * y - w * z);
  m[2][0] = 2.0 * (x * z + w * y);
  m[0][1] = 2.0 * (x * y + w * z);
  m[1][1] = 1.0 - 2.0 * (x * x + z * z);
  m[2][1] = 2.0 * (y * z - w * x);
  m[0][2] = 2.0 * (x * z - w * y);
  m[1][2] = 2.0 * (y * z + w * x);
  m[2][2] = 1.0 - 2.0 * (x * x + y * y);
  return m;
}

// (a0, a) (x) (b0, b) = (a0 b0 - a . b, a0 b + b0 a + a x b).
glm::dquat quaternion_product(const glm::dquat& a, const glm::dquat& b) {
  const glm::dvec3 av(a.x, a.y, a.z), bv(b.x, b.y, b.z);
  const double w = a.w * b.w - glm::dot(av, bv);
  const glm::dvec3 v = a.w * bv + b.w * av + glm::cross(av, bv);
  return glm::dquat(w, v.x, v.y, v.z);
}

ReferenceRigidBodies::ReferenceRigidBodies(const Scene& scene, const InitialState& initial)
    : inset_(body_layer_inset(scene.particle_radius)), container_(scene.container), gravity_(scene.gravity) {
  if (initial.bodies.size() != scene.bodies.size()) {
    throw std::runtime_error("reference solver: the initial state has " + std::to_string(initial.bodies.size()) +
                             " bodies, the scene " + std::to_string(scene.bodies.size()));
  }
  for (const BodySample& s : initial.bodies) {
    if (s.first + s.count > initial.boundary_positions.size()) {
      throw std::runtime_error("reference solver: body '" + s.name + "' has particles beyond the boundary's");
    }
    if (s.dynamic && !(s.mass > 0.0)) {
      throw std::runtime_error("reference solver: dynamic body '" + s.name + "' has no positive mass");
    }
    Body b;
    b.dynamic = s.dynamic;
    b.mass = s.mass;
    b.friction = s.friction;
    b.centre0 = s.centre;
    b.inertia0 = s.inertia;
    if (s.dynamic) b.inertia0_inverse = glm::inverse(s.inertia);
    b.first = s.first;
    const auto begin = initial.boundary_positions.begin() + static_cast<std::ptrdiff_t>(s.first);
    const std::vector<glm::dvec3> x0(begin, begin + static_cast<std::ptrdiff_t>(s.count));
    for (const glm::dvec3& p : x0) b.offsets.push_back(p - s.centre);
    for (const glm::dvec3& p : s.mesh.vertices) b.vertex_offsets.push_back(p - s.centre);
    ReferenceBodyState st;
    st.centre = s.centre;
    // A static body never moves (v_b = 0), whatever velocity its scene entry gives.
    if (s.dynamic) {
      st.velocity = s.velocity;
      st.angular_velocity = s.angular_velocity;
    } else {
      static_layers_.push_back(std::make_shared<const StaticLayer>(x0, 2.0 * inset_));
    }
    bodies_.push_back(std::move(b));
    states_.push_back(st);
  }
}

bool ReferenceRigidBodies::any_dynamic() const {
  for (const Body& b : bodies_)
    if (b.dynamic) return true;
  return false;
}

// I_w^-1 = (R I0 R^T)^-1 = R I0^-1 R^T, R = R(q).
glm::dmat3 ReferenceRigidBodies::inverse_world_inertia(const Body& b, const glm::dquat& q) const {
  const glm::dmat3 r = rotation_matrix(q);
  return r * b.inertia0_inverse * glm::transpose(r);
}

void ReferenceRigidBodies::advance(double dt, const std::vector<glm::dvec3>& force,
                                   const std::vector<glm::dvec3>& torque) {
  if (force.size() != bodies_.size() || torque.size() != bodies_.size()) {
    throw std::logic_error("reference solver: one force and torque a body expected");
  }
  for (std::size_t k = 0; k < bodies_.size(); ++k) {
    if (!bodies_[k].dynamic) continue;
    integrate(k, dt, force[k], torque[k]);
    // 4. Contacts at the pose after step 3: the velocity sweeps, then the pushes.
    std::vector<BodyContact> list = contacts(k, states_[k]);
    resolve_velocities(k, list);
    push_out(k, std::move(list));
  }
}

// Steps 1-3 of docs/physics.md "A dynamic body's step": semi-implicit Euler, explicit in the
// coupling (F and tau are the fluid's answer to the pose of the step before).
void ReferenceRigidBodies::integrate(std::size_t k, double dt, const glm::dvec3& force, const glm::dvec3& torque) {
  const Body& b = bodies_[k];
  ReferenceBodyState& s = states_[k];
  // 1. tau_c = tau - c x F, the torque about the centre of mass.
  const glm::dvec3 tau_c = torque - glm::cross(s.centre, force);
  // 2. With M~ = max(0, -((F + F_last) / 2) . g) / |g|^2 (0 without gravity) and s = M~ / M:
  // a = (F + M g + M~ a_last) / (M + M~), alpha = (I_w^-1 (tau_c - omega x (I_w omega)) +
  // s alpha_last) / (1 + s), I_w of the current q; v += dt a, omega += dt alpha.
  const glm::dmat3 r = rotation_matrix(s.orientation);
  const glm::dmat3 inertia_w = r * b.inertia0 * glm::transpose(r);
  const glm::dmat3 inverse_w = inverse_world_inertia(b, s.orientation);
  const glm::dvec3 gyro = glm::cross(s.angular_velocity, inertia_w * s.angular_velocity);
  const double g2 = glm::dot(gravity_, gravity_);
  const glm::dvec3 mean_force = 0.5 * (force + s.last_force);
  const double added = g2 > 0.0 ? std::max(0.0, -glm::dot(mean_force, gravity_)) / g2 : 0.0;
  const double share = added / b.mass;
  s.acceleration = (force + b.mass * gravity_ + added * s.acceleration) / (b.mass + added);
  s.angular_acceleration = (inverse_w * (tau_c - gyro) + share * s.angular_acceleration) / (1.0 + share);
  s.last_force = force;
  s.velocity += dt * s.acceleration;
  s.angular_velocity += dt * s.angular_acceleration;
  // 3. c += dt v; q = normalise(q + (dt/2) (0, omega) (x) q), with the new v and omega.
  s.centre += dt * s.velocity;
  const glm::dvec3& w = s.angular_velocity;
  const glm::dquat dq = quaternion_product(glm::dquat(0.0, w.x, w.y, w.z), s.orientation);
  const double h = 0.5 * dt;
  glm::dquat q(s.orientation.w + h * dq.w, s.orientation.x + h * dq.x, s.orientation.y + h * dq.y,
               s.orientation.z + h * dq.z);
  const double norm = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  s.orientation = glm::dquat(q.w / norm, q.x / norm, q.y / norm, q.z / norm);
}

// The container's contacts vertex by vertex of the placed mesh, then the static bodies'
// particle by particle; both at the pose, x = R (x0 - c0) + c.
std::vector<BodyContact> ReferenceRigidBodies::contacts(std::size_t k, const ReferenceBodyState& pose) const {
  const Body& b = bodies_.at(k);
  const glm::dmat3 r = rotation_matrix(pose.orientation);
  std::vector<BodyContact> out;
  for (const glm::dvec3& offset : b.vertex_offsets) container_contacts(r * offset + pose.centre, out);
  if (!static_layers_.empty()) {
    for (const glm::dvec3& offset : b.offsets) {
      const glm::dvec3 p = r * offset + pose.centre;
      for (const auto& layer : static_layers_) static_contact(*layer, p, out);
    }
  }
  return out;
}

// Container, at a mesh vertex p: per axis a, d = min_a - p_a with n = +e_a, then d = p_a - max_a
// with n = -e_a. The walls are planes, so vertices inside keep the whole mesh inside.
void ReferenceRigidBodies::container_contacts(const glm::dvec3& p, std::vector<BodyContact>& out) const {
  for (int a = 0; a < 3; ++a) {
    glm::dvec3 n(0.0);
    const double d_min = container_.min[a] - p[a];
    if (d_min > 0.0) {
      n[a] = 1.0;
      out.push_back(BodyContact{p, n, d_min});
    }
    const double d_max = p[a] - container_.max[a];
    if (d_max > 0.0) {
      n[a] = -1.0;
      out.push_back(BodyContact{p, n, d_max});
    }
  }
}

// Static body: q its particle nearest p (the first of equal distances), d = 2 d_in - |p - q|,
// n = (p - q)/|p - q|. Both layers lie d_in (the inset) inside their surfaces, so d > 0 is an
// overlap of the surfaces. A particle exactly on q has no normal and gives no contact.
void ReferenceRigidBodies::static_contact(const StaticLayer& layer, const glm::dvec3& p,
                                          std::vector<BodyContact>& out) const {
  int nearest = -1;
  double best = 0.0;
  for (int i : layer.bins.within(p)) {  // |p - q| < 2 d_in, ascending
    const double dist = glm::length(p - layer.points[i]);
    if (nearest < 0 || dist < best) {
      nearest = i;
      best = dist;
    }
  }
  if (nearest < 0 || !(best > 0.0)) return;
  const double d = 2.0 * inset_ - best;
  if (d > 0.0) out.push_back(BodyContact{p, (p - layer.points[nearest]) / best, d});
}

namespace {

// t_1 = normalise(n x a), t_2 = n x t_1, with a the coordinate axis least along n (the smallest
// |n_a|, the first of equals).
void tangents(const glm::dvec3& n, glm::dvec3& t1, glm::dvec3& t2) {
  int least = 0;
  for (int a = 1; a < 3; ++a)
    if (std::abs(n[a]) < std::abs(n[least])) least = a;
  glm::dvec3 axis(0.0);
  axis[least] = 1.0;
  t1 = glm::normalize(glm::cross(n, axis));
  t2 = glm::cross(n, t1);
}

}  // namespace

// Contacts 1: 20 sweeps over the list in order, projected Gauss-Seidel with accumulated impulses
// (restitution 0, Coulomb friction mu), with I_w of the pose after step 3. Each contact keeps
// its totals P_n >= 0, P_1 and P_2 (zero at the start of the step); a visit takes d = n, t_1,
// t_2 in turn: P' = P - ((v + omega x r_p) . d) / k(d), clamped (P_n' >= 0, |P_t'| <= mu P_n with
// P_n as the visit left it), and applies J = (P' - P) d.
void ReferenceRigidBodies::resolve_velocities(std::size_t k, const std::vector<BodyContact>& list) {
  const Body& b = bodies_[k];
  ReferenceBodyState& s = states_[k];
  const glm::dmat3 inverse_w = inverse_world_inertia(b, s.orientation);
  struct Row {
    glm::dvec3 rp, dir[3];
    double inverse_k[3] = {0.0, 0.0, 0.0};
    double total[3] = {0.0, 0.0, 0.0};  // P_n, P_1, P_2
  };
  std::vector<Row> rows(list.size());
  for (std::size_t i = 0; i < list.size(); ++i) {
    Row& row = rows[i];
    row.rp = list[i].point - s.centre;
    row.dir[0] = list[i].normal;
    tangents(list[i].normal, row.dir[1], row.dir[2]);
    for (int j = 0; j < 3; ++j) {
      const glm::dvec3& d = row.dir[j];
      // k(d) = 1/M + d . ((I_w^-1 (r_p x d)) x r_p)
      const double kd = 1.0 / b.mass + glm::dot(d, glm::cross(inverse_w * glm::cross(row.rp, d), row.rp));
      row.inverse_k[j] = 1.0 / kd;
    }
  }
  for (int sweep = 0; sweep < 20; ++sweep) {
    for (Row& row : rows) {
      for (int j = 0; j < 3; ++j) {
        const glm::dvec3& d = row.dir[j];
        const glm::dvec3 u = s.velocity + glm::cross(s.angular_velocity, row.rp);
        double next = row.total[j] - glm::dot(u, d) * row.inverse_k[j];
        if (j == 0) {
          next = std::max(next, 0.0);
        } else {
          const double bound = b.friction * row.total[0];
          next = std::clamp(next, -bound, bound);
        }
        const glm::dvec3 impulse = (next - row.total[j]) * d;
        row.total[j] = next;
        s.velocity += impulse / b.mass;
        s.angular_velocity += inverse_w * glm::cross(row.rp, impulse);
      }
    }
  }
}

// Contacts 2: at most ten pushes, each moving the body by the deepest contact's d n (the first
// of equal depths); the contacts are found again at the new pose; stop when there are none.
// `list` holds the contacts at the pose after step 3 (the velocity sweeps move no pose).
void ReferenceRigidBodies::push_out(std::size_t k, std::vector<BodyContact> list) {
  ReferenceBodyState& s = states_[k];
  for (int push = 0; push < 10 && !list.empty(); ++push) {
    std::size_t deepest = 0;
    for (std::size_t i = 1; i < list.size(); ++i)
      if (list[i].depth > list[deepest].depth) deepest = i;
    s.centre += list[deepest].depth * list[deepest].normal;
    if (push + 1 < 10) list = contacts(k, s);
  }
}

// Step 5: the particles move rigidly with the body and carry its velocity at their place.
void ReferenceRigidBodies::place_particles(std::vector<glm::dvec3>& xb, std::vector<glm::dvec3>& ub) const {
  for (std::size_t k = 0; k < bodies_.size(); ++k) {
    const Body& b = bodies_[k];
    if (!b.dynamic) continue;
    const ReferenceBodyState& s = states_[k];
    const glm::dmat3 r = rotation_matrix(s.orientation);
    for (std::size_t i = 0; i < b.offsets.size(); ++i) {
      const glm::dvec3 x = r * b.offsets[i] + s.centre;
      xb.at(b.first + i) = x;
      ub.at(b.first + i) = s.velocity + glm::cross(s.angular_velocity, x - s.centre);
    }
  }
}

std::vector<glm::dvec3> ReferenceRigidBodies::posed_vertices(std::size_t k) const {
  const Body& b = bodies_.at(k);
  const ReferenceBodyState& s = states_.at(k);
  const glm::dmat3 r = rotation_matrix(s.orientation);
  std::vector<glm::dvec3> out;
  out.reserve(b.vertex_offsets.size());
  for (const glm::dvec3& offset : b.vertex_offsets) out.push_back(r * offset + s.centre);
  return out;
}

}  // namespace dfpbf::reference
