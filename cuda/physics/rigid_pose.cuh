// Where a rigid body's boundary particles are for a step (docs/physics.md "Rigid bodies", step 5):
// x_b = R x0_b + translation and v_b = velocity + angular_velocity x (x_b - centre), with x0_b the
// particle's position in the boundary set as it was given (t = 0). The pose holds R by rows.
// Body 0 (the container) and static bodies keep the identity and zero velocities, which give
// x_b = x0_b exactly in float (1 x + 0 y + 0 z is x).
#pragma once

#include "cuda/core/host_device.cuh"
#include "cuda/core/vec3.cuh"

namespace dfpbf {

struct BodyPose {
  Vec3 row[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  Vec3 translation{0, 0, 0};
  Vec3 velocity{0, 0, 0};
  Vec3 angular_velocity{0, 0, 0};
  Vec3 centre{0, 0, 0};
};

DFPBF_HD inline Vec3 posed_position(const BodyPose& p, Vec3 x0) {
  return Vec3{dot(p.row[0], x0), dot(p.row[1], x0), dot(p.row[2], x0)} + p.translation;
}

// A vector fixed in the body (a surface normal of its mesh) turned with it.
DFPBF_HD inline Vec3 posed_direction(const BodyPose& p, Vec3 n0) {
  return Vec3{dot(p.row[0], n0), dot(p.row[1], n0), dot(p.row[2], n0)};
}

DFPBF_HD inline Vec3 posed_velocity(const BodyPose& p, Vec3 x) {
  return p.velocity + cross(p.angular_velocity, x - p.centre);
}

}  // namespace dfpbf
