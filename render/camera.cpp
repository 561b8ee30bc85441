#include "render/camera.h"

#include <algorithm>
#include <cmath>

namespace dfpbf::render {

Camera default_camera(const RenderBox& box, float aspect) {
  Camera c;
  float centre[3], radius2 = 0.0f;
  for (int k = 0; k < 3; ++k) {
    centre[k] = 0.5f * (box.min[k] + box.max[k]);
    const float half = 0.5f * (box.max[k] - box.min[k]);
    radius2 += half * half;
  }
  const float radius = std::max(std::sqrt(radius2), 1e-3f);
  const float half_fov_y = 0.5f * c.fov_y_deg * 3.14159265f / 180.0f;
  const float half_fov_x = std::atan(std::tan(half_fov_y) * std::max(aspect, 1e-3f));
  const float half_fov = std::min(half_fov_y, half_fov_x);
  const float distance = radius / std::sin(half_fov) * 1.02f;
  const float dir[3] = {-0.45f, -1.0f, 0.55f};  // from the box towards the eye
  const float len = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
  for (int k = 0; k < 3; ++k) {
    c.target[k] = centre[k];
    c.eye[k] = centre[k] + dir[k] / len * distance;
  }
  c.up = {0, 0, 1};
  c.near_plane = std::max(distance - 2.0f * radius, 0.02f * distance);
  c.far_plane = distance + 2.0f * radius;
  return c;
}

}  // namespace dfpbf::render
