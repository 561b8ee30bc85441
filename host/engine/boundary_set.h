// Prepares the boundary particles for both backends, once (backend.h, BoundarySet): sorts them
// into the solver grid's cell order and weighs them (Akinci et al. 2012 volumes, scaled by
// gamma). A moving body's update hook prepares the set again from its new positions.
#pragma once

#include "engine/backend.h"

#include <vector>

namespace dfpbf {

struct BoundaryInput {
  std::vector<Vec3> x;
  std::vector<Vec3> v;          // empty: at rest
  std::vector<uint32_t> body;   // empty: all the container's (body 0)
  std::shared_ptr<const BodySurfaces> surfaces;  // null: no body clamp (BoundarySet::surfaces)
};

// Throws std::runtime_error when a particle lies outside the grid (a broken scene: the sampler
// puts boundary particles on the container).
BoundarySet prepare_boundary(const EngineConfig& config, const BoundaryInput& input);

// The set `rest` (as prepare_boundary gave it) with each particle moved by its body's pose
// (rigid_pose.cuh), sorted into the grid again, volumes and body ids carried along; the CPU
// backend's set_body_poses. Throws std::runtime_error when a particle lies outside the grid.
BoundarySet posed_boundary(const EngineConfig& config, const BoundarySet& rest, const std::vector<BodyPose>& poses);

}  // namespace dfpbf
