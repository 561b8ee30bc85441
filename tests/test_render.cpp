// The headless renderer (render/): pixels of a known particle set where the camera must see
// them, in the colour of their speed; background elsewhere; the size asked for; depth order;
// clear errors without EGL; and `dfpbf run` writing the frames its frame rate asks for.
#include <gtest/gtest.h>

#if defined(DFPBF_HAVE_RENDER)

#include "render/colour_map.h"
#include "render/frame_renderer.h"
#include "render_test_support.h"
#include "process_test_support.h"

#define STB_IMAGE_IMPLEMENTATION
#define STB_IMAGE_STATIC
#include <stb_image.h>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/mat4x4.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace fs = std::filesystem;
using namespace dfpbf::render;
using dfpbf::Vec3;
using dfpbf::test::is_background;
using dfpbf::test::make_renderer;
using dfpbf::test::pixel;

namespace {

Camera test_camera() {
  Camera c;
  c.eye = {0, -2, 0};
  c.target = {0, 0, 0};
  c.up = {0, 0, 1};
  c.fov_y_deg = 40.0f;
  c.near_plane = 0.1f;
  c.far_plane = 10.0f;
  return c;
}

// The pixel (column, row from the top) where the camera sees p, from GLM, independent of the
// renderer's own matrices.
glm::vec3 to_glm(const Vec3& p) { return glm::vec3(p.x, p.y, p.z); }

std::array<int, 2> expected_pixel(const Camera& c, const Vec3& p, int w, int h) {
  const glm::mat4 view = glm::lookAt(to_glm(c.eye), to_glm(c.target), to_glm(c.up));
  const glm::mat4 proj = glm::perspective(glm::radians(c.fov_y_deg), float(w) / float(h), c.near_plane, c.far_plane);
  const glm::vec4 clip = proj * view * glm::vec4(to_glm(p), 1.0f);
  const float x = (clip.x / clip.w * 0.5f + 0.5f) * w;
  const float y = (clip.y / clip.w * 0.5f + 0.5f) * h;  // from the bottom
  return {static_cast<int>(std::floor(x)), static_cast<int>(std::floor(h - y))};
}

int dominant(const std::array<float, 3>& c) {
  return static_cast<int>(std::max_element(c.begin(), c.end()) - c.begin());
}

// Chromaticity distance: colours scaled to the same brightness, so that shading does not count.
float chroma_distance(const std::array<float, 3>& a, const std::array<float, 3>& b) {
  const float sa = a[0] + a[1] + a[2] + 1e-6f, sb = b[0] + b[1] + b[2] + 1e-6f;
  float d = 0;
  for (int k = 0; k < 3; ++k) d += std::abs(a[k] / sa - b[k] / sb);
  return d;
}

}  // namespace

TEST(ColourMap, RampEndsAndSquareRootSpacing) {
  const Rgb slow = speed_colour(0.0f, 2.0f), fast = speed_colour(2.0f, 2.0f), over = speed_colour(9.0f, 2.0f);
  EXPECT_EQ(dominant(slow), 2);  // blue
  EXPECT_EQ(dominant(fast), 0);  // red
  EXPECT_EQ(fast, over);         // clamped
  EXPECT_FLOAT_EQ(colour_map_position(0.5f, 2.0f), 0.5f);  // sqrt(1/4)
  EXPECT_FLOAT_EQ(colour_map_position(1.0f, 0.0f), 0.0f);
}

