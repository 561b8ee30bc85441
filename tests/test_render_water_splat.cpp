// The water style's compute splat (render/water_splat.h, render.water_splat = "compute") against
// its two sprite passes ("sprites"), on whatever GL the machine has (Mesa's llvmpipe in CI): the
// same water outline, the same nearest depths, the same thickness and the same frame, on scenes
// with walls in front of the water, a splash, particles cut by the frame's edge, and the speed
// tint. The compute splat is what frames use unless told otherwise.
#include <gtest/gtest.h>

#if defined(DFPBF_HAVE_RENDER)

#include "render/camera_matrices.h"
#include "render/frame_renderer.h"
#include "render/water_look.h"
#include "render_test_support.h"

#include <glm/gtc/matrix_transform.hpp>
#include <glm/mat4x4.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

using namespace dfpbf::render;
using dfpbf::Vec3;

namespace {

constexpr int kW = 320, kH = 240;
constexpr float kR = 0.02f;

void add_block(std::vector<Vec3>& p, float x0, float x1, float y0, float y1, float z0, float z1) {
  const float s = 2.0f * kR;
  for (float z = z0 + kR; z < z1; z += s)
    for (float y = y0 + kR; y < y1; y += s)
      for (float x = x0 + kR; x < x1; x += s) p.push_back({x, y, z});
}

Camera looking_at(const Vec3& eye, const Vec3& target) { return dfpbf::test::water_test_camera(eye, target); }

// Brute force: the nearest front hit (view-space depth) of the pixel's ray over all spheres of
// radius sphere_scale * kR, as the shaders compute it; no_water where none.
float nearest_hit(const std::vector<Vec3>& p, const Camera& c, int col, int row) {
  const glm::mat4 view = view_matrix(c), proj = projection_matrix(c, kW, kH);
  const float R = kR * WaterLook{}.sphere_scale;
  const float nx = (col + 0.5f) / kW * 2.0f - 1.0f, ny = (row + 0.5f) / kH * 2.0f - 1.0f;
  const glm::vec3 d = glm::normalize(glm::vec3(nx / proj[0][0], ny / proj[1][1], -1.0f));
  float best = WaterRenderer::no_water();
  for (const Vec3& q : p) {
    const glm::vec3 cv = glm::vec3(view * glm::vec4(q.x, q.y, q.z, 1.0f));
    const float b = glm::dot(d, cv);
    const glm::vec3 e = cv - b * d;
    const float disc = R * R - glm::dot(e, e);
    if (disc < 0.0f) continue;
    const float t = b - std::sqrt(disc);
    if (t > 0.0f) best = std::min(best, -(t * d).z);
  }
  return best;
}

struct Layers {
  std::vector<float> raw, thickness;
  std::vector<uint8_t> rgba;
  std::string used;
};

Layers draw(FrameRenderer& r, WaterSplatMode mode, const std::vector<Vec3>& p, const std::vector<float>& speed,
            const Camera& c, bool container, bool tint) {
  r.set_style(RenderStyle::water);
  r.set_water_splat(mode);
  r.set_water_speed_tint(tint);
  r.set_camera(c);
  r.set_overlay(false);
  r.set_draw_container(container);
  const RenderBox box{{0, 0, 0}, {1, 1, 0.6f}};
  r.render(p, speed, box, kR, 2.0f);
  Layers l;
  EXPECT_TRUE(r.read_water_layers(&l.raw, nullptr, &l.thickness));
  l.rgba = r.pixels();
  l.used = r.water_splat_used();
  return l;
}

// Compute against sprites on one scene, outside a band of `edge` pixels along the frame's sides
// (where the raster pipeline drops a sprite whose centre lies outside the frame): the outlines
// differ in at most 0.2 % of the water's pixels, 99.9 % of the depths agree to 0.1 mm (the depth
// buffer's 24 bits against a float minimum) and 99.9 % of the thicknesses to 0.1 mm + 0.1 %, no
// thickness by more than one sphere's chord, and the frames by at most a level on average. And
// the compute splat's depth against brute force over every particle, at every 5th pixel of the
// whole frame, edges included: 99 % agree (a ray that grazes a sphere may go either way).
void expect_same_water(const std::vector<Vec3>& p, const std::vector<float>& speed, const Camera& c, bool container,
                       bool tint = false, int edge = 0) {
  std::string why;
  auto r = dfpbf::test::make_renderer(kW, kH, why);
  if (!r) GTEST_SKIP() << "no renderer: " << why;
  const Layers a = draw(*r, WaterSplatMode::compute, p, speed, c, container, tint);
  const Layers b = draw(*r, WaterSplatMode::sprites, p, speed, c, container, tint);
  ASSERT_EQ(a.used, "compute");
  ASSERT_EQ(b.used, "sprites");
  const float none = WaterRenderer::no_water() * 0.5f;
  const float chord = 2.0f * WaterLook{}.sphere_scale * kR / (4.0f / 3.0f * 3.14159265f *
                      std::pow(WaterLook{}.sphere_scale / 2.0f, 3.0f));
  std::size_t water = 0, outline = 0, both = 0, depth_off = 0, thick_off = 0, brute_n = 0, brute_off = 0;
  float thick_most = 0.0f;
  for (std::size_t k = 0; k < a.raw.size(); ++k) {
    const int col = static_cast<int>(k % kW), row = static_cast<int>(k / kW);
    const bool wa = a.raw[k] < none, wb = b.raw[k] < none;
    if (k % 5 == 0) {
      const float z = nearest_hit(p, c, col, row);
      ++brute_n;
      brute_off += (z < none) != wa || (wa && std::abs(a.raw[k] - z) > 2e-5f * z);
    }
    if (std::min({col, row, kW - 1 - col, kH - 1 - row}) < edge) continue;
    water += wa || wb;
    if (wa != wb) {
      ++outline;
      continue;
    }
    if (!wa) continue;
    ++both;
    depth_off += std::abs(a.raw[k] - b.raw[k]) > 1e-4f;
    const float dt = std::abs(a.thickness[k] - b.thickness[k]);
    thick_off += dt > 1e-4f + 1e-3f * b.thickness[k];
    thick_most = std::max(thick_most, dt);
  }
  ASSERT_GT(water, 2000u) << "the scene should show water";
  EXPECT_LE(static_cast<double>(outline) / water, 0.002) << outline << " of " << water << " water pixels";
  EXPECT_LE(static_cast<double>(depth_off) / both, 0.001) << depth_off << " depths off by more than 0.1 mm";
  EXPECT_LE(static_cast<double>(thick_off) / both, 0.001) << thick_off << " thicknesses off";
  EXPECT_LE(thick_most, chord) << "a thickness off by more than one sphere's chord";
  EXPECT_LE(static_cast<double>(brute_off) / brute_n, 0.01) << brute_off << " of " << brute_n
                                                              << " sampled pixels differ from brute force";
  double sum = 0.0;
  std::size_t n = 0;
  for (int row = edge; row < kH - edge; ++row)  // rgba: top row first
    for (int col = edge; col < kW - edge; ++col)
      for (int ch = 0; ch < 3; ++ch, ++n) {
        const std::size_t i = (static_cast<std::size_t>(row) * kW + col) * 4 + ch;
        sum += std::abs(int(a.rgba[i]) - int(b.rgba[i]));
      }
  EXPECT_LE(sum / n, 1.0) << "mean difference of the frames, levels of 255";
}

}  // namespace

