// The frame overlay (colour bar in m/s, simulated time), the asynchronous frame path (PNG
// worker queue; every frame complete after a finished or interrupted run), DIR/video.mp4
// through ffmpeg, and tools/make-video.py.
#include <gtest/gtest.h>

#if defined(DFPBF_HAVE_RENDER)

#include "render/colour_map.h"
#include "render/frame_renderer.h"
#include "render/overlay.h"
#include "render/png_queue.h"
#include "render/png_writer.h"
#include "render_test_support.h"
#include "process_test_support.h"

#define STB_IMAGE_IMPLEMENTATION
#define STB_IMAGE_STATIC
#include <stb_image.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include <vector>

namespace fs = std::filesystem;
using namespace dfpbf::render;
using dfpbf::Vec3;
using dfpbf::test::is_background;
using dfpbf::test::make_renderer;
using dfpbf::test::pixel;

namespace {

float distance(const std::array<float, 3>& a, const Rgb& b) {
  return std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2]);
}

int count_non_background(const FrameRenderer& r, const PixelRect& rect) {
  int n = 0;
  for (int y = rect.y0; y < rect.y1; ++y)
    for (int x = rect.x0; x < rect.x1; ++x) n += !is_background(pixel(r, x, y));
  return n;
}

std::vector<uint8_t> region(const FrameRenderer& r, const PixelRect& rect) {
  std::vector<uint8_t> out;
  for (int y = rect.y0; y < rect.y1; ++y)
    for (int x = rect.x0; x < rect.x1; ++x) {
      const std::size_t i = (static_cast<std::size_t>(y) * r.width() + x) * 4;
      out.insert(out.end(), r.pixels().begin() + i, r.pixels().begin() + i + 3);
    }
  return out;
}

using ShellResult = dfpbf::test::CommandResult;
inline ShellResult shell(const std::string& cmd) { return dfpbf::test::run_shell(cmd); }

bool on_path(const std::string& program) { return shell("command -v " + program + " >/dev/null").code == 0; }
// `python`: the interpreter to ask (a test's own python3 wrapper, as its `run` will see it).
bool have_cv2(const std::string& python = "python3") { return shell(python + " -c 'import cv2'").code == 0; }

// Whether this OpenCV can open an MP4 writer at all for a file named *.mp4 (a build without a
// video encoder cannot), asked independently of tools/make-video.py.
bool cv2_writes_mp4(const std::string& python = "python3") {
  return shell(python + " -c \"import cv2, os, shutil, sys, tempfile\n"
               "d = tempfile.mkdtemp(); f = os.path.join(d, 'p.mp4')\n"
               "ok = any(cv2.VideoWriter(f, cv2.VideoWriter_fourcc(*c), 24, (16, 16)).isOpened() for c in ('avc1', 'mp4v'))\n"
               "shutil.rmtree(d)\n"
               "sys.exit(0 if ok else 1)\"")
             .code == 0;
}

struct TempDir : dfpbf::test::TempDir {
  TempDir() : dfpbf::test::TempDir("dfpbf_video") {}
};

// codec_name,pix_fmt,width,height,frames of the first video stream, counted by decoding.
std::string probe(const std::string& file) {
  ShellResult r = shell("ffprobe -v error -select_streams v:0 -count_frames -show_entries "
                "stream=codec_name,pix_fmt,width,height,nb_read_frames -of csv=p=0 '" + file + "'");
  std::string s = r.output;
  while (!s.empty() && (s.back() == '\n' || s.back() == ',')) s.pop_back();
  return s;
}

// Every frame_NNNNN.png of dir, sorted; fails the test on a .partial or an unreadable frame.
std::vector<std::string> check_frames(const std::string& dir, int w, int h) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    EXPECT_EQ(n.find(".partial"), std::string::npos) << "left behind: " << n;
    names.push_back(n);
  }
  std::sort(names.begin(), names.end());
  for (std::size_t k = 0; k < names.size(); ++k) {
    char expect[32];
    std::snprintf(expect, sizeof expect, "frame_%05zu.png", k);
    EXPECT_EQ(names[k], expect);
    int iw = 0, ih = 0, c = 0;
    unsigned char* data = stbi_load((dir + "/" + names[k]).c_str(), &iw, &ih, &c, 3);
    EXPECT_NE(data, nullptr) << names[k] << ": " << stbi_failure_reason();
    if (!data) continue;
    EXPECT_EQ(iw, w);
    EXPECT_EQ(ih, h);
    bool varied = false;
    for (int i = 3; i < iw * ih * 3 && !varied; ++i) varied = data[i] != data[i % 3];
    EXPECT_TRUE(varied) << names[k] << " is all one colour";
    stbi_image_free(data);
  }
  return names;
}

