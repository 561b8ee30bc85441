// dfpbf run: a scene from start to end, with metrics.csv, optional VTK files and run.json.
// Bad input fails before the output folder is touched; a failed or interrupted run leaves
// metrics.csv.partial and no run.json, so nothing looks finished that is not.
#include "app/commands.h"
#include "app/progress.h"
#include "app/video.h"
#include "engine/simulation.h"
#include "io/metrics_writer.h"
#include "io/output_dir.h"
#include "io/vtk_writer.h"
#include "scene/sampling.h"

#if defined(DFPBF_HAVE_RENDER)
#include "render/frame_renderer.h"
#include "render/png_queue.h"
#endif

#include <nlohmann/json.hpp>

#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <deque>
#include <cstdio>
#include <filesystem>
#include <memory>

namespace dfpbf::app {

namespace {

std::atomic<bool> g_interrupted{false};
extern "C" void on_sigint(int) { g_interrupted = true; }

void write_particles_vtk(Backend& b, const std::string& path) {
  std::vector<Vec3> x, v;
  std::vector<uint32_t> id;
  std::vector<float> rho;
  b.download(x, v, id);
  b.download_densities(rho);
  std::vector<std::array<float, 3>> px(x.size()), pv(v.size());
  std::vector<int> ids(id.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    px[i] = {x[i].x, x[i].y, x[i].z};
    pv[i] = {v[i].x, v[i].y, v[i].z};
    ids[i] = static_cast<int>(id[i]);
  }
  write_vtk_particles(path, px, pv, rho, ids);
}

// Removes DIR/frames/frame_*.png of an earlier run, so that a shorter rerun cannot leave
// frames that look like its own.
void remove_stale_frames(const std::string& frames_dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(frames_dir, ec)) return;
  for (const auto& e : fs::directory_iterator(frames_dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("frame_", 0) == 0 &&
        (name.size() > 4 && (name.compare(name.size() - 4, 4, ".png") == 0 ||
                             name.find(".png.partial") != std::string::npos)))
      fs::remove(e.path(), ec);
  }
}

// Frames at a fixed rate in simulated time: frame k at t = k / fps, rendered after the step
// that reaches it (a step that passes several frame times renders its state for each). The
// frame path keeps the simulation off the disk: the draw is read back through two pixel-buffer
// objects in rotation (a frame is collected while the next one is drawn), and the PNGs are
// encoded and written on a worker thread (render::PngQueue, 3 frames deep). finish() collects
// and writes every frame started, also after Ctrl-C or a failed step.
class FrameOutput {
 public:
#if defined(DFPBF_HAVE_RENDER)
  FrameOutput(const RunOptions& o, const Scene& scene) : fps_(o.fps) {
    renderer_ = std::make_unique<render::FrameRenderer>(o.width, o.height);
    const auto& c = scene.container;
    box_.min = {static_cast<float>(c.min.x), static_cast<float>(c.min.y), static_cast<float>(c.min.z)};
    box_.max = {static_cast<float>(c.max.x), static_cast<float>(c.max.y), static_cast<float>(c.max.z)};
    radius_ = static_cast<float>(scene.particle_radius);
    const double g = std::sqrt(scene.gravity.x * scene.gravity.x + scene.gravity.y * scene.gravity.y +
                               scene.gravity.z * scene.gravity.z);
    const double automatic = std::sqrt(2.0 * std::max(g, 1e-3) * std::max(c.max.z - c.min.z, 1e-3));
    speed_max_ = static_cast<float>(o.speed_max > 0 ? o.speed_max : automatic);
  }
  ~FrameOutput() {
    try {
      finish();
    } catch (...) {
    }
  }
  std::string renderer_description() const { return renderer_->description(); }
  float speed_max() const { return speed_max_; }

  // Creates DIR/frames; call once the output folder exists.
  void open(const std::string& frames_dir) {
    dir_ = frames_dir;
    std::filesystem::create_directories(dir_);
    queue_ = std::make_unique<render::PngQueue>(3);
  }

