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
  // Draws the overlay triangles (overlay_triangles(): x, y, r, g, b a vertex, pixels from the
  // top-left) over the last draw(), without depth test.
  void draw_overlay(const std::vector<float>& triangles);
  // RGBA8, bottom row first (GL's order), width * height * 4 bytes.
  void read_pixels(std::vector<uint8_t>& rgba);

  // Asynchronous read-back through pixel-buffer objects, kReadBackSlots in rotation: start
  // queues a glReadPixels of the last drawn frame into a free slot (false, doing nothing, when
  // every slot holds a frame not yet collected); collect maps the oldest started slot and
  // copies it (bottom row first) into rgba (false when none is pending).
  static constexpr int kReadBackSlots = 2;
  bool start_read_back();
  bool collect_read_back(std::vector<uint8_t>& rgba);
  int pending_read_backs() const;

 private:
  void resolve();  // the multisampled framebuffer into the one-sample one
  struct Gl;
  std::unique_ptr<Gl> gl_;
  int width_, height_;
};

}  // namespace dfpbf::render
