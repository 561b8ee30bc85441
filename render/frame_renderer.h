// What the program sees of the renderer: a headless GL context, a frame size, particles (and
// the rigid bodies' meshes) in, PNG out. No GL or CUDA types here. The context is current on
// the constructing thread: create, render and write from that thread.
//
// Particles reach the GL vertex buffer one of two ways: uploaded from the host
// (upload_particles, or the draw/render forms that take vectors), or written there by CUDA
// without passing through the host (write_particles_from_cuda; builds with CUDA, on an NVIDIA
// GL context on the same GPU). Either way draw_buffered() draws what the buffer holds.
#pragma once

#include "render/camera.h"
#include "render/colour_map.h"
#include "render/render_error.h"
#include "render/render_mesh.h"
#include "render/water_renderer.h"

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace dfpbf::render {

// How the fluid looks: lit spheres coloured by speed (for checking a simulation), or a water
// surface (render/water_renderer.h: for showing one). render.style, dfpbf run --style.
enum class RenderStyle { particles, water };

class FrameRenderer {
 public:
  // Starts EGL and OpenGL 4.5 core; throws RenderError saying what is missing. cuda_device >= 0
  // asks for the EGL device that is that CUDA device (EGL_NV_device_cuda), so that CUDA can
  // share the vertex buffer; device_note() says whether it got it.
  FrameRenderer(int width, int height, int cuda_device = -1);
  ~FrameRenderer();
  FrameRenderer(const FrameRenderer&) = delete;
  FrameRenderer& operator=(const FrameRenderer&) = delete;

  std::string renderer_name() const;  // GL_RENDERER
  std::string description() const;   // GL_RENDERER, GL_VERSION, EGL platform, MSAA samples
  std::string device_note() const;    // which EGL device, and how it was chosen
  bool on_cuda_device() const;        // the EGL device is the CUDA device asked for
  int width() const { return width_; }
  int height() const { return height_; }

  // A fixed camera; without one each frame uses default_camera(container, width / height).
  void set_camera(const Camera& camera) { camera_ = camera; }
  Camera camera_for(const RenderBox& container) const;
  // Whether render() draws the container's edges (default true).
  void set_draw_container(bool on) { draw_container_ = on; }
  // The bottom of the colour map (default 0 m/s); the top is the speed_max of each draw.
  void set_speed_min(float speed_min) { speed_min_ = speed_min; }
  float speed_min() const { return speed_min_; }

  // Body particles (the container's boundary samples, rigid bodies as their particles): drawn
  // with every frame in one colour (kBodyColour unless given), radius in m; empty: none.
  void set_body_particles(const std::vector<Vec3>& positions, float radius, Rgb colour = kBodyColour);

  // Rigid bodies as shaded triangle meshes (render/render_mesh.h), drawn with every frame,
  // depth-tested against the particles (each hides the other where it is nearer). set_meshes
  // uploads them once and replaces any before (empty: none); their model matrices start as the
  // identity. Throws RenderError, the meshes before kept, when a mesh's indices are bad.
  void set_meshes(std::vector<RenderMesh> meshes);
  // One model matrix a mesh, in set_meshes' order, used by every following draw until changed;
  // throws RenderError when the count is not the meshes'.
  void set_mesh_transforms(const std::vector<ModelMatrix>& models);

  // The style of the following draws (default particles). In the water style the overlay shows
  // the time without the colour bar; water_view picks a term of the shading instead (tests).
  void set_style(RenderStyle style) { style_ = style; }
  RenderStyle style() const { return style_; }
  void set_water_view(WaterView view) { water_view_ = view; }
  // The water style coloured by speed through the colour map, with the colour bar (default off).
  void set_water_speed_tint(bool on) { water_speed_tint_ = on; }
  // How the water style's sphere passes are made (render.water_splat; default compute).
  void set_water_splat(WaterSplatMode mode) { water_splat_ = mode; }
  // The water style's spray, foam and bubbles for the following draws: x, y, z and kind + life
  // a particle (render/water_renderer.h, set_diffuse); empty: none.
  void set_diffuse_particles(const std::vector<float>& xyz_kind_life);
  // The water style's layers of the last draw, bottom row first (null: not wanted): the
  // view-space depth before and after smoothing (no water: WaterRenderer::no_water() or more)
  // and the thickness, m. False, nothing read, when no frame was drawn in the water style.
  bool read_water_layers(std::vector<float>* raw_depth, std::vector<float>* smoothed_depth,
                         std::vector<float>* thickness);
  // How the last water-style draw made its sphere passes (empty before one): "compute" or "sprites".
  std::string water_splat_used() const;

  // Whether frames carry the overlay (render/overlay.h: the colour bar in m/s along the right
  // edge, the simulated time top left; default true), and the time it shows.
  void set_overlay(bool on) { overlay_ = on; }
  void set_time(double seconds) { time_s_ = seconds; }

  // Draws one frame and reads it back; speed[i] is |v| of particle i, coloured through
  // speed_colour(speed, speed_min, speed_max).
  void render(const std::vector<Vec3>& positions, const std::vector<float>& speed, const RenderBox& container,
              float particle_radius, float speed_max);
  // The same for the particles already in the vertex buffer (the first `count`).
  void render_buffered(std::size_t count, const RenderBox& container, float particle_radius, float speed_max);

  // The vertex buffer: x, y, z, speed (4 floats) a particle.
  void upload_particles(const std::vector<Vec3>& positions, const std::vector<float>& speed);
  // Maps the buffer (grown to `count` particles) for CUDA and calls write(device pointer to
  // count float4s), which returns whether it wrote them; unmaps. Returns false, the buffer
  // untouched, where CUDA cannot share it: a build without CUDA, a GL context on another GPU or
  // on Mesa, or a write() that declined. cuda_sharing_note() says which.
  bool write_particles_from_cuda(std::size_t count, const std::function<bool(void* device_float4)>& write);
  // The same for the water style's spray, foam and bubbles (set_diffuse_particles' layout):
  // maps the diffuse buffer (grown to `capacity` particles) and calls write(device pointer),
  // which returns how many it wrote or -1 where it declined; the following draws use that many.
  // False, the buffer untouched, where CUDA cannot share it or write() declined.
  bool write_diffuse_from_cuda(std::size_t capacity, const std::function<long(void* device_float4)>& write);
  std::string cuda_sharing_note() const;

  // draw() only draws; start_read_back() queues the read-back of the last draw into one of two
  // pixel-buffer objects (false when both hold frames not yet collected: collect first);
  // collect_read_back() copies the oldest started frame out (RGBA8, bottom row first; false
  // when none is pending), with that frame's GPU draw time in ms when asked (NaN: not timed).
  // pixels() is not touched by these.
  void draw(const std::vector<Vec3>& positions, const std::vector<float>& speed, const RenderBox& container,
            float particle_radius, float speed_max);
  void draw_buffered(std::size_t count, const RenderBox& container, float particle_radius, float speed_max);
  static constexpr int kReadBackSlots = 2;
  bool start_read_back();
  bool collect_read_back(std::vector<uint8_t>& rgba_bottom_up, double* gpu_draw_ms = nullptr);
  int pending_read_backs() const;
  // The GPU time of the last render()/render_buffered() draw in ms (NaN when not timed).
  double last_draw_gpu_ms() const { return last_draw_gpu_ms_; }
  // The last frame: RGBA8, top row first, width * height * 4 bytes.
  const std::vector<uint8_t>& pixels() const { return top_down_; }
  // The last frame as PNG (through PATH.partial and a rename).
  void write_png(const std::string& path) const;

 private:
  void read_back_now();
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int width_, height_;
  std::optional<Camera> camera_;
  bool draw_container_ = true;
  bool overlay_ = true;
  RenderStyle style_ = RenderStyle::particles;
  WaterView water_view_ = WaterView::shaded;
  bool water_speed_tint_ = false;
  WaterSplatMode water_splat_ = WaterSplatMode::compute;
  double time_s_ = 0.0;
  float speed_min_ = 0.0f;
  float body_radius_ = 0.025f;
  Rgb body_colour_ = kBodyColour;
  double last_draw_gpu_ms_ = 0.0;
  std::vector<float> packed_;
  std::vector<uint8_t> bottom_up_, top_down_;
};

}  // namespace dfpbf::render
