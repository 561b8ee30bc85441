// Collision response with the container box (Macklin & Mueller 2013, Algorithm 1 line 13): after
// each position correction the predicted position is kept at least one particle radius inside
// the container. The boundary particles do the physical work; this only stops a particle that
// moved farther than the wall layer's reach in one step (fixed dt = 0.005 s lets a 10 m/s splash
// move two radii a step) from tunnelling through the single layer.
#pragma once

#include "cuda/core/host_device.cuh"
#include "cuda/core/vec3.cuh"

namespace dfpbf {

struct ContainerClamp {
  bool enabled;
  Vec3 lo;  // container min + r
  Vec3 hi;  // container max - r
};

DFPBF_HD inline float clamp_scalar(float v, float lo, float hi) { return v < lo ? lo : (v > hi ? hi : v); }

DFPBF_HD inline Vec3 clamp_to_container(Vec3 p, const ContainerClamp& c) {
  if (!c.enabled) return p;
  return Vec3{clamp_scalar(p.x, c.lo.x, c.hi.x), clamp_scalar(p.y, c.lo.y, c.hi.y), clamp_scalar(p.z, c.lo.z, c.hi.z)};
}

}  // namespace dfpbf
