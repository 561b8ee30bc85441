// Draws particles (lit sphere impostors, coloured by speed), body particles (one colour) and the
// container's edges into an offscreen framebuffer (4x MSAA where the driver has it, resolved to
// one sample) and reads the pixels back. Needs the GL context current; no GL types in this
// header.
#pragma once

#include "render/camera.h"
#include "render/colour_map.h"
#include "render/water_renderer.h"

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

namespace dfpbf::render {

// How one frame's particles look.
struct ParticleStyle {
  float radius = 0.025f;           // fluid particles' sphere radius, m
  float speed_min = 0.0f;          // the colour map's range, m/s (colour_map.h)
  float speed_max = 1.0f;
  float body_radius = 0.025f;      // body particles' sphere radius, m
  Rgb body_colour = kBodyColour;
  bool water = false;                    // the water style (render/water_renderer.h) instead of lit spheres
  WaterView water_view = WaterView::shaded;
  RenderBox room;                        // the water style's floor and walls (the container)
  bool water_speed_tint = false;         // the water style coloured by speed (speed_min, speed_max)
  WaterSplatMode water_splat = WaterSplatMode::compute;  // how the water's sphere passes are made
};

class PointRenderer {
 public:
  // One particle in the vertex buffer: x, y, z, speed (the layout CUDA writes directly).
  static constexpr int kFloatsPerParticle = 4;

  PointRenderer(int width, int height);  // throws RenderError
  ~PointRenderer();
  PointRenderer(const PointRenderer&) = delete;
  PointRenderer& operator=(const PointRenderer&) = delete;

  int samples() const;  // MSAA samples of the drawing framebuffer

  // The fluid particles' vertex buffer. ensure_particle_capacity grows it to hold `count`
  // particles (it never shrinks) and returns true when it replaced the buffer's storage (a
  // CUDA registration of the old storage is then invalid: unregister before calling it).
  bool ensure_particle_capacity(std::size_t count);
  std::size_t particle_capacity() const;
  unsigned particle_buffer() const;  // its GL name
  // Positions in the buffer's layout into `packed`, with speed[i] as the fourth float of
  // particle i (0 when speed is null).
  static void pack(const std::vector<Vec3>& positions, const float* speed, std::vector<float>& packed);
  // Copies count * kFloatsPerParticle floats from the host into the buffer (growing it).
  void upload_particles(const float* xyzs, std::size_t count);
  // The body particles (boundary samples, rigid bodies as particles); empty: none drawn.
  void upload_bodies(const std::vector<Vec3>& positions);

  // The first particle_count particles of the buffer and the bodies; the container as lines
  // unless null. The GPU time of the draw is measured (GL timer query) and comes back with the
  // frame's read-back (collect_read_back) or from last_draw_gpu_ms(). draw_solids, when given,
  // is called after the clear, before the particles, with the multisampled framebuffer bound:
  // what it draws depth-tested and depth-writing (the rigid bodies' meshes, MeshRenderer) and
  // the sprites (which write their spheres' depth) hide each other by the depth test.
  void draw(const Camera& camera, std::size_t particle_count, const RenderBox* container, const ParticleStyle& style,
            const std::function<void()>& draw_solids = {});
  // The water style's passes, made by the first draw in that style; null before.
  const WaterRenderer* water() const;
  // The water style's spray, foam and bubbles (WaterRenderer::set_diffuse), for the next draws.
  void set_diffuse(const std::vector<float>& xyz_kind_life);
  // The water renderer, made now if no draw in the water style has made it yet.
  WaterRenderer& water_renderer();

  // Draws the overlay triangles (overlay_triangles(): x, y, r, g, b a vertex, pixels from the
  // top-left) over the last draw(), without depth test; counted in the draw's GPU time.
  void draw_overlay(const std::vector<float>& triangles);
  // Ends the GPU timing of the frame drawn (call after draw() and draw_overlay()).
  void end_frame();
  // The last frame's GPU draw time in ms (waits for the GPU); NaN when it was not timed.
  double last_draw_gpu_ms();
  // RGBA8, bottom row first (GL's order), width * height * 4 bytes.
  void read_pixels(std::vector<uint8_t>& rgba);

  // Asynchronous read-back through pixel-buffer objects, kReadBackSlots in rotation: start
  // queues a glReadPixels of the last drawn frame into a free slot (false, doing nothing, when
  // every slot holds a frame not yet collected); collect maps the oldest started slot and
  // copies it (bottom row first) into rgba (false when none is pending), with that frame's GPU
  // draw time in gpu_draw_ms when asked (NaN when it was not timed).
  static constexpr int kReadBackSlots = 2;
  bool start_read_back();
  bool collect_read_back(std::vector<uint8_t>& rgba, double* gpu_draw_ms = nullptr);
  int pending_read_backs() const;

 private:
  void resolve();  // the multisampled framebuffer into the one-sample one
  void draw_container(const RenderBox& container);  // its 12 edges as lines
  void draw_water(const Camera& camera, std::size_t particle_count, const ParticleStyle& style,
                  const std::function<void()>& draw_solids);
  void draw_points(unsigned vao, std::size_t count, float radius, const Rgb* fixed_colour, const ParticleStyle& style);
  struct Gl;
  std::unique_ptr<Gl> gl_;
  int width_, height_;
};

}  // namespace dfpbf::render
