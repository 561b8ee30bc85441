#include "app/frame_path.h"

#include "app/frame_output.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <utility>
#include <vector>

namespace dfpbf::app {

namespace {

// A run without frames: --no-frames, or a build without the renderer.
class NoFrames : public FrameObserver {
 public:
  explicit NoFrames(std::string note) : note_(std::move(note)) {}
  void open(const OutputDir&) override {}
  std::string note() const override { return note_; }
  FrameRunSummary summary() const override { return {}; }
  void on_step(Simulation&, const StepReport&) override {}

 private:
  std::string note_;
};

bool is_frame_file(const std::string& name) {
  return name.rfind("frame_", 0) == 0 && name.size() > 4 &&
         (name.compare(name.size() - 4, 4, ".png") == 0 || name.find(".png.partial") != std::string::npos);
}

// The frames o asks for, where it asks for some: rendered, or none in a build without the
// renderer (defined below, once a build).
std::unique_ptr<FrameObserver> start_frames(const RunOptions& o, const PreparedRun& prepared);

}  // namespace

std::unique_ptr<FrameObserver> make_frame_observer(const RunOptions& o, const PreparedRun& prepared) {
  if (!o.frames) return std::make_unique<NoFrames>("frames: off (--no-frames)");
  return start_frames(o, prepared);
}

void remove_stale_frames(const std::string& frames_dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(frames_dir, ec)) return;
  for (const auto& e : fs::directory_iterator(frames_dir, ec))
    if (is_frame_file(e.path().filename().string())) fs::remove(e.path(), ec);
}

#if defined(DFPBF_HAVE_RENDER)

namespace {

// Starts the renderer, or says what is missing.
std::unique_ptr<FrameOutput> start_frame_output(const FrameSettings& settings, const PreparedRun& prepared) {
  try {
    return std::make_unique<FrameOutput>(settings, prepared.scene, prepared.initial);
  } catch (const render::RenderError& e) {
    throw FramesUnavailable(e.what());
  }
}

// The frames of a run through FrameOutput.
class RenderedFrames : public FrameObserver {
 public:
  RenderedFrames(const FrameSettings& settings, const PreparedRun& prepared)
      : output_(start_frame_output(settings, prepared)), width_(settings.width), height_(settings.height) {}

  void open(const OutputDir& out) override {
    dir_ = out.path("frames");
    timings_path_ = out.path("frames.csv");
    output_->open(dir_);
  }
  std::string note() const override {
    char note[2048];
    std::snprintf(note, sizeof note,
                  "frames: %s/frame_NNNNN.png, %g a simulated second, %dx%d, %s\n"
                  "  renderer: %s\n  render device: %s",
                  dir_.c_str(), output_->fps(), width_, height_, look().c_str(),
                  output_->renderer_description().c_str(), output_->device_note().c_str());
    return note;
  }
  FrameRunSummary summary() const override { return summary_; }
  // The style, and the speed colours where the style shows them.
  std::string look() const {
    if (output_->style() == "water" && !output_->speed_tint()) return "water style";
    char s[128];
    std::snprintf(s, sizeof s, "%s, colours %.2f to %.2f m/s",
                  output_->style() == "water" ? "water style coloured by speed" : "particle style",
                  output_->speed_min(), output_->speed_max());
    return s;
  }

  void on_start(Simulation& sim) override {
    if (sim.bodies()) output_->set_body_poses(*sim.bodies());
    output_->catch_up(sim.backend(), sim.time(), sim.steps_done());
  }
  void on_step(Simulation& sim, const StepReport& r) override {
    output_->add_simulation_ms(r.ms_total);
    output_->advance_diffuse(sim.backend(), r.dt, r.step);
    if (sim.bodies()) output_->set_body_poses(*sim.bodies());
    output_->catch_up(sim.backend(), sim.time(), r.step);
  }
  // Every frame started is collected and written before the run counts as finished.
  void on_finish(Simulation&) override {
    output_->finish();
    write_frame_timings(timings_path_, output_->timings());
    summary_.frames = output_->frames();
    summary_.written = output_->written();
    summary_.fps = output_->fps();
    summary_.sharing = output_->sharing_note();
    summary_.style = output_->style();
    summary_.diffuse_most = output_->has_diffuse() ? output_->diffuse_most() : -1;
    summary_.diffuse_cap = output_->diffuse_cap();
    summary_.timings = summarise_frame_timings(output_->timings());
  }
  // A run that stops early keeps every frame it started, and their timings as
  // frames.csv.partial: like metrics.csv.partial, the rows of a run that did not finish.
  void on_failure(const RunOutcome&) noexcept override {
    try {
      output_->finish();
      write_frame_timings(timings_path_ + ".partial", output_->timings());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "dfpbf run: writing the last frames failed: %s\n", e.what());
    }
  }

 private:
  std::unique_ptr<FrameOutput> output_;
  int width_, height_;
  std::string dir_, timings_path_;
  FrameRunSummary summary_;
};

std::unique_ptr<FrameObserver> start_frames(const RunOptions& o, const PreparedRun& prepared) {
  FrameSettings fs;
  fs.width = o.width;
  fs.height = o.height;
  fs.fps = o.fps;
  fs.speed_max = o.speed_max;
  fs.style = o.style;
  fs.cuda_device = prepared.cuda_device;
  return std::make_unique<RenderedFrames>(fs, prepared);
}

}  // namespace

FramePathTiming time_frame_path(const BenchOptions& o, PreparedRun& prepared) {
  // The first frames compile shaders, allocate the buffers and register them with CUDA.
  constexpr int kWarmupFrames = 2;
  FrameSettings fs;
  fs.width = o.width;
  fs.height = o.height;
  fs.fps = 1.0;  // frame k at t = k: one frame a catch_up below
  fs.style = o.style;
  fs.cuda_device = prepared.cuda_device;
  FramePathTiming result;
  result.frames_dir = o.frames_dir.empty() ? "out/bench/" + prepared.scene.name + "-frames" : o.frames_dir;
  remove_stale_frames(result.frames_dir);
  const std::unique_ptr<FrameOutput> started = start_frame_output(fs, prepared);
  FrameOutput& out = *started;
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

#else  // a build without the renderer

namespace {

std::unique_ptr<FrameObserver> start_frames(const RunOptions&, const PreparedRun&) {
  std::fprintf(stderr, "dfpbf run: warning: this build has no renderer (DFPBF_RENDER), so no frames are written\n");
  return std::make_unique<NoFrames>("frames: not available in this build");
}

}  // namespace

FramePathTiming time_frame_path(const BenchOptions&, PreparedRun&) {
  throw std::runtime_error("--render: this build has no renderer (DFPBF_RENDER)");
}

#endif

}  // namespace dfpbf::app
