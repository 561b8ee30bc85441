// A camera's view and projection matrices (camera.h says which), for the parts of the renderer
// that draw in 3D, so that the sprites and the meshes are projected by the very same matrices
// and their depths compare. glm types: include from render/*.cpp only.
#pragma once

#include "render/camera.h"

#include <glm/gtc/matrix_transform.hpp>
#include <glm/mat4x4.hpp>

namespace dfpbf::render {

inline glm::vec3 to_glm(const Vec3& p) { return glm::vec3(p.x, p.y, p.z); }

inline glm::mat4 view_matrix(const Camera& camera) {
  return glm::lookAt(to_glm(camera.eye), to_glm(camera.target), to_glm(camera.up));
}

inline glm::mat4 projection_matrix(const Camera& camera, int width, int height) {
  return glm::perspective(glm::radians(camera.fov_y_deg), static_cast<float>(width) / static_cast<float>(height),
                          camera.near_plane, camera.far_plane);
}

}  // namespace dfpbf::render
