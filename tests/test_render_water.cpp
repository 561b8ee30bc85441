// The water style (render/water_renderer.h, issue 20), on whatever GL the machine has (Mesa's
// llvmpipe in CI): a resting layer that fills its box is one continuous, flat surface (no
// holes, no sphere bumps); deep water is darker than shallow water; the reflection grows
// towards grazing angles; a frame is the same bits twice; a splash in front of the surface
// keeps its outline.
#include <gtest/gtest.h>

#if defined(DFPBF_HAVE_RENDER)

#include "render/camera_matrices.h"
#include "render/frame_renderer.h"
#include "render_test_support.h"

#include <glm/gtc/matrix_inverse.hpp>
#include <glm/mat4x4.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <string>
#include <functional>
#include <vector>

using namespace dfpbf::render;
using dfpbf::Vec3;

namespace {

constexpr int kW = 320, kH = 240;
constexpr float kR = 0.02f;  // particle radius, m; the lattice spacing is 2r

// A lattice block of particles (centres r inside its corner) x0..x1, y0..y1, z 0..depth.
void add_block(std::vector<Vec3>& p, float x0, float x1, float y0, float y1, float depth) {
  const float s = 2.0f * kR;
  for (float z = kR; z < depth; z += s)
    for (float y = y0 + kR; y < y1; y += s)
      for (float x = x0 + kR; x < x1; x += s) p.push_back({x, y, z});
}

Camera looking_at(const Vec3& eye, const Vec3& target) { return dfpbf::test::water_test_camera(eye, target); }

// The world point a pixel (column, row from the bottom) of view-space depth z shows.
glm::vec3 world_point(const Camera& c, int col, int row, float z) {
  const glm::mat4 view = view_matrix(c), proj = projection_matrix(c, kW, kH);
  const float ndc_x = (col + 0.5f) / kW * 2.0f - 1.0f, ndc_y = (row + 0.5f) / kH * 2.0f - 1.0f;
  const glm::vec4 pv(ndc_x / proj[0][0] * z, ndc_y / proj[1][1] * z, -z, 1.0f);
  return glm::vec3(glm::inverse(view) * pv);
}

struct WaterFrame {
  std::vector<float> raw, smooth, thickness;
  std::vector<uint8_t> rgba;  // top row first
};

WaterFrame draw_water(FrameRenderer& r, const std::vector<Vec3>& particles, const RenderBox& box, const Camera& c,
                      WaterView view = WaterView::shaded) {
  r.set_style(RenderStyle::water);
  r.set_water_view(view);
  r.set_camera(c);
  r.set_overlay(false);
  r.set_draw_container(false);
  r.render(particles, std::vector<float>(particles.size(), 0.0f), box, kR, 1.0f);
  WaterFrame f;
  EXPECT_TRUE(r.read_water_layers(&f.raw, &f.smooth, &f.thickness));
  // DFPBF_RENDER_DUMP=DIR keeps each frame as DIR/<test>-<n>.png, to look at.
  if (const char* dir = std::getenv("DFPBF_RENDER_DUMP")) {
    static int n = 0;
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    r.write_png(std::string(dir) + "/" + info->name() + "-" + std::to_string(n++) + ".png");
  }
  f.rgba = r.pixels();
  return f;
}

// Pixels (bottom-up index) whose ray meets the plane z = h inside [x0, x1] x [y0, y1].
std::vector<int> pixels_over(const Camera& c, float h, float x0, float x1, float y0, float y1) {
  std::vector<int> out;
  const glm::vec3 eye(c.eye.x, c.eye.y, c.eye.z);
  for (int row = 0; row < kH; ++row)
    for (int col = 0; col < kW; ++col) {
      const glm::vec3 d = world_point(c, col, row, 1.0f) - eye;
      if (d.z >= 0.0f) continue;
      const float t = (h - eye.z) / d.z;
      const glm::vec3 q = eye + t * d;
      if (q.x > x0 && q.x < x1 && q.y > y0 && q.y < y1) out.push_back(row * kW + col);
    }
  return out;
}

float luminance(const WaterFrame& f, int bottom_up_index) {
  const int row = bottom_up_index / kW, col = bottom_up_index % kW;
  const std::size_t i = (static_cast<std::size_t>(kH - 1 - row) * kW + col) * 4;
  return (0.2126f * f.rgba[i] + 0.7152f * f.rgba[i + 1] + 0.0722f * f.rgba[i + 2]) / 255.0f;
}

// Height (world z) spread of the surface over the given pixels: max - min.
float height_spread(const Camera& c, const std::vector<float>& depth, const std::vector<int>& pixels) {
  float lo = 1e30f, hi = -1e30f;
  for (int k : pixels) {
    const glm::vec3 q = world_point(c, k % kW, k / kW, depth[static_cast<std::size_t>(k)]);
    lo = std::min(lo, q.z);
    hi = std::max(hi, q.z);
  }
  return hi - lo;
}

const RenderBox kBox{{0, 0, 0}, {1, 1, 0.6f}};
const float kDepth = 0.2f;

}  // namespace