TEST(Render, KnownParticlesLandWhereTheCameraSeesThemInTheirColours) {
  constexpr int W = 160, H = 120;
  RENDERER_OR_SKIP(r, W, H);
  const Camera cam = test_camera();
  r->set_camera(cam);
  r->set_draw_container(false);
  const float radius = 0.06f, vmax = 2.0f;
  const std::vector<Vec3> p = {{-0.4f, 0.0f, 0.15f}, {0.4f, 0.0f, 0.15f}, {0.0f, 0.0f, -0.25f}};
  const std::vector<float> speed = {0.0f, 2.0f, 0.5f};  // blue, red, between cyan and yellow
  r->render(p, speed, RenderBox{{-1, -1, -1}, {1, 1, 1}}, radius, vmax);

  ASSERT_EQ(r->width(), W);
  ASSERT_EQ(r->height(), H);
  ASSERT_EQ(r->pixels().size(), std::size_t(W) * H * 4);

  std::vector<Rgb> expected;
  for (float s : speed) expected.push_back(speed_colour(s, vmax));
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto at = expected_pixel(cam, p[i], W, H);
    ASSERT_GE(at[0], 0);
    ASSERT_LT(at[0], W);
    ASSERT_GE(at[1], 0);
    ASSERT_LT(at[1], H);
    const auto c = pixel(*r, at[0], at[1]);
    EXPECT_FALSE(is_background(c)) << "particle " << i << " missing at " << at[0] << "," << at[1];
    EXPECT_EQ(dominant(c), dominant(expected[i])) << "particle " << i;
    for (std::size_t j = 0; j < p.size(); ++j) {
      if (j == i) continue;
      EXPECT_LT(chroma_distance(c, expected[i]), chroma_distance(c, expected[j]))
          << "particle " << i << " looks like the speed of particle " << j;
    }
    // Three radii to the side there is nothing.
    const auto beside = expected_pixel(cam, {p[i].x + 3 * radius, p[i].y, p[i].z}, W, H);
    EXPECT_TRUE(is_background(pixel(*r, beside[0], beside[1]))) << "particle " << i << " is too large";
  }
  // Background: the corners and the centre (between the particles).
  for (auto [x, y] : {std::array<int, 2>{1, 1}, {W - 2, 1}, {1, H - 2}, {W - 2, H - 2}, {W / 2, H / 2}})
    EXPECT_TRUE(is_background(pixel(*r, x, y))) << "at " << x << "," << y;
  // Most of the frame is background: the particles are small.
  int particle_pixels = 0;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) particle_pixels += !is_background(pixel(*r, x, y));
  EXPECT_GT(particle_pixels, 30);
  EXPECT_LT(particle_pixels, W * H / 10);
}

TEST(Render, NearerParticleWinsWhereTheyOverlapWhateverTheDrawOrder) {
  constexpr int W = 320, H = 240;
  RENDERER_OR_SKIP(r, W, H);
  const Camera cam = test_camera();
  r->set_camera(cam);
  r->set_draw_container(false);
  const float radius = 0.1f, vmax = 1.0f;
  const Vec3 near_p{0.0f, -0.5f, 0.0f}, far_p{0.12f, 0.3f, 0.0f};
  const Rgb near_colour = speed_colour(vmax, vmax), far_colour = speed_colour(0.0f, vmax);  // red, blue
  const auto overlap = expected_pixel(cam, {far_p.x - 0.06f, far_p.y, far_p.z}, W, H);
  const auto far_only = expected_pixel(cam, {far_p.x + 0.07f, far_p.y, far_p.z}, W, H);
  for (bool near_first : {true, false}) {
    std::vector<Vec3> p = {near_p, far_p};
    std::vector<float> s = {vmax, 0.0f};
    if (!near_first) {
      std::swap(p[0], p[1]);
      std::swap(s[0], s[1]);
    }
    r->render(p, s, RenderBox{}, radius, vmax);
    const auto o = pixel(*r, overlap[0], overlap[1]);
    EXPECT_LT(chroma_distance(o, near_colour), chroma_distance(o, far_colour)) << "near first: " << near_first;
    EXPECT_EQ(dominant(o), 0);
    const auto f = pixel(*r, far_only[0], far_only[1]);
    EXPECT_FALSE(is_background(f));
    EXPECT_LT(chroma_distance(f, far_colour), chroma_distance(f, near_colour)) << "near first: " << near_first;
  }
}