std::string tiny_scene(double duration) {
  return R"({
  "name": "tiny",
  "particle_radius": 0.025,
  "container": {"min": [0, 0, 0], "max": [0.6, 0.3, 0.4]},
  "fluid_blocks": [{"min": [0, 0, 0], "max": [0.25, 0.3, 0.3], "velocity": [0, 0, 0]}],
  "solver": {"method": "rdfpbf", "omega": "default", "density_error": 1e-4, "divergence_error": 1e-3,
             "min_density_iterations": 1, "max_density_iterations": 100, "min_velocity_iterations": 1,
             "max_velocity_iterations": 100, "epsilon": 1e-6, "kernel": "cubic", "viscosity": 1e-3,
             "scorr_k": 0, "scorr_n": 4, "scorr_dq": 0.2},
  "time": {"mode": "fixed", "dt": 0.005, "duration": )" + std::to_string(duration) + R"(}
})";
}

bool renderer_available(std::string& why) { return make_renderer(8, 8, why) != nullptr; }

}  // namespace

// --- the overlay ----------------------------------------------------------------------------

TEST(Overlay, LayoutKeepsClearOfTheEdgesAndScalesWithTheFrame) {
  for (auto [w, h] : {std::array<int, 2>{160, 120}, {1280, 720}, {1920, 1080}, {3840, 2160}}) {
    const OverlayLayout l = overlay_layout(w, h);
    EXPECT_GE(l.bar.x0, w / 2) << w << "x" << h;
    EXPECT_LE(l.bar.x1, w - 4);
    EXPECT_GE(l.bar.y0, 4);
    EXPECT_LT(l.bar.y1, h - 4);
    EXPECT_GT(l.bar.y1 - l.bar.y0, h / 3);
    EXPECT_GE(l.time_text.x0, 4);
    EXPECT_GE(l.time_text.y0, 4);
    EXPECT_LT(l.time_text.x1, l.bar.x0);
  }
  EXPECT_EQ(overlay_layout(1280, 720).scale, 2);
  EXPECT_EQ(overlay_layout(1920, 1080).scale, 3);
  const OverlayLayout l = overlay_layout(1280, 720);
  EXPECT_NEAR(overlay_bar_speed(l, l.bar.y1 - 1, 2.0f), 0.0f, 0.01f);
  EXPECT_NEAR(overlay_bar_speed(l, l.bar.y0, 2.0f), 2.0f, 0.01f);
}

TEST(Overlay, ColourBarFollowsTheColourMapAndTheTimeIsWritten) {
  constexpr int W = 640, H = 360;
  RENDERER_OR_SKIP(r, W, H);
  r->set_draw_container(false);
  const float vmax = 3.0f;
  const OverlayLayout l = overlay_layout(W, H);
  const int cx = (l.bar.x0 + l.bar.x1) / 2;

  // Without the overlay both regions are background: the checks below can fail.
  r->set_overlay(false);
  r->render({}, {}, RenderBox{}, 0.05f, vmax);
  EXPECT_EQ(count_non_background(*r, l.bar), 0);
  EXPECT_EQ(count_non_background(*r, l.time_text), 0);

  r->set_overlay(true);
  r->set_time(1.23);
  r->render({}, {}, RenderBox{}, 0.05f, vmax);
  const int rows = l.bar.y1 - l.bar.y0;
  EXPECT_EQ(count_non_background(*r, l.bar), (l.bar.x1 - l.bar.x0) * rows);
  std::array<float, 3> previous{};
  for (int k = 0; k <= 10; ++k) {
    const int y = l.bar.y1 - 1 - (rows - 1) * k / 10;
    const float v = overlay_bar_speed(l, y, vmax);
    const auto c = pixel(*r, cx, y);
    EXPECT_LT(distance(c, speed_colour(v, vmax)), 0.06f) << "row " << y << " (" << v << " m/s)";
    // The colour a quarter of the range away is clearly another.
    const float other = v < vmax / 2 ? v + vmax / 4 : v - vmax / 4;
    EXPECT_GT(distance(c, speed_colour(other, vmax)), 0.15f) << "row " << y;
    if (k > 0) {
      EXPECT_GT(distance(c, Rgb{previous[0], previous[1], previous[2]}), 0.02f) << "row " << y;
    }
    previous = c;
  }
  const auto bottom = pixel(*r, cx, l.bar.y1 - 1), top = pixel(*r, cx, l.bar.y0);
  EXPECT_GT(bottom[2], bottom[0]);  // blue at 0 m/s
  EXPECT_GT(top[0], top[2]);        // red at the top
  // Tick labels to the right of the bar.
  EXPECT_GT(count_non_background(*r, PixelRect{l.bar.x1, l.bar.y0 - 6, W - 1, l.bar.y1 + 6}), 40);

  // The time: text pixels, and another time draws other pixels.
  const int text = count_non_background(*r, l.time_text);
  EXPECT_GT(text, 30);
  EXPECT_LT(text, (l.time_text.x1 - l.time_text.x0) * (l.time_text.y1 - l.time_text.y0) / 2);
  const auto at_123 = region(*r, l.time_text);
  r->set_time(4.56);
  r->render({}, {}, RenderBox{}, 0.05f, vmax);
  EXPECT_NE(region(*r, l.time_text), at_123);
  // The middle of the frame stays background.
  EXPECT_TRUE(is_background(pixel(*r, W / 2, H / 2)));
}