TEST(RenderWaterSplat, RestingLayerSeenAtASlant) {
  std::vector<Vec3> p;
  add_block(p, 0, 1, 0, 1, 0, 0.2f);
  expect_same_water(p, std::vector<float>(p.size(), 0.0f), looking_at({0.5f, -0.35f, 1.5f}, {0.5f, 0.5f, 0.1f}),
                    false);
}

// The container's walls and floor in the background: the near walls are culled, the far ones
// hide nothing, but the camera low and outside sees the water through the wall it faces.
TEST(RenderWaterSplat, BlockAndSplashWithTheContainer) {
  std::vector<Vec3> p;
  add_block(p, 0, 0.5f, 0, 1, 0, 0.4f);
  add_block(p, 0.6f, 0.8f, 0.3f, 0.6f, 0.3f, 0.45f);
  expect_same_water(p, std::vector<float>(p.size(), 0.0f), looking_at({1.8f, -1.2f, 1.1f}, {0.5f, 0.5f, 0.2f}),
                    true);
}

// Close up: spheres many pixels wide, some cut by the frame's edge.
TEST(RenderWaterSplat, CloseUpWithParticlesCutByTheEdge) {
  std::vector<Vec3> p;
  add_block(p, 0, 1, 0, 1, 0, 0.12f);
  expect_same_water(p, std::vector<float>(p.size(), 0.0f), looking_at({0.3f, 0.2f, 0.45f}, {0.5f, 0.5f, 0.0f}),
                    true, false, 40);
}