TEST(RenderWater, RestingLayerIsOneContinuousFlatSurface) {
  RENDERER_OR_SKIP(r, kW, kH);
  std::vector<Vec3> p;
  add_block(p, 0, 1, 0, 1, kDepth);
  const Camera c = looking_at({0.5f, -0.35f, 1.5f}, {0.5f, 0.5f, 0.1f});
  const WaterFrame f = draw_water(*r, p, kBox, c);
  // The top face's outline, two spacings in from the walls: the layer's top spheres reach
  // z = top centre + 1.5 r.
  const float top = kDepth - kR + kR * WaterLook{}.sphere_scale;
  const std::vector<int> inside = pixels_over(c, top, 0.08f, 0.92f, 0.08f, 0.92f);
  ASSERT_GT(inside.size(), 5000u) << "the camera should see the top face";
  const float no_water = WaterRenderer::no_water() * 0.5f;
  std::size_t water = 0;
  for (int k : inside) water += f.smooth[static_cast<std::size_t>(k)] < no_water ? 1 : 0;
  EXPECT_GE(static_cast<double>(water) / inside.size(), 0.99) << "holes in a resting layer";
  // No sphere bumps: the unsmoothed spheres dip up to 1.0 r between four neighbours; the
  // smoothed surface stays within 0.3 r over the whole face.
  const float raw = height_spread(c, f.raw, inside), smooth = height_spread(c, f.smooth, inside);
  EXPECT_GT(raw, 0.5f * kR) << "the sprites should show their bumps before smoothing";
  EXPECT_LT(smooth, 0.3f * kR) << "bumps left after smoothing: " << smooth / kR << " r";
  // Thickness: the layer's 0.2 m, seen at the camera's slant, within 25 %.
  double sum = 0;
  int n = 0;
  for (int k : inside) {
    const glm::vec3 q = world_point(c, k % kW, k / kW, 1.0f);
    const glm::vec3 d = glm::normalize(q - glm::vec3(c.eye.x, c.eye.y, c.eye.z));
    sum += f.thickness[static_cast<std::size_t>(k)] * std::abs(d.z) / kDepth;
    ++n;
  }
  EXPECT_NEAR(sum / n, 1.0, 0.25) << "thickness along the vertical, in layer depths";
}

TEST(RenderWater, DeepWaterIsDarkerThanShallowWater) {
  RENDERER_OR_SKIP(r, kW, kH);
  std::vector<Vec3> p;
  add_block(p, 0, 0.5f, 0, 1, 0.06f);  // shallow: 3 layers
  add_block(p, 0.5f, 1, 0, 1, 0.5f);   // deep: 13 layers
  const Camera c = looking_at({0.5f, 0.5f, 2.2f}, {0.5f, 0.501f, 0.0f});
  const WaterFrame f = draw_water(*r, p, {{0, 0, 0}, {1, 1, 0.6f}}, c);
  auto mean = [&](const std::vector<int>& px) {
    double s = 0;
    for (int k : px) s += luminance(f, k);
    return s / px.size();
  };
  const double shallow = mean(pixels_over(c, 0.06f, 0.1f, 0.4f, 0.2f, 0.8f));
  const double deep = mean(pixels_over(c, 0.5f, 0.6f, 0.9f, 0.2f, 0.8f));
  EXPECT_LT(deep, shallow - 0.05) << "deep " << deep << ", shallow " << shallow;
}