TEST(Overlay, AsynchronousReadBackGivesTheSamePixels) {
  constexpr int W = 128, H = 96;
  RENDERER_OR_SKIP(r, W, H);
  const std::vector<Vec3> p = {{0.5f, 0.5f, 0.5f}};
  const RenderBox box{{0, 0, 0}, {1, 1, 1}};
  r->set_time(0.5);
  r->render(p, {1.0f}, box, 0.1f, 2.0f);
  std::vector<uint8_t> top_down = r->pixels();
  EXPECT_EQ(r->pending_read_backs(), 0);
  r->draw(p, {1.0f}, box, 0.1f, 2.0f);
  ASSERT_TRUE(r->start_read_back());
  r->draw(p, {0.0f}, box, 0.1f, 2.0f);  // a different frame into the second buffer
  ASSERT_TRUE(r->start_read_back());
  EXPECT_FALSE(r->start_read_back());  // both busy
  EXPECT_EQ(r->pending_read_backs(), 2);
  std::vector<uint8_t> a, b, none;
  ASSERT_TRUE(r->collect_read_back(a));
  ASSERT_TRUE(r->collect_read_back(b));
  EXPECT_FALSE(r->collect_read_back(none));
  ASSERT_EQ(a.size(), std::size_t(W) * H * 4);
  const std::size_t row = W * 4;
  for (int y = 0; y < H; ++y)  // a is bottom row first
    ASSERT_TRUE(std::equal(a.begin() + row * y, a.begin() + row * (y + 1), top_down.begin() + row * (H - 1 - y)))
        << "row " << y;
  EXPECT_NE(a, b);
}

// --- the PNG worker -------------------------------------------------------------------------

TEST(PngQueue, WritesEveryQueuedFrameCompletelyByFinish) {
  TempDir t;
  constexpr int W = 200, H = 150, N = 12;
  {
    PngQueue q(2);
    for (int k = 0; k < N; ++k) {
      auto px = std::make_shared<std::vector<uint8_t>>(std::size_t(W) * H * 4, static_cast<uint8_t>(10 * k));
      (*px)[0] = 255;  // the first pixel of the bottom row
      q.push(t / ("frame_" + std::to_string(k) + ".png"), px, W, H, true);
    }
    q.finish();
    EXPECT_EQ(q.written(), N);
    EXPECT_GT(q.encode_ms(), 0.0);
    q.finish();  // again: nothing more
  }
  for (int k = 0; k < N; ++k) {
    const std::string path = t / ("frame_" + std::to_string(k) + ".png");
    EXPECT_FALSE(fs::exists(path + ".partial"));
    int w = 0, h = 0, c = 0;
    unsigned char* d = stbi_load(path.c_str(), &w, &h, &c, 3);
    ASSERT_NE(d, nullptr) << path;
    EXPECT_EQ(w, W);
    EXPECT_EQ(h, H);
    EXPECT_EQ(d[3 * W * (H - 1)], 255);  // bottom_up: the buffer's first row is the image's last
    EXPECT_EQ(d[3 * (W * H - 1) + 1], 10 * k);
    stbi_image_free(d);
  }
}

