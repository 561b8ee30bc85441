// Draws particles (lit sphere impostors, coloured by speed) and the container's edges into an
// offscreen framebuffer (4x MSAA where the driver has it, resolved to one sample) and reads the
// pixels back. Needs the GL context current; no GL types in this header.
#pragma once

#include "render/camera.h"

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

namespace dfpbf::render {

class PointRenderer {
 public:
  PointRenderer(int width, int height);  // throws RenderError
  ~PointRenderer();
  PointRenderer(const PointRenderer&) = delete;
  PointRenderer& operator=(const PointRenderer&) = delete;

  int samples() const;  // MSAA samples of the drawing framebuffer

  // positions and speed of the same length; container drawn as lines unless null.
  void draw(const Camera& camera, const std::vector<Float3>& positions, const std::vector<float>& speed,
            const RenderBox* container, float particle_radius, float speed_max);
  // RGBA8, bottom row first (GL's order), width * height * 4 bytes.
  void read_pixels(std::vector<uint8_t>& rgba);

 private:
  struct Gl;
  std::unique_ptr<Gl> gl_;
  int width_, height_;
};

}  // namespace dfpbf::render
