#include "app/bench_frame_path.h"

#include "app/frame_output.h"

#include <chrono>
#include <filesystem>
#include <stdexcept>

namespace dfpbf::app {

#if defined(DFPBF_HAVE_RENDER)

FramePathTiming time_frame_path(const BenchOptions& o, PreparedRun& prepared) {
  // The first frames compile shaders, allocate the buffers and register them with CUDA.
  constexpr int kWarmupFrames = 2;
  FrameSettings fs;
  fs.width = o.width;
  fs.height = o.height;
  fs.fps = 1.0;  // frame k at t = k: one frame a catch_up below
  fs.cuda_device = prepared.cuda_device;
  FramePathTiming result;
  result.frames_dir = o.frames_dir.empty() ? "out/bench/" + prepared.scene.name + "-frames" : o.frames_dir;
  {
    namespace fs_ = std::filesystem;
    std::error_code ec;
    if (fs_::is_directory(result.frames_dir, ec))
      for (const auto& e : fs_::directory_iterator(result.frames_dir, ec))
        if (e.path().filename().string().rfind("frame_", 0) == 0) fs_::remove(e.path(), ec);
  }
  FrameOutput out(fs, prepared.scene, prepared.initial);
  out.open(result.frames_dir);
  out.hold_overlay_time(prepared.sim->time());
  Backend& b = prepared.sim->backend();
  const long step = prepared.sim->steps_done();
  using clock = std::chrono::steady_clock;
  for (int k = 0; k < kWarmupFrames; ++k) out.catch_up(b, k, step);
  const auto t0 = clock::now();
  for (int k = kWarmupFrames; k < kWarmupFrames + o.frames; ++k) out.catch_up(b, k, step);
  out.finish();
  const double wall = std::chrono::duration<double, std::milli>(clock::now() - t0).count();
  std::vector<FrameTiming> timed(out.timings().begin() + kWarmupFrames, out.timings().end());
  result.medians = summarise_frame_timings(timed);
  result.wall_ms_per_frame = wall / o.frames;
  result.frames_per_s = wall > 0 ? o.frames / (wall * 1e-3) : 0.0;
  result.renderer = out.renderer_description();
  result.device_note = out.device_note();
  result.sharing = out.sharing_note();
  return result;
}

#else

FramePathTiming time_frame_path(const BenchOptions&, PreparedRun&) {
  throw std::runtime_error("--render: this build has no renderer (DFPBF_RENDER)");
}

#endif

}  // namespace dfpbf::app