TEST(Render, DefaultCameraFramesTheContainer) {
  constexpr int W = 160, H = 90;
  RENDERER_OR_SKIP(r, W, H);
  const RenderBox box{{0, 0, 0}, {0.6f, 0.3f, 0.4f}};
  const Camera cam = r->camera_for(box);
  for (int k = 0; k < 8; ++k) {
    const Vec3 corner{(k & 1) ? box.max.x : box.min.x, (k & 2) ? box.max.y : box.min.y,
                      (k & 4) ? box.max.z : box.min.z};
    const auto at = expected_pixel(cam, corner, W, H);
    EXPECT_TRUE(at[0] >= 0 && at[0] < W && at[1] >= 0 && at[1] < H) << "corner " << k << " off the frame";
  }
  r->render({{0.3f, 0.15f, 0.2f}}, {0.0f}, box, 0.02f, 1.0f);
  const auto c = expected_pixel(cam, {0.3f, 0.15f, 0.2f}, W, H);
  EXPECT_EQ(dominant(pixel(*r, c[0], c[1])), 2);
}

TEST(Render, WritesAReadablePng) {
  constexpr int W = 64, H = 48;
  RENDERER_OR_SKIP(r, W, H);
  r->render({{0.5f, 0.5f, 0.5f}}, {1.0f}, RenderBox{{0, 0, 0}, {1, 1, 1}}, 0.1f, 1.0f);
  const std::string path = (fs::temp_directory_path() / ("dfpbf_render_" + std::to_string(::getpid()) + ".png")).string();
  r->write_png(path);
  EXPECT_FALSE(fs::exists(path + ".partial"));
  int w = 0, h = 0, n = 0;
  unsigned char* data = stbi_load(path.c_str(), &w, &h, &n, 4);
  ASSERT_NE(data, nullptr) << stbi_failure_reason();
  EXPECT_EQ(w, W);
  EXPECT_EQ(h, H);
  // The file's top row is the frame's top row.
  EXPECT_TRUE(std::equal(data, data + W * 4, r->pixels().begin()));
  stbi_image_free(data);
  fs::remove(path);
}

// --- the program ----------------------------------------------------------------------------

namespace {

using CliRun = dfpbf::test::CommandResult;
using dfpbf::test::run_dfpbf;
struct TempDir : dfpbf::test::TempDir {
  TempDir() : dfpbf::test::TempDir("dfpbf_render_cli") {}
};

// About 300 particles, 0.2 s of fixed 5 ms steps.
std::string tiny_scene() {
  return R"({
  "name": "tiny",
  "particle_radius": 0.025,
  "container": {"min": [0, 0, 0], "max": [0.6, 0.3, 0.4]},
  "fluid_blocks": [{"min": [0, 0, 0], "max": [0.25, 0.3, 0.3], "velocity": [0, 0, 0]}],
  "solver": {"method": "rdfpbf", "omega": "default", "density_error": 1e-4, "divergence_error": 1e-3,
             "min_density_iterations": 1, "max_density_iterations": 100, "min_velocity_iterations": 1,
             "max_velocity_iterations": 100, "epsilon": 1e-6, "kernel": "cubic", "viscosity": 1e-3,
             "scorr_k": 0, "scorr_n": 4, "scorr_dq": 0.2},
  "time": {"mode": "fixed", "dt": 0.005, "duration": 0.2}
})";
}

bool renderer_available(std::string& why) {
  std::string w;
  auto r = make_renderer(8, 8, w);
  why = w;
  return r != nullptr;
}

}  // namespace

