#include "engine/rigid_contacts.h"

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace dfpbf {

ContactObstacles::ContactObstacles(const glm::dvec3& container_min, const glm::dvec3& container_max, double inset,
                                   std::vector<glm::dvec3> static_particles)
    : min_(container_min), max_(container_max), inset_(inset), static_(std::move(static_particles)),
      near_(static_, 0, 2.0 * inset) {}

std::vector<Contact> ContactObstacles::find(const std::vector<glm::dvec3>& vertices,
                                            const std::vector<glm::dvec3>& particles) const {
  std::vector<Contact> out;
  // The walls are planes: the mesh's extreme points are vertices, so vertices inside the box keep
  // the whole mesh inside.
  for (const glm::dvec3& p : vertices) {
    for (int a = 0; a < 3; ++a) {
      const double low = min_[a] - p[a], high = p[a] - max_[a];
      glm::dvec3 n(0.0);
      if (low > 0.0) n[a] = 1.0, out.push_back(Contact{p, n, low});
      n = glm::dvec3(0.0);
      if (high > 0.0) n[a] = -1.0, out.push_back(Contact{p, n, high});
    }
  }
  if (static_.empty()) return out;
  const double reach = 2.0 * inset_;
  for (const glm::dvec3& p : particles) {
    // The nearest static particle within reach (the first of equal distances in their order).
    double best = std::numeric_limits<double>::infinity();
    std::size_t nearest = 0;
    near_.any_near(p, [&](std::size_t s) {
      const double d = glm::length(p - static_[s]);
      if (d < best || (d == best && s < nearest)) best = d, nearest = s;
      return false;
    });
    if (best < reach && best > 0.0) out.push_back(Contact{p, (p - static_[nearest]) / best, reach - best});
  }
  return out;
}

namespace {
// Two tangents completing the normal to a right-handed frame, from the axis least along it.
void tangents(const glm::dvec3& n, glm::dvec3& t1, glm::dvec3& t2) {
  const glm::dvec3 a = std::abs(n.x) <= std::abs(n.y) && std::abs(n.x) <= std::abs(n.z) ? glm::dvec3(1, 0, 0)
                       : std::abs(n.y) <= std::abs(n.z)                                 ? glm::dvec3(0, 1, 0)
                                                                                        : glm::dvec3(0, 0, 1);
  t1 = glm::normalize(glm::cross(n, a));
  t2 = glm::cross(n, t1);
}
}  // namespace

// Projected Gauss-Seidel with accumulated impulses (docs/physics.md, contacts, step 1): each
// contact's total normal impulse stays >= 0 and its friction within mu times it, so that a later
// sweep can take back what an earlier one gave too much, and a face resting on the floor ends at
// rest rather than rocking.
void resolve_contact_velocities(ContactBody& b, const std::vector<Contact>& contacts) {
  const auto inverse_mass = [&b](const glm::dvec3& r, const glm::dvec3& d) {
    return 1.0 / b.mass + glm::dot(d, glm::cross(b.inverse_inertia * glm::cross(r, d), r));
  };
  const auto apply = [&b](const glm::dvec3& r, const glm::dvec3& impulse) {
    b.velocity += impulse / b.mass;
    b.angular_velocity += b.inverse_inertia * glm::cross(r, impulse);
  };
  struct Total {
    double n = 0.0, t1 = 0.0, t2 = 0.0;
  };
  std::vector<Total> total(contacts.size());
  for (int sweep = 0; sweep < kContactSweeps; ++sweep) {
    for (std::size_t k = 0; k < contacts.size(); ++k) {
      const Contact& c = contacts[k];
      const glm::dvec3 r = c.point - b.centre;
      const auto speed_along = [&](const glm::dvec3& d) {
        return glm::dot(b.velocity + glm::cross(b.angular_velocity, r), d);
      };
      const double n_new = std::max(total[k].n - speed_along(c.normal) / inverse_mass(r, c.normal), 0.0);
      apply(r, (n_new - total[k].n) * c.normal);
      total[k].n = n_new;
      glm::dvec3 t[2];
      tangents(c.normal, t[0], t[1]);
      double* acc[2] = {&total[k].t1, &total[k].t2};
      const double limit = b.friction * total[k].n;
      for (int e = 0; e < 2; ++e) {
        const double t_new = std::clamp(*acc[e] - speed_along(t[e]) / inverse_mass(r, t[e]), -limit, limit);
        apply(r, (t_new - *acc[e]) * t[e]);
        *acc[e] = t_new;
      }
    }
  }
}

}  // namespace dfpbf