  // Renders every frame whose time is at or before t.
  void catch_up(Backend& b, double t) {
    if (static_cast<double>(next_) > t * fps_ + 1e-6) return;
    b.download(x_, v_, id_);
    positions_.resize(x_.size());
    speed_.resize(x_.size());
    for (std::size_t i = 0; i < x_.size(); ++i) {
      positions_[i] = {x_[i].x, x_[i].y, x_[i].z};
      speed_[i] = std::sqrt(v_[i].x * v_[i].x + v_[i].y * v_[i].y + v_[i].z * v_[i].z);
    }
    std::vector<std::string> names;  // the frames this state stands for
    while (static_cast<double>(next_) <= t * fps_ + 1e-6) {
      char name[32];
      std::snprintf(name, sizeof name, "frame_%05ld.png", next_);
      names.push_back(dir_ + "/" + name);
      ++next_;
    }
    const auto t0 = clock::now();
    renderer_->set_time(t);
    renderer_->draw(positions_, speed_, box_, radius_, speed_max_);
    const auto t1 = clock::now();
    render_ms_ += ms(t0, t1);
    if (!renderer_->start_read_back()) {  // both buffers busy: cannot happen, collect() keeps one free
      collect_one();
      renderer_->start_read_back();
    }
    readback_ms_ += ms(t1, clock::now());
    pending_.push_back(std::move(names));
    // Two in rotation: collect the previous frame now that this one is on its way.
    while (renderer_->pending_read_backs() >= render::FrameRenderer::kReadBackSlots) collect_one();
  }

  // Collects every frame still in the read-back buffers and writes every queued PNG.
  void finish() {
    if (!queue_) return;
    while (!pending_.empty()) collect_one();
    queue_->finish();
    written_ = queue_->written();
    encode_ms_ = queue_->encode_ms();
    wait_ms_ = queue_->wait_ms();
  }
#endif
  long frames() const { return next_; }
  long written() const { return written_; }
  double mean_render_ms() const { return next_ > 0 ? render_ms_ / next_ : 0.0; }
  double mean_readback_ms() const { return next_ > 0 ? readback_ms_ / next_ : 0.0; }
  double mean_encode_ms() const { return written_ > 0 ? encode_ms_ / written_ : 0.0; }
  double mean_wait_ms() const { return next_ > 0 ? wait_ms_ / next_ : 0.0; }
  double fps() const { return fps_; }

 private:
#if defined(DFPBF_HAVE_RENDER)
  using clock = std::chrono::steady_clock;
  static double ms(clock::time_point a, clock::time_point b) {
    return std::chrono::duration<double, std::milli>(b - a).count();
  }
  void collect_one() {
    const auto t0 = clock::now();
    auto rgba = std::make_shared<std::vector<uint8_t>>();
    if (!renderer_->collect_read_back(*rgba)) return;
    readback_ms_ += ms(t0, clock::now());
    std::vector<std::string> names = std::move(pending_.front());
    pending_.pop_front();
    for (std::string& n : names) queue_->push(std::move(n), rgba, renderer_->width(), renderer_->height(), true);
  }
  std::unique_ptr<render::FrameRenderer> renderer_;
  std::unique_ptr<render::PngQueue> queue_;
  std::deque<std::vector<std::string>> pending_;
  render::RenderBox box_;
  float radius_ = 0.0f, speed_max_ = 1.0f;
  std::vector<Vec3> x_, v_;
  std::vector<uint32_t> id_;
  std::vector<render::Float3> positions_;
  std::vector<float> speed_;
#endif
  double fps_ = 30.0;
  std::string dir_;
  long next_ = 0, written_ = 0;
  double render_ms_ = 0.0, readback_ms_ = 0.0, encode_ms_ = 0.0, wait_ms_ = 0.0;
};

// Writes the frames still in flight (a run that stops early keeps every frame it started).
void finish_frames(FrameOutput* frames) {
#if defined(DFPBF_HAVE_RENDER)
  if (!frames) return;
  try {
    frames->finish();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dfpbf run: writing the last frames failed: %s\n", e.what());
  }
#else
  (void)frames;
#endif
}

}  // namespace

