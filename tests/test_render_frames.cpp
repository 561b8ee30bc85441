// The renderer's newer parts, with Mesa in CI: the camera and colour range from the scene's
// "render" section, body particles, the colour bar's tick marks, frames.csv with each frame's
// times, `dfpbf bench --render`, several PNG workers, and `dfpbf info` naming the device.
#include <gtest/gtest.h>

#if defined(DFPBF_HAVE_RENDER)

#include "io/frame_timings.h"
#include "process_test_support.h"
#include "render/camera.h"
#include "render/colour_map.h"
#include "render/frame_renderer.h"
#include "render/overlay.h"
#include "render/png_queue.h"
#include "render_test_support.h"

#define STB_IMAGE_IMPLEMENTATION
#define STB_IMAGE_STATIC
#include <stb_image.h>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/mat4x4.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace dfpbf::render;
using dfpbf::Vec3;
using dfpbf::test::is_background;
using dfpbf::test::pixel;
using dfpbf::test::run_dfpbf;

namespace {

struct TempDir : dfpbf::test::TempDir {
  TempDir() : dfpbf::test::TempDir("dfpbf_render_frames") {}
};

bool renderer_available(std::string& why) { return dfpbf::test::make_renderer(8, 8, why) != nullptr; }

// About 300 particles in a 0.6 x 0.3 x 0.4 m box, with `render` as the scene's render section.
std::string tiny_scene(const std::string& render = "") {
  return R"({
  "name": "tiny", "particle_radius": 0.025,
  "container": {"min": [0, 0, 0], "max": [0.6, 0.3, 0.4]},
  "fluid_blocks": [{"min": [0, 0, 0], "max": [0.25, 0.3, 0.3], "velocity": [0, 0, 0]}],
  "solver": {"method": "rdfpbf", "omega": "default", "density_error": 1e-4, "divergence_error": 1e-3,
             "min_density_iterations": 1, "max_density_iterations": 100, "min_velocity_iterations": 1,
             "max_velocity_iterations": 100, "epsilon": "default", "kernel": "cubic", "viscosity": 1e-3,
             "scorr_k": 0, "scorr_n": 4, "scorr_dq": 0.2},
  "time": {"mode": "fixed", "dt": 0.005, "duration": 0.2})" +
         (render.empty() ? std::string() : ",\n  \"render\": " + render) + "\n}";
}

struct Image {
  int w = 0, h = 0;
  std::vector<uint8_t> rgb;
  std::array<float, 3> at(int x, int y) const {
    const std::size_t i = (static_cast<std::size_t>(y) * w + x) * 3;
    return {rgb[i] / 255.0f, rgb[i + 1] / 255.0f, rgb[i + 2] / 255.0f};
  }
};

Image load_png(const std::string& path) {
  Image im;
  int c = 0;
  unsigned char* d = stbi_load(path.c_str(), &im.w, &im.h, &c, 3);
  if (!d) return im;
  im.rgb.assign(d, d + static_cast<std::size_t>(im.w) * im.h * 3);
  stbi_image_free(d);
  return im;
}

// A CSV as rows of column -> text.
std::vector<std::map<std::string, std::string>> read_csv(const std::string& path, std::vector<std::string>* header) {
  std::ifstream f(path);
  std::string line;
  std::vector<std::string> cols;
  std::vector<std::map<std::string, std::string>> rows;
  auto split = [](const std::string& s) {
    std::vector<std::string> out;
    std::stringstream ss(s);
    std::string cell;
    while (std::getline(ss, cell, ',')) out.push_back(cell);
    return out;
  };
  if (std::getline(f, line)) cols = split(line);
  while (std::getline(f, line)) {
    const auto cells = split(line);
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < cols.size() && i < cells.size(); ++i) row[cols[i]] = cells[i];
    rows.push_back(row);
  }
  if (header) *header = cols;
  return rows;
}