TEST(PngQueue, AWriteErrorReachesTheCaller) {
  PngQueue q(2);
  auto px = std::make_shared<std::vector<uint8_t>>(16 * 16 * 4, 0);
  q.push("/nonexistent-dfpbf-dir/frame.png", px, 16, 16, false);
  EXPECT_THROW(q.finish(), RenderError);
}

// --- dfpbf run: frames and video ------------------------------------------------------------

TEST(VideoCli, RunWritesEveryFrameAndAnH264Video) {
  std::string why;
  if (!renderer_available(why)) GTEST_SKIP() << "no renderer: " << why;
  TempDir t;
  std::ofstream(t / "tiny.json") << tiny_scene(0.1);
  // Odd sizes: the video pads to even ones.
  const ShellResult r = shell(std::string(DFPBF_BINARY) + " run " + t / "tiny.json" +
                      " --backend cpu --quiet --fps 30 --width 97 --height 65 --out " + t / "out");
  ASSERT_EQ(r.code, 0) << r.output;
  // 0.1 s at 30 a second: t = 0, 1/30, 2/30, 3/30.
  const auto names = check_frames(t / "out/frames", 97, 65);
  EXPECT_EQ(names.size(), 4u) << r.output;
  std::ifstream js(t / "out/run.json");
  const auto summary = nlohmann::json::parse(js);
  EXPECT_EQ(summary.at("frames").get<long>(), 4);
  for (const char* k : {"mean_render_ms", "mean_readback_ms", "mean_encode_ms"})
    EXPECT_GT(summary.at(k).get<double>(), 0.0) << k;
  for (const char* phrase : {"ms render", "ms read-back", "ms PNG encode"})
    EXPECT_NE(r.output.find(phrase), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(t / "out/video.mp4.partial"));
  if (!on_path("ffmpeg") || !on_path("ffprobe")) {
    // Without ffmpeg the run goes through tools/make-video.py, which makes the video with
    // OpenCV where Python has it (the GPU machine) and none elsewhere.
    EXPECT_NE(r.output.find("ffmpeg was not found"), std::string::npos) << r.output;
    if (!on_path("ffmpeg")) {
      EXPECT_EQ(fs::exists(t / "out/video.mp4"), have_cv2() && cv2_writes_mp4()) << r.output;
    }
    GTEST_SKIP() << "ffmpeg/ffprobe not on the PATH: the video part is not checked";
  }
  ASSERT_TRUE(fs::exists(t / "out/video.mp4")) << r.output;
  EXPECT_EQ(summary.at("video").get<std::string>(), "video.mp4");
  EXPECT_NE(r.output.find("video: " + t / "out/video.mp4"), std::string::npos) << r.output;
  EXPECT_EQ(probe(t / "out/video.mp4"), "h264,98,66,yuv420p,4");
}

