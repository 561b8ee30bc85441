#include "render/camera.h"

#include <algorithm>
#include <cmath>

namespace dfpbf::render {

namespace {

// The axes of a Vec3 by index, for the per-axis arithmetic below.
constexpr float Vec3::*kAxes[3] = {&Vec3::x, &Vec3::y, &Vec3::z};

}  // namespace

Camera default_camera(const RenderBox& box, float aspect) {
  Camera c;
  const Vec3 centre = 0.5f * (box.min + box.max);
  const float radius = std::max(std::sqrt(length_squared(0.5f * (box.max - box.min))), 1e-3f);
  const float half_fov_y = 0.5f * c.fov_y_deg * 3.14159265f / 180.0f;
  const float half_fov_x = std::atan(std::tan(half_fov_y) * std::max(aspect, 1e-3f));
  const float half_fov = std::min(half_fov_y, half_fov_x);
  const float distance = radius / std::sin(half_fov) * 1.02f;
  const Vec3 dir{-0.45f, -1.0f, 0.55f};  // from the box towards the eye
  const float len = std::sqrt(length_squared(dir));
  c.target = centre;
  for (float Vec3::*k : kAxes) c.eye.*k = centre.*k + dir.*k / len * distance;
  c.up = {0, 0, 1};
  c.near_plane = std::max(distance - 2.0f * radius, 0.02f * distance);
  c.far_plane = distance + 2.0f * radius;
  return c;
}

Camera camera_looking_at(const Vec3& eye, const Vec3& target, const Vec3& up, float fov_y_deg,
                         const RenderBox& box) {
  Camera c;
  c.eye = eye;
  c.target = target;
  c.up = up;
  c.fov_y_deg = fov_y_deg;
  float nearest2 = 0.0f, farthest2 = 0.0f;
  for (float Vec3::*k : kAxes) {
    const float below = box.min.*k - eye.*k, above = eye.*k - box.max.*k;
    const float outside = std::max({below, above, 0.0f});
    nearest2 += outside * outside;
    const float far_k = std::max(std::abs(eye.*k - box.min.*k), std::abs(eye.*k - box.max.*k));
    farthest2 += far_k * far_k;
  }
  c.far_plane = std::max(std::sqrt(farthest2) * 1.05f, 1e-2f);
  c.near_plane = std::max(0.9f * std::sqrt(nearest2), 1e-3f * c.far_plane);
  return c;
}

}  // namespace dfpbf::render