int run_command(const RunOptions& o) {
  PreparedRun prepared = prepare_run(o.scene);
  const Scene& scene = prepared.scene;
  const InitialState& initial = prepared.initial;
  const std::string& backend_name = prepared.backend_name;
  const uint32_t boundary_count = prepared.boundary_count;
  Simulation& sim = *prepared.sim;
  const int vtk_every = o.vtk_every >= 0 ? o.vtk_every : scene.output.vtk_every;

  // The renderer starts before the output folder is touched: if it cannot, nothing is written.
  std::unique_ptr<FrameOutput> frames;
  std::string frames_note = "frames: off (--no-frames)";
#if defined(DFPBF_HAVE_RENDER)
  if (o.frames) {
    try {
      frames = std::make_unique<FrameOutput>(o, scene);
    } catch (const render::RenderError& e) {
      std::fprintf(stderr, "dfpbf run: cannot render frames: %s\n  (--no-frames runs without them)\n", e.what());
      return kExitBadInput;
    }
  }
#else
  if (o.frames) {
    std::fprintf(stderr, "dfpbf run: warning: this build has no renderer (DFPBF_RENDER), so no frames are written\n");
    frames_note = "frames: not available in this build";
  }
#endif

  const std::string dir = o.out_dir.empty() ? "out/" + scene.name : o.out_dir;
  OutputDir out(dir);
  out.remove_stale();
  remove_stale_frames(out.path("frames"));
  for (const char* name : {"video.mp4", "video.mp4.partial"}) {
    std::error_code ec;
    std::filesystem::remove(out.path(name), ec);
  }
  MetricsWriter metrics(out.path("metrics.csv"));
#if defined(DFPBF_HAVE_RENDER)
  if (frames) {
    frames->open(out.path("frames"));
    char note[512];
    std::snprintf(note, sizeof note, "frames: %s/frame_NNNNN.png, %g a simulated second, %dx%d, colours 0 to %.2f m/s\n  renderer: %s",
                  out.path("frames").c_str(), o.fps, o.width, o.height, frames->speed_max(),
                  frames->renderer_description().c_str());
    frames_note = note;
  }
#endif

  std::printf("dfpbf run: scene '%s' (%s)\n", scene.name.c_str(), scene.source_path.c_str());
  std::printf("  %zu fluid + %u boundary particles, r = %g m, method %s (omega %g), dt %s %g s\n",
              initial.fluid_positions.size(), boundary_count, scene.particle_radius,
              to_string(scene.solver.method), scene.solver.omega, to_string(scene.time.mode), scene.time.dt);
  std::printf("  backend: %s\n  %s\n  output: %s\n  %s\n", backend_name.c_str(), prepared.backend_note.c_str(), dir.c_str(),
              frames_note.c_str());
  std::printf("  %s\n", describe_wind(scene.wind).c_str());
  std::fflush(stdout);

  g_interrupted = false;
  auto previous = std::signal(SIGINT, on_sigint);
  ProgressLine progress(!o.quiet, sim.planned_steps(), scene.time.duration);
  double ms_sum = 0.0;
  long density_it = 0, velocity_it = 0, windy_steps = 0;
  try {
    if (vtk_every > 0) write_particles_vtk(sim.backend(), out.vtk_path(0));
#if defined(DFPBF_HAVE_RENDER)
    if (frames) frames->catch_up(sim.backend(), sim.time());
#endif
    while (!sim.done()) {
      if (g_interrupted) {
        progress.finish();
        finish_frames(frames.get());
        metrics.abandon("interrupted");
        std::signal(SIGINT, previous);
        std::fprintf(stderr, "dfpbf run: interrupted after step %ld; %s holds the steps so far, no run.json written\n",
                     sim.steps_done(), out.path("metrics.csv.partial").c_str());
        return kExitInterrupted;
      }
      const StepReport r = sim.step();
      metrics.write(r);
      progress.update(r);
      ms_sum += r.ms_total;
      density_it += r.density_iterations;
      velocity_it += r.velocity_iterations;
      windy_steps += r.wind ? 1 : 0;
      if (vtk_every > 0 && r.step % vtk_every == 0) write_particles_vtk(sim.backend(), out.vtk_path(r.step));
#if defined(DFPBF_HAVE_RENDER)
      if (frames) frames->catch_up(sim.backend(), sim.time());
#endif
    }
  } catch (const SimulationError& e) {
    progress.finish();
    finish_frames(frames.get());
    metrics.abandon(e.what());
    std::signal(SIGINT, previous);
    std::fprintf(stderr, "dfpbf run: simulation failed: %s\n  %s holds the steps before it; no run.json written\n",
                 e.what(), out.path("metrics.csv.partial").c_str());
    return kExitSimulation;
  }
  progress.finish();
  // Every frame started is collected and written before the run counts as finished.
#if defined(DFPBF_HAVE_RENDER)
  if (frames) frames->finish();
#endif
  std::signal(SIGINT, previous);
  metrics.finish();

  std::string video_line;
  bool video_made = false;
  if (frames && frames->written() > 0) {
    const VideoResult v = make_video(out.path("frames"), out.path("video.mp4"), frames->fps());
    video_made = v.made;
    video_line = v.message;
  }

  const long steps = sim.steps_done();
  nlohmann::json summary = {
      {"scene", scene.name},
      {"scene_file", scene.source_path},
      {"backend", backend_name},
      {"method", to_string(scene.solver.method)},
      {"omega", scene.solver.omega},
      {"fluid_particles", initial.fluid_positions.size()},
      {"boundary_particles", boundary_count},
      {"steps", steps},
      {"simulated_time_s", sim.time()},
      {"mean_step_ms", steps > 0 ? ms_sum / steps : 0.0},
      {"mean_density_iterations", steps > 0 ? static_cast<double>(density_it) / steps : 0.0},
      {"mean_velocity_iterations", steps > 0 ? static_cast<double>(velocity_it) / steps : 0.0},
      {"frames", frames ? frames->frames() : 0},
      {"mean_render_ms", frames ? frames->mean_render_ms() : 0.0},
      {"mean_readback_ms", frames ? frames->mean_readback_ms() : 0.0},
      {"mean_encode_ms", frames ? frames->mean_encode_ms() : 0.0},
      {"mean_png_ms", frames ? frames->mean_encode_ms() : 0.0},
      {"mean_encode_wait_ms", frames ? frames->mean_wait_ms() : 0.0},
      {"video", video_made ? nlohmann::json("video.mp4") : nlohmann::json(nullptr)},
      // The seed actually used, so that a run seeded from the clock can be repeated.
      {"wind", {{"enabled", scene.wind.enabled},
                {"seed", scene.wind.seed},
                {"seed_from_clock", scene.wind.seed_from_clock},
                {"steps_with_wind", windy_steps}}},
      {"complete", true}};
  out.write_summary(summary.dump(2) + "\n");
  std::printf("done: %ld steps, %.3f s simulated, %.2f ms a step, %.2f density + %.2f velocity iterations a step\n",
              steps, sim.time(), steps > 0 ? ms_sum / steps : 0.0,
              steps > 0 ? static_cast<double>(density_it) / steps : 0.0,
              steps > 0 ? static_cast<double>(velocity_it) / steps : 0.0);
  std::printf("  %s, %s\n", out.path("metrics.csv").c_str(), out.path("run.json").c_str());
  if (frames)
    std::printf("  %ld frames in %s (a frame: %.1f ms render, %.1f ms read-back, %.1f ms PNG encode on the worker, "
                "%.1f ms waiting for it)\n",
                frames->frames(), out.path("frames").c_str(), frames->mean_render_ms(), frames->mean_readback_ms(),
                frames->mean_encode_ms(), frames->mean_wait_ms());
  if (!video_line.empty()) std::printf("  %s\n", video_line.c_str());
  return kExitOk;
}

}  // namespace dfpbf::app