float chroma_distance(const std::array<float, 3>& a, const Rgb& b) {
  const float sa = a[0] + a[1] + a[2] + 1e-6f, sb = b[0] + b[1] + b[2] + 1e-6f;
  float d = 0;
  for (int k = 0; k < 3; ++k) d += std::abs(a[k] / sa - b[k] / sb);
  return d;
}

// A camera 2 m in front of the origin, looking at it, and nothing drawn but the particles.
Camera front_view(FrameRenderer& r) {
  Camera cam;
  cam.eye = {0, -2, 0};
  cam.target = {0, 0, 0};
  cam.near_plane = 0.1f;
  cam.far_plane = 10.0f;
  r.set_camera(cam);
  r.set_draw_container(false);
  r.set_overlay(false);
  return cam;
}

}  // namespace

// --- in process -----------------------------------------------------------------------------

TEST(RenderCamera, SceneCameraHoldsTheWholeBoxBetweenItsPlanes) {
  const RenderBox box{{0, 0, 0}, {2, 1, 1}};
  for (const Vec3& eye : {Vec3{1, -3, 2}, Vec3{1, 0.5f, 0.5f} /* inside */, Vec3{-4, 6, 0.5f}}) {
    const Camera c = camera_looking_at(eye, {1, 0.5f, 0.5f}, {0, 0, 1}, 50.0f, box);
    EXPECT_EQ(c.eye.x, eye.x);
    EXPECT_EQ(c.eye.y, eye.y);
    EXPECT_EQ(c.eye.z, eye.z);
    EXPECT_FLOAT_EQ(c.fov_y_deg, 50.0f);
    EXPECT_GT(c.near_plane, 0.0f);
    for (int k = 0; k < 8; ++k) {
      const glm::vec3 p((k & 1) ? box.max.x : box.min.x, (k & 2) ? box.max.y : box.min.y,
                        (k & 4) ? box.max.z : box.min.z);
      const float d = glm::length(p - glm::vec3(eye.x, eye.y, eye.z));
      EXPECT_LT(d, c.far_plane) << "corner " << k << " beyond the far plane";
      EXPECT_GT(d, c.near_plane) << "corner " << k << " before the near plane";
    }
  }
}

TEST(RenderColours, SpeedRangeWithAMinimum) {
  EXPECT_FLOAT_EQ(colour_map_position(1.0f, 1.0f, 3.0f), 0.0f);
  EXPECT_FLOAT_EQ(colour_map_position(0.5f, 1.0f, 3.0f), 0.0f);
  EXPECT_FLOAT_EQ(colour_map_position(1.5f, 1.0f, 3.0f), 0.5f);  // sqrt(1/4)
  EXPECT_FLOAT_EQ(colour_map_position(5.0f, 1.0f, 3.0f), 1.0f);
  EXPECT_EQ(speed_colour(2.0f, 0.0f, 4.0f), speed_colour(2.0f, 4.0f));

  constexpr int W = 160, H = 120;
  RENDERER_OR_SKIP(r, W, H);
  const Camera cam = front_view(*r);
  r->set_speed_min(1.0f);
  // Speed 1 at the bottom of a 1..3 range is blue; speed 3 red.
  r->render({{-0.3f, 0, 0}, {0.3f, 0, 0}}, {1.0f, 3.0f}, RenderBox{}, 0.08f, 3.0f);
  const glm::mat4 vp = glm::perspective(glm::radians(cam.fov_y_deg), float(W) / H, cam.near_plane, cam.far_plane) *
                       glm::lookAt(glm::vec3(0, -2, 0), glm::vec3(0), glm::vec3(0, 0, 1));
  for (float x : {-0.3f, 0.3f}) {
    const glm::vec4 c = vp * glm::vec4(x, 0, 0, 1);
    const int px = static_cast<int>((c.x / c.w * 0.5f + 0.5f) * W), py = static_cast<int>((0.5f - c.y / c.w * 0.5f) * H);
    const auto got = pixel(*r, px, py);
    const Rgb want = speed_colour(x < 0 ? 1.0f : 3.0f, 1.0f, 3.0f);
    const Rgb other = speed_colour(x < 0 ? 3.0f : 1.0f, 1.0f, 3.0f);
    EXPECT_LT(chroma_distance(got, want), chroma_distance(got, other)) << "x = " << x;
  }
}

