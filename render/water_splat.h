// The water style's sphere passes (thickness and nearest depth, render/water_renderer.h) done
// by a compute shader instead of two passes of point sprites (render.water_splat = "compute",
// the default; docs/rendering.md). The result is the same images: shaders/water_splat.comp
// walks each particle's sprite and keeps the nearest hit by an atomic minimum and the summed
// chords in fixed point, and shaders/water_resolve.frag turns them into the sprite passes'
// targets. Why: a data-centre GPU such as the H100 runs vertex and fragment work on a small
// share of its chip, so a million sprites drawn twice cost more than the whole of the rest of
// the frame; a compute pass runs on all of it.
// Needs the GL context current; no GL types here.
#pragma once

#include <cstddef>
#include <memory>

namespace dfpbf::render {

struct SplatInputs {
  unsigned particle_buffer = 0;  // x, y, z, speed a particle (points.vert's layout)
  std::size_t count = 0;
  float sphere_radius = 0.0f;
  float fill_inverse = 1.0f;     // the thickness pass's u_fill_inverse
  bool speed = false;            // also the nearest particle's speed (render.water_speed_tint)
  const float* view = nullptr;   // column-major 4x4 matrices
  const float* proj = nullptr;
};

class WaterSplat {
 public:
  // The targets the sprite passes would fill: raw depth (RG32F: view depth, speed), thickness
  // (R32F, m) and the background's depth buffer (which it also tests against). Throws RenderError.
  WaterSplat(int width, int height, unsigned raw_depth, unsigned thickness, unsigned scene_depth);
  ~WaterSplat();
  WaterSplat(const WaterSplat&) = delete;
  WaterSplat& operator=(const WaterSplat&) = delete;

  // The splat, then the resolve into the targets; raw depth and thickness must be cleared first
  // (no water, 0), the background's depth buffer holds the background. Leaves no framebuffer bound.
  void splat(const SplatInputs& in);
  void resolve(const SplatInputs& in, float no_water);

 private:
  struct Gl;
  std::unique_ptr<Gl> gl_;
  int width_, height_;
};

}  // namespace dfpbf::render