TEST(RenderWaterSplat, SpeedTint) {
  std::vector<Vec3> p;
  add_block(p, 0, 1, 0, 1, 0, 0.2f);
  std::vector<float> speed(p.size());
  for (std::size_t k = 0; k < p.size(); ++k) speed[k] = 2.0f * p[k].x;
  expect_same_water(p, speed, looking_at({0.5f, 0.5f, 2.0f}, {0.5f, 0.5001f, 0.0f}), false, true);
}

// One dispatch holds at most 65535 groups of 64 (4,194,240 particles): those after them count too.
TEST(RenderWaterSplat, ParticlesPastOneDispatchAreDrawn) {
  constexpr int w = 64, h = 48;
  RENDERER_OR_SKIP(r, w, h);
  const std::size_t first = 65535u * 64u + 1000u;
  std::vector<Vec3> p(first, Vec3{0.25f, 0.5f, 0.1f});
  p.resize(first + 20000, Vec3{0.75f, 0.5f, 0.1f});
  r->set_style(RenderStyle::water);
  r->set_overlay(false);
  r->set_draw_container(false);
  const Camera c = looking_at({0.5f, 0.5f, 2.0f}, {0.5f, 0.5001f, 0.0f});
  r->set_camera(c);
  r->render(p, std::vector<float>(p.size(), 0.0f), {{0, 0, 0}, {1, 1, 0.6f}}, 0.05f, 1.0f);
  std::vector<float> raw;
  ASSERT_TRUE(r->read_water_layers(&raw, nullptr, nullptr));
  ASSERT_EQ(r->water_splat_used(), "compute");
  const float none = WaterRenderer::no_water() * 0.5f;
  const glm::mat4 vp = projection_matrix(c, w, h) * view_matrix(c);
  auto water_at = [&](const Vec3& q) {  // the pixel that shows q
    const glm::vec4 clip = vp * glm::vec4(q.x, q.y, q.z, 1.0f);
    const int col = static_cast<int>((clip.x / clip.w * 0.5f + 0.5f) * w);
    const int row = static_cast<int>((clip.y / clip.w * 0.5f + 0.5f) * h);
    return raw[static_cast<std::size_t>(row * w + col)] < none;
  };
  EXPECT_TRUE(water_at(p.front())) << "the first dispatch's particles";
  EXPECT_TRUE(water_at(p.back())) << "the particles after the first dispatch";
}

TEST(RenderWaterSplat, ComputeIsTheDefault) {
  RENDERER_OR_SKIP(r, kW, kH);
  std::vector<Vec3> p;
  add_block(p, 0, 1, 0, 1, 0, 0.1f);
  r->set_style(RenderStyle::water);
  r->render(p, std::vector<float>(p.size(), 0.0f), {{0, 0, 0}, {1, 1, 0.6f}}, kR, 1.0f);
  EXPECT_EQ(r->water_splat_used(), "compute");
}

#else

TEST(RenderWaterSplat, NotBuilt) { GTEST_SKIP() << "built without the renderer (DFPBF_RENDER)"; }

#endif