TEST(RenderBodies, BodyParticlesAreDrawnInTheirOwnColour) {
  constexpr int W = 160, H = 120;
  RENDERER_OR_SKIP(r, W, H);
  front_view(*r);
  const Rgb body{0.9f, 0.1f, 0.9f};  // magenta: on no point of the speed ramp
  r->set_body_particles({{0.0f, 0.0f, 0.0f}}, 0.1f, body);
  r->render({{0.4f, 0.0f, 0.0f}}, {0.0f}, RenderBox{}, 0.08f, 1.0f);
  const auto centre = pixel(*r, W / 2, H / 2);
  EXPECT_FALSE(is_background(centre));
  EXPECT_LT(chroma_distance(centre, body), 0.1f);
  EXPECT_GT(centre[0], centre[1] + 0.2f);
  EXPECT_GT(centre[2], centre[1] + 0.2f);
  // Without bodies the centre is background again.
  r->set_body_particles({}, 0.1f);
  r->render({{0.4f, 0.0f, 0.0f}}, {0.0f}, RenderBox{}, 0.08f, 1.0f);
  EXPECT_TRUE(is_background(pixel(*r, W / 2, H / 2)));
}

TEST(RenderOverlay, TickMarksSitLeftOfTheBarAndNothingStandsBeforeALabel) {
  constexpr int W = 640, H = 360;
  RENDERER_OR_SKIP(r, W, H);
  r->set_draw_container(false);
  r->render({}, {}, RenderBox{}, 0.05f, 3.0f);
  const OverlayLayout l = overlay_layout(W, H);
  for (int k = 0; k < kOverlayTicks; ++k) {
    const PixelRect t = overlay_tick_mark(l, k);
    EXPECT_EQ(t.x1, l.bar.x0) << "tick " << k << " does not touch the bar";
    EXPECT_GT(t.x1 - t.x0, t.y1 - t.y0) << "tick " << k << " is not a horizontal mark";
    for (int y = t.y0; y < t.y1; ++y)
      for (int x = t.x0; x < t.x1; ++x) EXPECT_FALSE(is_background(pixel(*r, x, y))) << "tick " << k << " at " << x << "," << y;
    // Between the bar and the label on the tick's rows: nothing that could read as a minus.
    for (int y = t.y0; y < t.y1; ++y)
      for (int x = l.bar.x1; x < overlay_label_x(l); ++x)
        EXPECT_TRUE(is_background(pixel(*r, x, y))) << "tick " << k << ": something at " << x << "," << y;
  }
}

TEST(RenderPngQueue, SeveralWorkersWriteEveryFrameAndTimeEach) {
  TempDir t;
  constexpr int W = 120, H = 90, N = 10;
  PngQueue q(3, 3);
  for (int k = 0; k < N; ++k) {
    auto px = std::make_shared<std::vector<uint8_t>>(std::size_t(W) * H * 4, static_cast<uint8_t>(20 * k));
    q.push(t / ("frame_" + std::to_string(k) + ".png"), px, W, H, true, k);
  }
  q.finish();
  EXPECT_EQ(q.written(), N);
  auto times = q.encode_times();
  ASSERT_EQ(times.size(), std::size_t(N));
  std::sort(times.begin(), times.end(), [](auto& a, auto& b) { return a.tag < b.tag; });
  for (int k = 0; k < N; ++k) {
    EXPECT_EQ(times[k].tag, k);
    EXPECT_GT(times[k].ms, 0.0);
    const Image im = load_png(t / ("frame_" + std::to_string(k) + ".png"));
    ASSERT_EQ(im.w, W);
    EXPECT_EQ(im.rgb[0], 20 * k);
  }
  EXPECT_GE(PngQueue::default_workers(), 1);
  EXPECT_LE(PngQueue::default_workers(), 8);
}

// --- the program ----------------------------------------------------------------------------

