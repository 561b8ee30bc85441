// What the program sees of the renderer: a headless GL context, a frame size, particles in,
// PNG out. No GL types here. The context is current on the constructing thread: create, render
// and write from that thread.
#pragma once

#include "render/camera.h"
#include "render/colour_map.h"
#include "render/render_error.h"

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace dfpbf::render {

class FrameRenderer {
 public:
  // Starts EGL and OpenGL 4.5 core; throws RenderError saying what is missing.
  FrameRenderer(int width, int height);
  ~FrameRenderer();
  FrameRenderer(const FrameRenderer&) = delete;
  FrameRenderer& operator=(const FrameRenderer&) = delete;

  std::string renderer_name() const;  // GL_RENDERER
  std::string description() const;   // GL_RENDERER, GL_VERSION, EGL platform, MSAA samples
  int width() const { return width_; }
  int height() const { return height_; }

  // A fixed camera; without one each frame uses default_camera(container, width / height).
  void set_camera(const Camera& camera) { camera_ = camera; }
  Camera camera_for(const RenderBox& container) const;
  // Whether render() draws the container's edges (default true).
  void set_draw_container(bool on) { draw_container_ = on; }

  // Whether frames carry the overlay (render/overlay.h: the colour bar in m/s along the right
  // edge, the simulated time top left; default true), and the time it shows.
  void set_overlay(bool on) { overlay_ = on; }
  void set_time(double seconds) { time_s_ = seconds; }

  // Draws one frame and reads it back; speed[i] is |v| of particle i, coloured through
  // speed_colour(speed, speed_max).
  void render(const std::vector<Float3>& positions, const std::vector<float>& speed, const RenderBox& container,
              float particle_radius, float speed_max);

  // The same in steps, for a caller that keeps drawing while frames travel back: draw() only
  // draws; start_read_back() queues the read-back of the last draw into one of two pixel-buffer
  // objects (false when both hold frames not yet collected: collect first);
  // collect_read_back() copies the oldest started frame out (RGBA8, bottom row first; false
  // when none is pending). pixels() is not touched by these.
  void draw(const std::vector<Float3>& positions, const std::vector<float>& speed, const RenderBox& container,
            float particle_radius, float speed_max);
  static constexpr int kReadBackSlots = 2;
  bool start_read_back();
  bool collect_read_back(std::vector<uint8_t>& rgba_bottom_up);
  int pending_read_backs() const;
  // The last frame: RGBA8, top row first, width * height * 4 bytes.
  const std::vector<uint8_t>& pixels() const { return top_down_; }
  // The last frame as PNG (through PATH.partial and a rename).
  void write_png(const std::string& path) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int width_, height_;
  std::optional<Camera> camera_;
  bool draw_container_ = true;
  bool overlay_ = true;
  double time_s_ = 0.0;
  std::vector<uint8_t> bottom_up_, top_down_;
};

}  // namespace dfpbf::render