TEST(RenderWater, ReflectionGrowsTowardsGrazingAngles) {
  RENDERER_OR_SKIP(r, kW, kH);
  std::vector<Vec3> p;
  add_block(p, 0, 1, 0, 1, kDepth);
  const RenderBox box{{0, 0, 0}, {1, 1, 0.6f}};
  auto mean_fresnel = [&](const Camera& c) {
    const WaterFrame f = draw_water(*r, p, box, c, WaterView::fresnel);
    const std::vector<int> px = pixels_over(c, kDepth + kR * 0.5f, 0.15f, 0.85f, 0.15f, 0.85f);
    EXPECT_GT(px.size(), 200u);
    double s = 0;
    for (int k : px) s += luminance(f, k);
    return s / std::max<std::size_t>(px.size(), 1);
  };
  const double steep = mean_fresnel(looking_at({0.5f, 0.3f, 2.0f}, {0.5f, 0.5f, kDepth}));    // ~84 degrees
  const double grazing = mean_fresnel(looking_at({0.5f, -1.6f, 0.45f}, {0.5f, 0.6f, kDepth}));  // ~7 degrees
  EXPECT_LT(steep, 0.08) << "nearly normal incidence reflects about 2 %";
  EXPECT_GT(grazing, steep + 0.15) << "steep " << steep << ", grazing " << grazing;
}

TEST(RenderWater, SameFrameSameBits) {
  RENDERER_OR_SKIP(r, kW, kH);
  std::vector<Vec3> p;
  add_block(p, 0, 0.5f, 0, 1, 0.4f);
  p.push_back({0.7f, 0.5f, 0.45f});  // a drop in flight
  const Camera c = looking_at({1.8f, -1.2f, 1.1f}, {0.5f, 0.5f, 0.2f});
  const WaterFrame a = draw_water(*r, p, kBox, c);
  const WaterFrame b = draw_water(*r, p, kBox, c);
  EXPECT_EQ(a.rgba, b.rgba);
}

TEST(RenderWater, SplashInFrontKeepsItsOutline) {
  RENDERER_OR_SKIP(r, kW, kH);
  std::vector<Vec3> p;
  add_block(p, 0, 1, 0, 1, kDepth);
  // A ball of water 0.3 m above the layer, between it and the camera.
  const Vec3 centre{0.5f, 0.5f, 0.55f};
  const float s = 2.0f * kR;
  for (float z = -0.08f; z <= 0.08f; z += s)
    for (float y = -0.08f; y <= 0.08f; y += s)
      for (float x = -0.08f; x <= 0.08f; x += s)
        if (x * x + y * y + z * z <= 0.08f * 0.08f) p.push_back({centre.x + x, centre.y + y, centre.z + z});
  const Camera c = looking_at({0.5f, 0.5f, 2.0f}, {0.5f, 0.5001f, 0.0f});
  const WaterFrame f = draw_water(*r, p, kBox, c);
  // Along the row through the ball's centre, the depth jumps from the ball to the layer: the
  // smoothing must not blur the jump into a slope wider than a few pixels.
  const glm::mat4 vp = projection_matrix(c, kW, kH) * view_matrix(c);
  const glm::vec4 clip = vp * glm::vec4(centre.x, centre.y, centre.z, 1.0f);
  const int row = static_cast<int>((clip.y / clip.w * 0.5f + 0.5f) * kH);
  const float ball_z = 2.0f - 0.55f, layer_z = 2.0f - kDepth;
  int slope = 0;
  for (int col = 0; col < kW; ++col) {
    const float z = f.smooth[static_cast<std::size_t>(row * kW + col)];
    if (z > ball_z + 0.15f * (layer_z - ball_z) && z < layer_z - 0.15f * (layer_z - ball_z)) ++slope;
  }
  EXPECT_LE(slope, 8) << "pixels between the ball's and the layer's depth along one row";
}

