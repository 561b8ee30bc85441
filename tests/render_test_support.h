// For the renderer tests: a renderer or a skip that says why there is none, and pixel access.
#pragma once

#include "render/colour_map.h"
#include "render/frame_renderer.h"

#include <array>
#include <cmath>
#include <cstddef>
#include <memory>
#include <string>

namespace dfpbf::test {

// The renderer, or nullptr with the reason (no EGL on this machine).
inline std::unique_ptr<render::FrameRenderer> make_renderer(int w, int h, std::string& why) {
  try {
    return std::make_unique<render::FrameRenderer>(w, h);
  } catch (const render::RenderError& e) {
    why = e.what();
    return nullptr;
  }
}

// Pixel (column, row from the top) as RGB in [0, 1].
inline std::array<float, 3> pixel(const render::FrameRenderer& r, int col, int row) {
  const auto& px = r.pixels();
  const std::size_t i = (static_cast<std::size_t>(row) * r.width() + col) * 4;
  return {px[i] / 255.0f, px[i + 1] / 255.0f, px[i + 2] / 255.0f};
}

// The water tests' camera: from eye towards target, z up, 40 degrees, clip planes 0.05-20 m.
inline render::Camera water_test_camera(const Vec3& eye, const Vec3& target) {
  render::Camera c;
  c.eye = eye;
  c.target = target;
  c.up = {0, 0, 1};
  c.fov_y_deg = 40.0f;
  c.near_plane = 0.05f;
  c.far_plane = 20.0f;
  return c;
}

inline bool is_background(const std::array<float, 3>& c) {
  for (int k = 0; k < 3; ++k)
    if (std::abs(c[k] - render::kBackground[k]) > 2.5f / 255.0f) return false;
  return true;
}

}  // namespace dfpbf::test

#define RENDERER_OR_SKIP(name, w, h)                        \
  std::string name##_why;                                   \
  auto name = ::dfpbf::test::make_renderer(w, h, name##_why); \
  if (!name) GTEST_SKIP() << "no renderer: " << name##_why
