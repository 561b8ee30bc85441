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

#include "app/frame_output.h"
#include "io/frame_timings.h"

#include <nlohmann/json.hpp>

#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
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

#if !defined(DFPBF_HAVE_RENDER)
class FrameOutput {};  // a build without the renderer has none
#endif

// Writes the frames still in flight (a run that stops early keeps every frame it started), and
// their timings as frames.csv.partial: like metrics.csv.partial, the rows of a run that did not
// finish.
void finish_frames(FrameOutput* frames, const OutputDir& out) {
#if defined(DFPBF_HAVE_RENDER)
  if (!frames) return;
  try {
    frames->finish();
    write_frame_timings(out.path("frames.csv.partial"), frames->timings());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dfpbf run: writing the last frames failed: %s\n", e.what());
  }
#else
  (void)frames;
  (void)out;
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
      FrameSettings fs;
      fs.width = o.width;
      fs.height = o.height;
      fs.fps = o.fps;
      fs.speed_max = o.speed_max;
      fs.cuda_device = prepared.cuda_device;
      frames = std::make_unique<FrameOutput>(fs, scene, initial);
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
  for (const char* name : {"video.mp4", "video.mp4.partial", "frames.csv", "frames.csv.partial"}) {
    std::error_code ec;
    std::filesystem::remove(out.path(name), ec);
  }
  MetricsWriter metrics(out.path("metrics.csv"));
#if defined(DFPBF_HAVE_RENDER)
  if (frames) {
    frames->open(out.path("frames"));
    char note[2048];
    std::snprintf(note, sizeof note,
                  "frames: %s/frame_NNNNN.png, %g a simulated second, %dx%d, colours %.2f to %.2f m/s\n"
                  "  renderer: %s\n  render device: %s",
                  out.path("frames").c_str(), frames->fps(), o.width, o.height, frames->speed_min(),
                  frames->speed_max(), frames->renderer_description().c_str(), frames->device_note().c_str());
    frames_note = note;
  }
#endif

  std::printf("dfpbf run: scene '%s' (%s)\n", scene.name.c_str(), scene.source_path.c_str());
  std::printf("  %zu fluid + %u boundary particles, r = %g m, method %s (omega %g), dt %s %g s\n",
              initial.fluid_positions.size(), boundary_count, scene.particle_radius,
              scene.solver.method.c_str(), scene.solver.omega, to_string(scene.time.mode), scene.time.dt);
  for (const std::string& line : prepared.sampling_notes) std::printf("  %s\n", line.c_str());
  std::printf("  backend: %s\n  %s\n  output: %s\n  %s\n", backend_name.c_str(), prepared.backend_note.c_str(), dir.c_str(),
              frames_note.c_str());
  std::printf("  %s\n", describe_wind(scene.wind).c_str());
  std::fflush(stdout);

  g_interrupted = false;
  auto previous = std::signal(SIGINT, on_sigint);
  ProgressLine progress(!o.quiet, sim.planned_steps(), scene.time.duration);
  double ms_sum = 0.0;
  long density_it = 0, velocity_it = 0, windy_steps = 0;
  long split_steps = 0, capped_steps = 0, bounded = 0;
  bool bound_noted = false;
  try {
    if (vtk_every > 0) write_particles_vtk(sim.backend(), out.vtk_path(0));
#if defined(DFPBF_HAVE_RENDER)
    if (frames) frames->catch_up(sim.backend(), sim.time(), sim.steps_done());
#endif
    while (!sim.done()) {
      if (g_interrupted) {
        progress.finish();
        finish_frames(frames.get(), out);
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
      split_steps += r.substeps > 1 ? 1 : 0;
      capped_steps += r.density_capped ? 1 : 0;
      bounded += r.bounded_corrections;
      if (!bound_noted && sim.first_bound()) {
        bound_noted = true;
        progress.note("note: " + describe_first_bound(sim));
      }
      if (vtk_every > 0 && r.step % vtk_every == 0) write_particles_vtk(sim.backend(), out.vtk_path(r.step));
#if defined(DFPBF_HAVE_RENDER)
      if (frames) {
        frames->add_simulation_ms(r.ms_total);
        frames->catch_up(sim.backend(), sim.time(), r.step);
      }
#endif
    }
  } catch (const SimulationError& e) {
    progress.finish();
    finish_frames(frames.get(), out);
    metrics.abandon(e.what());
    std::signal(SIGINT, previous);
    std::fprintf(stderr, "dfpbf run: simulation failed: %s\n  %s holds the steps before it; no run.json written\n",
                 e.what(), out.path("metrics.csv.partial").c_str());
    return kExitSimulation;
  }
  progress.finish();
  // Every frame started is collected and written before the run counts as finished.
  FrameTimingSummary fm;
  long frame_count = 0, frames_written = 0;
  double frame_fps = 0.0;
  std::string sharing;
#if defined(DFPBF_HAVE_RENDER)
  if (frames) {
    frames->finish();
    write_frame_timings(out.path("frames.csv"), frames->timings());
    fm = summarise_frame_timings(frames->timings());
    frame_count = frames->frames();
    frames_written = frames->written();
    frame_fps = frames->fps();
    sharing = frames->sharing_note();
  }
#endif
  std::signal(SIGINT, previous);
  metrics.finish();

  std::string video_line;
  bool video_made = false;
  if (frames_written > 0) {
    const VideoResult v = make_video(out.path("frames"), out.path("video.mp4"), frame_fps);
    video_made = v.made;
    video_line = v.message;
  }

  const long steps = sim.steps_done();
  nlohmann::json summary = {
      {"scene", scene.name},
      {"scene_file", scene.source_path},
      {"backend", backend_name},
      {"method", scene.solver.method},
      {"omega", scene.solver.omega},
      {"fluid_particles", initial.fluid_positions.size()},
      {"boundary_particles", boundary_count},
      {"steps", steps},
      {"simulated_time_s", sim.time()},
      {"mean_step_ms", steps > 0 ? ms_sum / steps : 0.0},
      {"mean_density_iterations", steps > 0 ? static_cast<double>(density_it) / steps : 0.0},
      {"mean_velocity_iterations", steps > 0 ? static_cast<double>(velocity_it) / steps : 0.0},
      // docs/physics.md, "A step that cannot explode": how often each safeguard acted.
      {"steps_split_into_substeps", split_steps},
      {"steps_with_capped_density_solve", capped_steps},
      {"bounded_corrections", bounded},
      {"frames", frame_count},
      {"frame_timings", frame_count > 0 ? nlohmann::json("frames.csv") : nlohmann::json(nullptr)},
      {"median_frame_sim_ms", fm.sim_ms},
      {"median_attributes_ms", fm.attributes_ms},
      {"median_render_ms", fm.render_ms},
      {"median_readback_ms", fm.readback_ms},
      {"median_encode_ms", fm.encode_ms},
      {"mean_render_ms", fm.mean_render_ms},
      {"mean_readback_ms", fm.mean_readback_ms},
      {"mean_encode_ms", fm.mean_encode_ms},
      {"particles_to_gl", sharing.empty() ? nlohmann::json(nullptr) : nlohmann::json(sharing)},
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
  if (split_steps > 0 || capped_steps > 0 || bounded > 0)
    std::printf("  safeguards: %ld steps split into sub-steps, %ld with a density solve at its cap above eta, "
                "%ld corrections shortened by the trust region\n",
                split_steps, capped_steps, bounded);
  std::printf("  %s, %s\n", out.path("metrics.csv").c_str(), out.path("run.json").c_str());
  if (frame_count > 0) {
    std::printf("  %ld frames in %s, timings in %s; medians a frame: %.1f ms simulation, %.2f ms particles to GL, "
                "%.2f ms render, %.2f ms read-back, %.1f ms PNG encode (on the workers)\n",
                frame_count, out.path("frames").c_str(), out.path("frames.csv").c_str(), fm.sim_ms, fm.attributes_ms,
                fm.render_ms, fm.readback_ms, fm.encode_ms);
    std::printf("  particles to GL: %s\n", sharing.c_str());
  }
  if (!video_line.empty()) std::printf("  %s\n", video_line.c_str());
  return kExitOk;
}

}  // namespace dfpbf::app