TEST(RenderSceneCli, CameraFromTheSceneDecidesWhatTheFrameShows) {
  std::string why;
  if (!renderer_available(why)) GTEST_SKIP() << "no renderer: " << why;
  TempDir t;
  // Looking at the water block's centre from in front of it, then away from the box.
  std::ofstream(t / "at.json") << tiny_scene(
      R"({"camera": {"position": [0.125, -0.5, 0.15], "look_at": [0.125, 0.15, 0.15], "fov": 30}})");
  std::ofstream(t / "away.json") << tiny_scene(
      R"({"camera": {"position": [0.125, -0.5, 0.15], "look_at": [0.125, -1.5, 0.15], "fov": 30}})");
  for (const char* s : {"at", "away"}) {
    const auto r = run_dfpbf(std::string("run ") + (t / (std::string(s) + ".json")) +
                             " --backend cpu --quiet --steps 1 --width 96 --height 64 --out " + (t / s));
    ASSERT_EQ(r.code, 0) << r.output;
  }
  const Image at = load_png(t / "at/frames/frame_00000.png");
  const Image away = load_png(t / "away/frames/frame_00000.png");
  ASSERT_EQ(at.w, 96);
  ASSERT_EQ(away.w, 96);
  // At rest the water is blue: the centre of the frame that looks at it is blue.
  const auto c = at.at(48, 32);
  EXPECT_FALSE(is_background(c));
  EXPECT_GT(c[2], c[0]);
  // Looking away, the centre (and a ring around it) is background.
  for (auto [x, y] : {std::array<int, 2>{48, 32}, {30, 32}, {66, 32}, {48, 20}, {48, 44}})
    EXPECT_TRUE(is_background(away.at(x, y))) << x << "," << y;
}

TEST(RenderSceneCli, ColourRangeAndFrameRateFromTheScene) {
  std::string why;
  if (!renderer_available(why)) GTEST_SKIP() << "no renderer: " << why;
  TempDir t;
  std::ofstream(t / "s.json") << tiny_scene(R"({"fps": 10, "speed_min": 0.25, "speed_max": 1.5})");
  const auto r = run_dfpbf("run " + t / "s.json" + " --backend cpu --quiet --width 96 --height 64 --out " + t / "o");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("10 a simulated second"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("colours 0.25 to 1.50 m/s"), std::string::npos) << r.output;
  EXPECT_EQ(read_csv(t / "o/frames.csv", nullptr).size(), 3u);  // 0.2 s at 10 a second: t = 0, 0.1, 0.2
  // --fps and --speed-max win over the scene.
  const auto r2 = run_dfpbf("run " + t / "s.json" + " --backend cpu --quiet --fps 5 --speed-max 2 --width 96 --height 64 --out " +
                            t / "o2");
  ASSERT_EQ(r2.code, 0) << r2.output;
  EXPECT_NE(r2.output.find("5 a simulated second"), std::string::npos) << r2.output;
  EXPECT_NE(r2.output.find("colours 0.25 to 2.00 m/s"), std::string::npos) << r2.output;
  // A bad render key stops the run before it writes anything.
  std::ofstream(t / "bad.json") << tiny_scene(R"({"fps": -1})");
  const auto bad = run_dfpbf("run " + t / "bad.json" + " --backend cpu --quiet --out " + t / "bad");
  EXPECT_EQ(bad.code, 2) << bad.output;
  EXPECT_NE(bad.output.find("key 'render.fps'"), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists(t / "bad"));
}

