// How a scene's frames look: the scene file's optional "render" section (docs/scenes.md). Read
// and validated by the scene loader with the rest of the scene; used only by the program's frame
// output (host/app), never by the engine or the reference.
#pragma once

#include <glm/vec3.hpp>

#include <optional>
#include <string>

namespace dfpbf {

// glm::lookAt(position, look_at, up) and a vertical field of view of fov_deg degrees.
struct RenderCamera {
  glm::dvec3 position{0.0};
  glm::dvec3 look_at{0.0};
  glm::dvec3 up{0.0, 0.0, 1.0};
  double fov_deg = 40.0;
};

struct RenderSettings {
  std::optional<RenderCamera> camera;  // absent: the default camera, which frames the container
  double fps = 30.0;                   // frames per simulated second (dfpbf run --fps wins)
  double speed_min = 0.0;              // the colour map's bottom (blue), m/s
  std::optional<double> speed_max;     // its top (red), m/s; absent ("auto"): sqrt(2 |g| H), H the container's height
  bool show_boundary = false;          // draw the container's boundary particles, in one colour
  std::string style = "particles";     // "particles" (lit spheres by speed) or "water" (dfpbf run --style wins)
};

}  // namespace dfpbf