TEST(RenderWater, SprayAndFoamShowWhiteAndBubblesDoNot) {
  RENDERER_OR_SKIP(r, kW, kH);
  std::vector<Vec3> p;
  add_block(p, 0, 1, 0, 1, kDepth);
  const Camera c = looking_at({0.5f, 0.5f, 2.0f}, {0.5f, 0.5001f, 0.0f});
  const glm::mat4 vp = projection_matrix(c, kW, kH) * view_matrix(c);
  auto pixel_of = [&](Vec3 q) {
    const glm::vec4 clip = vp * glm::vec4(q.x, q.y, q.z, 1.0f);
    const int col = static_cast<int>((clip.x / clip.w * 0.5f + 0.5f) * kW);
    const int row = static_cast<int>((clip.y / clip.w * 0.5f + 0.5f) * kH);
    return row * kW + col;
  };
  const Vec3 foam{0.3f, 0.5f, kDepth + kR}, spray{0.7f, 0.5f, 0.5f}, bubble{0.5f, 0.3f, kDepth * 0.5f};
  const WaterFrame before = draw_water(*r, p, kBox, c);
  // x, y, z, kind + life: foam and spray with most of their lives left, a bubble too.
  r->set_diffuse_particles({foam.x, foam.y, foam.z, 1.9f, spray.x, spray.y, spray.z, 0.9f,
                            bubble.x, bubble.y, bubble.z, 2.9f});
  const WaterFrame after = draw_water(*r, p, kBox, c);
  r->set_diffuse_particles({});
  for (const Vec3& q : {foam, spray}) {
    const int k = pixel_of(q);
    EXPECT_GT(luminance(after, k), luminance(before, k) + 0.2f) << "no white where a diffuse particle is";
    EXPECT_GT(luminance(after, k), 0.6f);
  }
  EXPECT_NEAR(luminance(after, pixel_of(bubble)), luminance(before, pixel_of(bubble)), 0.02f)
      << "bubbles lie under the surface and are not drawn";
}

// render.water_speed_tint: a still block and a moving one look alike in the sea colours and
// take the colour map's ends (blue, red) with the tint.
TEST(RenderWater, SpeedTintColoursTheWaterBySpeed) {
  RENDERER_OR_SKIP(r, kW, kH);
  std::vector<Vec3> p;
  add_block(p, 0, 0.5f, 0, 1, kDepth);
  const std::size_t still = p.size();
  add_block(p, 0.5f, 1, 0, 1, kDepth);
  std::vector<float> speed(p.size(), 0.0f);
  for (std::size_t k = still; k < p.size(); ++k) speed[k] = 2.0f;
  const Camera c = looking_at({0.5f, 0.5f, 2.0f}, {0.5f, 0.5001f, 0.0f});
  r->set_style(RenderStyle::water);
  r->set_water_view(WaterView::shaded);
  r->set_camera(c);
  r->set_overlay(false);
  r->set_draw_container(false);
  auto mean_rgb = [&](float x0, float x1) {
    const std::vector<int> px = pixels_over(c, kDepth, x0, x1, 0.2f, 0.8f);
    std::array<double, 3> m{0, 0, 0};
    for (int k : px) {
      const int row = k / kW, col = k % kW;
      const auto q = dfpbf::test::pixel(*r, col, kH - 1 - row);
      for (int i = 0; i < 3; ++i) m[i] += q[i] / px.size();
    }
    return m;
  };
  r->set_water_speed_tint(false);
  r->render(p, speed, kBox, kR, 2.0f);
  const auto a_still = mean_rgb(0.1f, 0.4f), a_moving = mean_rgb(0.6f, 0.9f);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(a_still[i], a_moving[i], 0.03) << "channel " << i;
  r->set_water_speed_tint(true);
  r->render(p, speed, kBox, kR, 2.0f);
  r->set_water_speed_tint(false);
  const auto b_still = mean_rgb(0.1f, 0.4f), b_moving = mean_rgb(0.6f, 0.9f);
  EXPECT_GT(b_moving[0], b_moving[2] + 0.1) << "fast water should be red";
  EXPECT_GT(b_still[2], b_still[0] + 0.1) << "still water should be blue";
}

#else

TEST(RenderWater, NotBuilt) { GTEST_SKIP() << "built without the renderer (DFPBF_RENDER)"; }

#endif