TEST(RenderCli, RunWritesOneFrameAtEachFrameTime) {
  std::string why;
  if (!renderer_available(why)) GTEST_SKIP() << "no renderer: " << why;
  TempDir t;
  std::ofstream(t / "tiny.json") << tiny_scene();
  const CliRun r = run_dfpbf("run " + t / "tiny.json" + " --backend cpu --quiet --fps 10 --width 96 --height 64 --out " +
                          t / "out");
  ASSERT_EQ(r.code, 0) << r.output;
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(t / "out/frames")) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  ASSERT_EQ(names, (std::vector<std::string>{"frame_00000.png", "frame_00001.png", "frame_00002.png"})) << r.output;
  for (const std::string& n : names) {
    int w = 0, h = 0, c = 0;
    unsigned char* data = stbi_load((t / ("out/frames/" + n)).c_str(), &w, &h, &c, 3);
    ASSERT_NE(data, nullptr) << n << ": " << stbi_failure_reason();
    EXPECT_EQ(w, 96);
    EXPECT_EQ(h, 64);
    bool varied = false;
    for (int i = 3; i < w * h * 3 && !varied; ++i) varied = data[i] != data[i % 3];
    EXPECT_TRUE(varied) << n << " is all one colour";
    stbi_image_free(data);
  }
  EXPECT_NE(r.output.find("3 frames"), std::string::npos) << r.output;
}

TEST(RenderCli, NoFramesWritesNoFramesFolder) {
  TempDir t;
  std::ofstream(t / "tiny.json") << tiny_scene();
  const CliRun r = run_dfpbf("run " + t / "tiny.json" + " --backend cpu --quiet --steps 3 --no-frames --out " + t / "out");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(t / "out/run.json"));
  EXPECT_FALSE(fs::exists(t / "out/frames"));
}

TEST(RenderCli, WithoutEglRunFailsClearlyUnlessNoFrames) {
  TempDir t;
  std::ofstream(t / "tiny.json") << tiny_scene();
  const std::string env = "DFPBF_EGL_LIBRARY=libdfpbf-no-such-egl.so.1";
  const CliRun fail = run_dfpbf("run " + t / "tiny.json" + " --backend cpu --quiet --steps 3 --out " + t / "out", env);
  EXPECT_EQ(fail.code, 2) << fail.output;
  EXPECT_NE(fail.output.find("no libEGL"), std::string::npos) << fail.output;
  EXPECT_NE(fail.output.find("--no-frames"), std::string::npos) << fail.output;
  EXPECT_FALSE(fs::exists(t / "out")) << "a run that cannot start touched its output folder";
  const CliRun ok = run_dfpbf("run " + t / "tiny.json" + " --backend cpu --quiet --steps 3 --no-frames --out " + t / "out", env);
  EXPECT_EQ(ok.code, 0) << ok.output;
  const CliRun info = run_dfpbf("info", env);
  EXPECT_EQ(info.code, 0) << info.output;
  EXPECT_NE(info.output.find("renderer: none: no libEGL"), std::string::npos) << info.output;
}

TEST(RenderCli, OldOpenGlIsNamed) {
  std::string why;
  if (!renderer_available(why)) GTEST_SKIP() << "no renderer: " << why;
  // Mesa can be told to offer an older OpenGL; other drivers ignore this and still render.
  const CliRun info = run_dfpbf("info", "MESA_GL_VERSION_OVERRIDE=3.3");
  EXPECT_EQ(info.code, 0) << info.output;
  if (info.output.find("llvmpipe") != std::string::npos && info.output.find("too old") == std::string::npos &&
      info.output.find("4.5 core") == std::string::npos)
    ADD_FAILURE() << info.output;
  if (info.output.find("renderer: none") != std::string::npos) {
    EXPECT_NE(info.output.find("OpenGL version too old"), std::string::npos) << info.output;
  }
}

TEST(RenderCli, InfoNamesTheRenderer) {
  std::string why;
  if (!renderer_available(why)) GTEST_SKIP() << "no renderer: " << why;
  const CliRun info = run_dfpbf("info");
  EXPECT_EQ(info.code, 0);
  EXPECT_NE(info.output.find("renderer: "), std::string::npos) << info.output;
  EXPECT_EQ(info.output.find("renderer: none"), std::string::npos) << info.output;
}

#else

TEST(Render, NotBuilt) { GTEST_SKIP() << "built without the renderer (DFPBF_RENDER)"; }

#endif