TEST(VideoCli, WithoutFfmpegTheRunSaysHowToMakeTheVideoLater) {
  std::string why;
  if (!renderer_available(why)) GTEST_SKIP() << "no renderer: " << why;
  TempDir t;
  std::ofstream(t / "tiny.json") << tiny_scene(0.05);
  const ShellResult r = shell("PATH=/nonexistent-dfpbf " + std::string(DFPBF_BINARY) + " run " + t / "tiny.json" +
                      " --backend cpu --quiet --fps 20 --width 64 --height 48 --out " + t / "out");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(check_frames(t / "out/frames", 64, 48).size(), 2u);
  EXPECT_FALSE(fs::exists(t / "out/video.mp4"));
  EXPECT_FALSE(fs::exists(t / "out/video.mp4.partial"));
  EXPECT_NE(r.output.find("ffmpeg was not found"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("tools/make-video.py " + t / "out/frames"), std::string::npos) << r.output;
}

// Without ffmpeg but with python3 (the GPU machine: OpenCV, no ffmpeg), `run` goes through
// tools/make-video.py and says which encoder made the video; where that Python has no cv2 it
// says why there is none and how to make it later, and leaves no partial file.
TEST(VideoCli, WithoutFfmpegRunUsesTheScriptAndNamesTheEncoder) {
  std::string why;
  if (!renderer_available(why)) GTEST_SKIP() << "no renderer: " << why;
  const std::string python = shell("python3 -c 'import sys; print(sys.executable)'").output;
  if (python.empty()) GTEST_SKIP() << "no python3";
  TempDir t;
  fs::create_directories(t / "bin");
  // A script that runs this python3 by its own path, not a link to it: a virtual environment's
  // python3 linked from elsewhere loses the environment (and its cv2), as on the GPU machine.
  {
    std::ofstream w(t / "bin/python3");
    w << "#!/bin/sh\nexec '" << python.substr(0, python.find('\n')) << "' \"$@\"\n";
  }
  fs::permissions(t / "bin/python3", fs::perms::owner_all);
  std::ofstream(t / "tiny.json") << tiny_scene(0.05);
  const ShellResult r = shell("PATH=" + t / "bin" + " " + std::string(DFPBF_BINARY) + " run " + t / "tiny.json" +
                              " --backend cpu --quiet --fps 20 --width 64 --height 48 --out " + t / "out");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("ffmpeg was not found"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(t / "out/video.mp4.log.partial"));
  EXPECT_FALSE(fs::exists(t / "out/video.partial.mp4"));
  std::ifstream js(t / "out/run.json");
  const auto summary = nlohmann::json::parse(js);
  if (have_cv2(t / "bin/python3") && cv2_writes_mp4(t / "bin/python3")) {
    ASSERT_TRUE(fs::exists(t / "out/video.mp4")) << r.output;
    EXPECT_EQ(summary.at("video").get<std::string>(), "video.mp4");
    EXPECT_NE(r.output.find("through OpenCV"), std::string::npos) << r.output;
  } else {
    EXPECT_FALSE(fs::exists(t / "out/video.mp4"));
    EXPECT_TRUE(summary.at("video").is_null());
    EXPECT_NE(r.output.find("tools/make-video.py made none"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("OpenCV"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("make it later with tools/make-video.py"), std::string::npos) << r.output;
  }
}

TEST(VideoCli, InterruptedRunLeavesOnlyCompleteFrames) {
  std::string why;
  if (!renderer_available(why)) GTEST_SKIP() << "no renderer: " << why;
  TempDir t;
  std::ofstream(t / "tiny.json") << tiny_scene(5.0);
  const std::string out = t / "out";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string scene = t / "tiny.json";
    execl(DFPBF_BINARY, DFPBF_BINARY, "run", scene.c_str(), "--backend", "cpu", "--quiet", "--fps", "100",
          "--width", "320", "--height", "240", "--out", out.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Interrupt once a few frames are on the disk.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!fs::exists(out + "/frames/frame_00003.png") && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  const auto names = check_frames(out + "/frames", 320, 240);
  EXPECT_GE(names.size(), 4u);
  EXPECT_FALSE(fs::exists(out + "/run.json"));
  EXPECT_FALSE(fs::exists(out + "/video.mp4"));
}

// --- tools/make-video.py --------------------------------------------------------------------

// n frames of 81 x 47 (odd both ways: the script pads to 82 x 48), frame_00000.png on, each a
// different red so that the encoder has change to encode.
void write_odd_sized_frames(const std::string& dir, int n) {
  constexpr int W = 81, H = 47;
  fs::create_directories(dir);
  for (int k = 0; k < n; ++k) {
    std::vector<uint8_t> px(std::size_t(W) * H * 4, 255);
    for (std::size_t i = 0; i < px.size(); i += 4) px[i] = static_cast<uint8_t>(40 * k);
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05d.png", k);
    write_png_rgba(dir + "/" + name, W, H, px, false);
  }
}

TEST(MakeVideoScript, MakesAVideoFromAFramesFolder) {
  const bool ffmpeg = on_path("ffmpeg"), cv2 = have_cv2();
  if (!ffmpeg && !cv2) GTEST_SKIP() << "neither ffmpeg (not on the PATH) nor Python's OpenCV (no cv2) is available";
  TempDir t;
  write_odd_sized_frames(t / "frames", 6);
  const ShellResult r = shell("python3 " DFPBF_SOURCE_DIR "/tools/make-video.py " + t / "frames" + " " + t / "v.mp4" +
                      " --fps 24");
  if (!ffmpeg && !cv2_writes_mp4()) {
    // Only an OpenCV without an MP4 encoder: the script must say so and leave nothing behind.
    EXPECT_NE(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("OpenCV could open no MP4 writer"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("apt-get install ffmpeg"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(t / "v.mp4"));
    EXPECT_FALSE(fs::exists(t / "v.partial.mp4"));
    return;
  }
  ASSERT_EQ(r.code, 0) << r.output;
  ASSERT_TRUE(fs::exists(t / "v.mp4"));
  EXPECT_FALSE(fs::exists(t / "v.partial.mp4"));
  EXPECT_GT(fs::file_size(t / "v.mp4"), 100u);
  if (ffmpeg) {
    EXPECT_NE(r.output.find("libx264"), std::string::npos) << r.output;
    if (on_path("ffprobe")) {
      EXPECT_EQ(probe(t / "v.mp4"), "h264,82,48,yuv420p,6");
    }
  } else {
    EXPECT_NE(r.output.find("OpenCV"), std::string::npos) << r.output;
  }
}

// The OpenCV branch on a machine that has ffmpeg too: ffmpeg is hidden from the PATH. Its
// partial file used to be v.mp4.partial, for which OpenCV (choosing the container by extension)
// opens no writer, so the branch failed wherever it ran; the video is read back and counted.
TEST(MakeVideoScript, MakesAVideoWithOpenCvWhenFfmpegIsNotOnThePath) {
  if (!have_cv2()) GTEST_SKIP() << "Python's OpenCV (cv2) is not installed";
  if (!cv2_writes_mp4()) GTEST_SKIP() << "this OpenCV opens no MP4 writer (checked on p.mp4)";
  TempDir t;
  write_odd_sized_frames(t / "frames", 5);
  const std::string python = shell("python3 -c 'import sys; print(sys.executable)'").output;
  ASSERT_FALSE(python.empty());
  const std::string py = python.substr(0, python.find('\n'));
  const ShellResult r = shell("PATH=/nonexistent-dfpbf " + py + " " DFPBF_SOURCE_DIR "/tools/make-video.py " +
                              t / "frames" + " " + t / "v.mp4" + " --fps 24");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("through OpenCV"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(t / "v.partial.mp4"));
  ASSERT_TRUE(fs::exists(t / "v.mp4"));
  // Decode it: every frame is there, at the padded size.
  const ShellResult back = shell(py + " -c \"import cv2, sys\n"
                                 "c = cv2.VideoCapture(sys.argv[1]); n = 0; size = None\n"
                                 "while True:\n"
                                 "    ok, f = c.read()\n"
                                 "    if not ok: break\n"
                                 "    n += 1; size = f.shape[:2]\n"
                                 "print('frames=%d size=%dx%d' % (n, size[1] if size else 0, size[0] if size else 0))\" " +
                                 t / "v.mp4");
  ASSERT_EQ(back.code, 0) << back.output;
  EXPECT_NE(back.output.find("frames=5 size=82x48"), std::string::npos) << back.output;
}

// An output folder that is not there, or an output that is a folder, is refused before any
// encoder runs (through OpenCV it used to read as "this OpenCV has no MP4 encoder").
TEST(MakeVideoScript, RefusesAnOutputItCannotWrite) {
  TempDir t;
  write_odd_sized_frames(t / "frames", 2);
  const std::string script = "python3 " DFPBF_SOURCE_DIR "/tools/make-video.py " + t / "frames" + " ";
  ShellResult r = shell(script + t / "missing/v.mp4");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("cannot write " + t / "missing/v.mp4"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("does not exist"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(t / "missing"));
  r = shell(script + t / "frames");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("is a folder"), std::string::npos) << r.output;
  EXPECT_EQ(std::distance(fs::directory_iterator(t / "frames"), fs::directory_iterator{}), 2);
}

TEST(MakeVideoScript, NamesBothToolsWhenNeitherIsThere) {
  if (have_cv2()) GTEST_SKIP() << "Python's OpenCV is installed: the script would use it";
  TempDir t;
  fs::create_directories(t / "frames");
  std::vector<uint8_t> px(8 * 8 * 4, 128);
  write_png_rgba(t / "frames/frame_00000.png", 8, 8, px, false);
  const std::string python = shell("python3 -c 'import sys; print(sys.executable)'").output;
  ASSERT_FALSE(python.empty());
  const ShellResult r = shell("PATH=/nonexistent-dfpbf " + python.substr(0, python.find('\n')) +
                      " " DFPBF_SOURCE_DIR "/tools/make-video.py " + t / "frames" + " " + t / "v.mp4");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("ffmpeg"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("OpenCV"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(t / "v.mp4"));
}

#endif