TEST(RenderSceneCli, FrameTimingsHaveEveryColumnAndPositiveTimes) {
  std::string why;
  if (!renderer_available(why)) GTEST_SKIP() << "no renderer: " << why;
  TempDir t;
  std::ofstream(t / "s.json") << tiny_scene();
  const auto r = run_dfpbf("run " + t / "s.json" + " --backend cpu --quiet --fps 10 --width 96 --height 64 --out " + t / "o");
  ASSERT_EQ(r.code, 0) << r.output;
  std::vector<std::string> header;
  const auto rows = read_csv(t / "o/frames.csv", &header);
  EXPECT_EQ(header, dfpbf::frame_timing_columns());
  ASSERT_EQ(rows.size(), 3u);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& row = rows[i];
    EXPECT_EQ(std::stol(row.at("frame")), static_cast<long>(i));
    EXPECT_EQ(row.at("drawn"), "1");
    for (const char* k : {"attributes_ms", "render_ms", "readback_ms", "encode_ms"})
      EXPECT_GT(std::stod(row.at(k)), 0.0) << k << " of frame " << i;
    if (i > 0) {  // frame 0 comes before any step
      EXPECT_GT(std::stod(row.at("sim_ms")), 0.0) << "frame " << i;
    }
    EXPECT_NEAR(std::stod(row.at("time")), 0.1 * i, 1e-9);
  }
  const auto summary = nlohmann::json::parse(dfpbf::test::read_file(t / "o/run.json"));
  for (const char* k : {"median_render_ms", "median_readback_ms", "median_encode_ms", "median_frame_sim_ms"})
    EXPECT_GT(summary.at(k).get<double>(), 0.0) << k;
  EXPECT_EQ(summary.at("frame_timings"), "frames.csv");
  EXPECT_NE(r.output.find("medians a frame"), std::string::npos) << r.output;
}

TEST(RenderSceneCli, BenchWithRenderReportsTheFramePath) {
  std::string why;
  if (!renderer_available(why)) GTEST_SKIP() << "no renderer: " << why;
  TempDir t;
  std::ofstream(t / "s.json") << tiny_scene(R"({"show_boundary": true})");
  const auto r = run_dfpbf("bench " + t / "s.json" + " --backend cpu --steps 2 --warmup 0 --render --frames 3 --width 96 "
                           "--height 64 --csv " + t / "b.csv" + " --frames-dir " + t / "f");
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* s : {"render_draw", "render_readback", "render_png", "frames/s", "renderer: ", "render device: "})
    EXPECT_NE(r.output.find(s), std::string::npos) << s << " in " << r.output;
  std::map<std::string, double> median;
  for (const auto& row : read_csv(t / "b.csv", nullptr)) median[row.at("phase")] = std::stod(row.at("median_ms"));
  EXPECT_GT(median.count("total"), 0u);
  for (const char* k : {"render_attributes", "render_draw", "render_readback", "render_png", "render_frame_path",
                        "render_frames_per_s"})
    EXPECT_GT(median[k], 0.0) << k;
  long pngs = 0;
  for (const auto& e : fs::directory_iterator(t / "f")) pngs += e.path().extension() == ".png";
  EXPECT_EQ(pngs, 2 + 3);  // two warm-up frames, then the timed ones
  EXPECT_EQ(load_png(t / "f/frame_00004.png").w, 96);

  // --render-only: no steps, only the frame path.
  const auto only = run_dfpbf("bench " + t / "s.json" + " --backend cpu --render-only --frames 2 --width 64 --height 48 --csv " +
                              t / "o.csv" + " --frames-dir " + t / "f2");
  ASSERT_EQ(only.code, 0) << only.output;
  std::map<std::string, double> m2;
  for (const auto& row : read_csv(t / "o.csv", nullptr)) m2[row.at("phase")] = std::stod(row.at("median_ms"));
  EXPECT_EQ(m2.count("total"), 0u);
  EXPECT_GT(m2["render_draw"], 0.0);
}

TEST(RenderSceneCli, InfoSaysWhichDeviceTheRendererGot) {
  std::string why;
  if (!renderer_available(why)) GTEST_SKIP() << "no renderer: " << why;
  const auto info = run_dfpbf("info");
  ASSERT_EQ(info.code, 0) << info.output;
  EXPECT_NE(info.output.find("render device: "), std::string::npos) << info.output;
  EXPECT_NE(info.output.find("CUDA-GL sharing: "), std::string::npos) << info.output;
}

#else

TEST(RenderFrames, NotBuilt) { GTEST_SKIP() << "built without the renderer (DFPBF_RENDER)"; }

#endif
