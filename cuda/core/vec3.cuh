// A small float 3-vector usable in host and device code alike (GLM stays out of the kernels
// so that the per-particle code compiles the same way under g++ and nvcc).
#pragma once

#include "cuda/core/host_device.cuh"

#include <cmath>

namespace dfpbf {

struct Vec3 {
  float x, y, z;
};

DFPBF_HD inline Vec3 make_vec3(float x, float y, float z) { return Vec3{x, y, z}; }
DFPBF_HD inline Vec3 operator+(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
DFPBF_HD inline Vec3 operator-(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
DFPBF_HD inline Vec3 operator-(Vec3 a) { return {-a.x, -a.y, -a.z}; }
DFPBF_HD inline Vec3 operator*(float s, Vec3 a) { return {s * a.x, s * a.y, s * a.z}; }
DFPBF_HD inline Vec3 operator*(Vec3 a, float s) { return {s * a.x, s * a.y, s * a.z}; }
DFPBF_HD inline Vec3& operator+=(Vec3& a, Vec3 b) { a.x += b.x; a.y += b.y; a.z += b.z; return a; }
DFPBF_HD inline Vec3& operator-=(Vec3& a, Vec3 b) { a.x -= b.x; a.y -= b.y; a.z -= b.z; return a; }
DFPBF_HD inline float dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
DFPBF_HD inline Vec3 cross(Vec3 a, Vec3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
DFPBF_HD inline float length_squared(Vec3 a) { return dot(a, a); }
DFPBF_HD inline float length(Vec3 a) { return sqrtf(dot(a, a)); }
DFPBF_HD inline bool is_finite(float v) {
#if defined(__CUDA_ARCH__)
  return isfinite(v);
#else
  return std::isfinite(v);
#endif
}
DFPBF_HD inline bool is_finite(Vec3 a) { return is_finite(a.x) && is_finite(a.y) && is_finite(a.z); }

}  // namespace dfpbf
