// The camera of a frame (z is up in every scene), and the default one that frames a box.
#pragma once

#include "cuda/core/vec3.cuh"

namespace dfpbf::render {

// Points are the engine's float point, dfpbf::Vec3 (cuda/core/vec3.cuh).
struct RenderBox {
  Vec3 min{0, 0, 0};
  Vec3 max{0, 0, 0};
};

// The frame's view: glm::lookAt(eye, target, up) and glm::perspective(radians(fov_y_deg),
// width / height, near_plane, far_plane).
struct Camera {
  Vec3 eye{0, -3, 1};
  Vec3 target{0, 0, 0};
  Vec3 up{0, 0, 1};
  float fov_y_deg = 40.0f;
  float near_plane = 0.05f;
  float far_plane = 100.0f;
};

// Looks at the box's centre from the front, a little from the left and above, from a distance
// at which the box's bounding sphere fits the narrower field of view.
Camera default_camera(const RenderBox& box, float aspect);

// A camera at eye looking at target (a scene's render.camera), with near and far planes that
// hold the whole box: far just past its farthest corner, near just before its nearest point
// (a thousandth of far when the eye is inside it).
Camera camera_looking_at(const Vec3& eye, const Vec3& target, const Vec3& up, float fov_y_deg,
                         const RenderBox& box);

}  // namespace dfpbf::render
