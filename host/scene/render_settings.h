// How a scene's frames look: the scene file's optional "render" section (docs/scenes.md). Read
// and validated by the scene loader with the rest of the scene; used only by the program's frame
// output (host/app) and, for the water style's foam, engine/diffuse_params.h, never by the
// simulation or the reference.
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
  bool water_speed_tint = false;       // the water style coloured by speed (speed_min to speed_max), with the colour bar
  std::string water_splat = "compute";  // the water style's sphere passes: "compute" or "sprites"
  // The water style's spray, foam and bubbles (cuda/physics/diffuse_particles.cuh), which the
  // backend computes for the frames (engine/diffuse_params.h): at most this many (0: none), each
  // living between half of foam_lifetime and all of it.
  int foam_max_particles = 50000;
  double foam_lifetime = 2.0;  // s
};

}  // namespace dfpbf
