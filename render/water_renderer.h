// The water style (render.style = "water"): screen-space fluid rendering on the particle
// sprites, after van der Laan et al. 2009 and Truong & Yuksel 2018 (docs/rendering.md).
//   1. background: the sky, the container's far walls and floor as tiles; the caller adds the
//      rigid bodies' meshes and the body particles into the same framebuffer;
//   2. thickness: every particle's chord, summed (additive), depth-tested against the scene;
//   3. depth: the nearest particle sphere's view-space depth;
//      (2 and 3 by one compute pass and a resolve, render/water_splat.h, unless told sprites)
//   4. smoothing: a separable bilateral filter over that depth, silhouettes kept;
//   5. shading into the caller's framebuffer: normals from the smoothed depth, Fresnel
//      reflection of the sky, refraction of the background, Beer-Lambert absorption, sun.
// Needs the GL context current; no GL types here.
#pragma once

#include "render/camera.h"
#include "render/colour_map.h"
#include "render/water_look.h"

#include <cstddef>
#include <memory>
#include <vector>

namespace dfpbf::render {

class GpuPassTimer;
class WaterSplat;

// How passes 2 and 3 are made (render.water_splat): a compute shader over the particles
// (render/water_splat.h), or two passes of point sprites through the raster pipeline.
enum class WaterSplatMode : int { compute = 0, sprites = 1 };


// What the shading pass writes: the frame, or one of its terms (for the tests and for looking
// at a frame that is wrong).
enum class WaterView : int { shaded = 0, fresnel = 1, normal = 2, thickness = 3, depth = 4 };

// render.water_speed_tint: the water coloured by the nearest particle's speed through the
// particle style's colour map (colour_map.h) over [speed_min, speed_max], instead of the sea.
struct SpeedTint {
  bool on = false;
  float speed_min = 0.0f, speed_max = 1.0f;
};

class WaterRenderer {
 public:
  WaterRenderer(int width, int height, WaterLook look = {});  // throws RenderError
  ~WaterRenderer();
  WaterRenderer(const WaterRenderer&) = delete;
  WaterRenderer& operator=(const WaterRenderer&) = delete;

  const WaterLook& look() const { return look_; }
  void set_splat_mode(WaterSplatMode mode) { splat_mode_ = mode; }
  WaterSplatMode splat_mode() const { return splat_mode_; }
  // How the last draw_water made its sphere passes (for the tests).
  WaterSplatMode last_splat() const { return last_splat_; }

  // Binds the background framebuffer, clears it and draws the sky and, unless null, the
  // container's inner walls and floor. It stays bound: draw what else lies behind the water.
  void draw_background(const Camera& camera, const RenderBox* container);
  // Binds the background framebuffer again (after a caller's pass that bound another).
  void bind_background() const;
  // Passes 2-5: the first `count` particles of `point_vao` (points.vert's layout; its buffer
  // `point_buffer`, which the compute splat reads), spheres of
  // particle_radius * look().sphere_scale; the result goes into framebuffer `target_fbo`
  // (colour, and depth through gl_FragDepth), which must be width x height.
  void draw_water(const Camera& camera, unsigned point_vao, unsigned point_buffer, std::size_t count, float particle_radius,
                  unsigned target_fbo, WaterView view = WaterView::shaded, SpeedTint tint = {});

  // Spray, foam and bubbles drawn by the following draw_water calls, over the shaded water: 4
  // floats a particle, x, y, z and kind + life (cuda/physics/diffuse_particles.cuh's kind as
  // the integer part, the share of its lifetime left as the fraction); empty: none.
  void set_diffuse(const std::vector<float>& xyz_kind_life);
  // The same buffer for CUDA-GL sharing: grows it to hold `count` particles (never shrinks) and
  // returns true when it replaced its storage (a registration with CUDA must then be made
  // again); its GL name; how many of its particles the following draws use.
  bool ensure_diffuse_capacity(std::size_t count);
  unsigned diffuse_buffer() const;
  void set_diffuse_count(std::size_t count);

  // The view-space depth (m) of the last draw_water, before or after smoothing, bottom row
  // first; pixels without water hold no_water() or more.
  void read_depth(bool smoothed, std::vector<float>& depth) const;
  // The thickness (m of water) of the last draw_water, bottom row first.
  void read_thickness(std::vector<float>& thickness) const;
  static float no_water();

 private:
  // draw_water's passes, with the camera's matrices of the frame (kept in Gl).
  void draw_spheres(unsigned point_vao, std::size_t count, float particle_radius);
  void splat_spheres(unsigned point_buffer, std::size_t count, float particle_radius);
  void smooth_depth(float particle_radius);
  void shade(unsigned target_fbo, WaterView view_kind);
  void draw_diffuse(unsigned target_fbo, float particle_radius);
  struct Gl;
  std::unique_ptr<Gl> gl_;
  // Where DFPBF_WATER_PASS_TIMES is set (not empty, not 0): each pass's GPU time, printed to stderr as
  // medians when the renderer goes (gpu_pass_timer.h).
  std::unique_ptr<GpuPassTimer> timer_;
  std::unique_ptr<WaterSplat> splat_;  // made by the first compute splat
  int width_, height_;
  WaterLook look_;
  WaterSplatMode splat_mode_ = WaterSplatMode::compute;
  WaterSplatMode last_splat_ = WaterSplatMode::compute;
  bool timed_ = false;  // DFPBF_WATER_PASS_TIMES asked for the timer
};

}  // namespace dfpbf::render
