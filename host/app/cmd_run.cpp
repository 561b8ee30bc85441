// dfpbf run: a scene from start to end, with metrics.csv, optional VTK files and run.json.
// Bad input fails before the output folder is touched; a failed or interrupted run leaves
// metrics.csv.partial and no run.json, so nothing looks finished that is not.
//
// The run is a RunLoop (run_loop.h) with an observer for each output: metrics.csv, the totals
// run.json reports, the VTK files, the frames (frame_path.h) and the progress line.
#include "app/commands.h"
#include "app/frame_path.h"
#include "app/run_header.h"
#include "app/run_loop.h"
#include "app/bodies_observer.h"
#include "app/run_observers.h"
#include "app/video.h"
#include "io/output_dir.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <memory>

namespace dfpbf::app {

namespace {

// Removes what an earlier run in this folder left, so that a rerun that fails or is shorter
// cannot leave results that look like its own.
void clear_earlier_run(OutputDir& out) {
  out.remove_stale();
  remove_stale_frames(out.path("frames"));
  for (const char* name : {"video.mp4", "video.mp4.partial", "frames.csv", "frames.csv.partial", "bodies.csv",
                           "bodies.csv.partial"}) {
    std::error_code ec;
    std::filesystem::remove(out.path(name), ec);
  }
}

// ", Chebyshev rho 0.95" where the density solver is accelerated, so that a log says which solver ran.
std::string acceleration_note(const SolverSettings& s) {
  if (s.acceleration != "chebyshev") return "";
  return format(", Chebyshev rho %g after %d iterations", s.chebyshev_rho, s.chebyshev_delay);
}

void print_header(const PreparedRun& prepared, const OutputDir& out, const FrameObserver& frames) {
  const Scene& scene = prepared.scene;
  RunHeader h;
  h.top = {format("dfpbf run: scene '%s' (%s)", scene.name.c_str(), scene.source_path.c_str()),
           format("  %zu fluid + %u boundary particles, r = %g m, method %s (omega %g%s), dt %s %g s",
                  prepared.initial.fluid_positions.size(), prepared.boundary_count, scene.particle_radius,
                  scene.solver.method.c_str(), scene.solver.omega, acceleration_note(scene.solver).c_str(),
                  to_string(scene.time.mode), scene.time.dt)};
  h.middle = {"backend: " + prepared.backend_name, prepared.backend_note, "output: " + out.dir(), frames.note()};
  print_run_header(prepared, h);
}

// The exit code of a run that stopped early, and what it says about it.
int report_stopped_run(const RunOutcome& end, const OutputDir& out) {
  const std::string partial = out.path("metrics.csv.partial");
  if (end.end == RunEnd::interrupted) {
    std::fprintf(stderr, "dfpbf run: interrupted after step %ld; %s holds the steps so far, no run.json written\n",
                 end.steps_done, partial.c_str());
    return kExitInterrupted;
  }
  std::fprintf(stderr, "dfpbf run: simulation failed: %s\n  %s holds the steps before it; no run.json written\n",
               end.reason.c_str(), partial.c_str());
  return kExitSimulation;
}

nlohmann::json run_summary(const PreparedRun& prepared, const StepTotals& t, const FrameRunSummary& f,
                           bool video_made) {
  const Scene& scene = prepared.scene;
  const Simulation& sim = *prepared.sim;
  const FrameTimingSummary& fm = f.timings;
  using nlohmann::json;
  return {{"scene", scene.name},
          {"scene_file", scene.source_path},
          {"backend", prepared.backend_name},
          {"method", scene.solver.method},
          {"omega", scene.solver.omega},
          {"fluid_particles", prepared.initial.fluid_positions.size()},
          {"boundary_particles", prepared.boundary_count},
          {"steps", sim.steps_done()},
          {"simulated_time_s", sim.time()},
          {"mean_step_ms", t.mean_ms()},
          {"mean_density_iterations", t.mean_density_iterations()},
          {"mean_velocity_iterations", t.mean_velocity_iterations()},
          // docs/physics.md, "A step that cannot explode": how often each safeguard acted.
          {"steps_split_into_substeps", t.split_steps},
          {"steps_with_capped_density_solve", t.capped_steps},
          {"bounded_corrections", t.bounded_corrections},
          {"frames", f.frames},
          {"frame_timings", f.frames > 0 ? json("frames.csv") : json(nullptr)},
          {"frame_style", f.style.empty() ? json(nullptr) : json(f.style)},
          {"most_diffuse_particles", f.diffuse_most >= 0 ? json(f.diffuse_most) : json(nullptr)},
          {"median_frame_sim_ms", fm.sim_ms},
          {"median_attributes_ms", fm.attributes_ms},
          {"median_render_ms", fm.render_ms},
          {"median_readback_ms", fm.readback_ms},
          {"median_encode_ms", fm.encode_ms},
          {"mean_render_ms", fm.mean_render_ms},
          {"mean_readback_ms", fm.mean_readback_ms},
          {"mean_encode_ms", fm.mean_encode_ms},
          {"particles_to_gl", f.sharing.empty() ? json(nullptr) : json(f.sharing)},
          {"video", video_made ? json("video.mp4") : json(nullptr)},
          // The seed actually used, so that a run seeded from the clock can be repeated.
          {"wind", {{"enabled", scene.wind.enabled},
                    {"seed", scene.wind.seed},
                    {"seed_from_clock", scene.wind.seed_from_clock},
                    {"steps_with_wind", t.windy_steps}}},
          {"complete", true}};
}

void print_done(const Simulation& sim, const StepTotals& t, const FrameRunSummary& f, const OutputDir& out,
                const std::string& video_line) {
  std::printf("done: %ld steps, %.3f s simulated, %.2f ms a step, %.2f density + %.2f velocity iterations a step\n",
              sim.steps_done(), sim.time(), t.mean_ms(), t.mean_density_iterations(), t.mean_velocity_iterations());
  if (t.split_steps > 0 || t.capped_steps > 0 || t.bounded_corrections > 0)
    std::printf("  safeguards: %ld steps split into sub-steps, %ld with a density solve at its cap above eta, "
                "%ld corrections shortened by the trust region\n",
                t.split_steps, t.capped_steps, t.bounded_corrections);
  std::printf("  %s, %s\n", out.path("metrics.csv").c_str(), out.path("run.json").c_str());
  if (f.frames > 0) {
    const FrameTimingSummary& fm = f.timings;
    std::printf("  %ld frames in %s, timings in %s; medians a frame: %.1f ms simulation, %.2f ms particles to GL, "
                "%.2f ms render, %.2f ms read-back, %.1f ms PNG encode (on the workers)\n",
                f.frames, out.path("frames").c_str(), out.path("frames.csv").c_str(), fm.sim_ms, fm.attributes_ms,
                fm.render_ms, fm.readback_ms, fm.encode_ms);
    std::printf("  particles to GL: %s\n", f.sharing.c_str());
    if (f.diffuse_most >= 0)
      std::printf("  spray, foam and bubbles: at most %ld particles at once in the frames (cap %ld, "
                  "render.foam_max_particles)\n",
                  f.diffuse_most, f.diffuse_cap);
  }
  if (!video_line.empty()) std::printf("  %s\n", video_line.c_str());
}

}  // namespace

int run_command(const RunOptions& o) {
  PreparedRun prepared = prepare_run(o.scene);
  const Scene& scene = prepared.scene;
  Simulation& sim = *prepared.sim;

  // The renderer starts before the output folder is touched: if it cannot, nothing is written.
  std::unique_ptr<FrameObserver> frames;
  try {
    frames = make_frame_observer(o, prepared);
  } catch (const FramesUnavailable& e) {
    std::fprintf(stderr, "dfpbf run: cannot render frames: %s\n  (--no-frames runs without them)\n", e.what());
    return kExitBadInput;
  }

  OutputDir out(o.out_dir.empty() ? "out/" + scene.name : o.out_dir);
  clear_earlier_run(out);
  MetricsObserver metrics(out.path("metrics.csv"));
  frames->open(out);
  print_header(prepared, out, *frames);

  TotalsObserver totals;
  VtkObserver vtk(out, o.vtk_every >= 0 ? o.vtk_every : scene.output.vtk_every);
  ProgressObserver progress(!o.quiet, sim.planned_steps(), scene.time.duration);
  // Closed in the reverse order: the progress line ends first, metrics.csv is renamed last.
  RunLoop loop{&metrics, &totals, &vtk, frames.get(), &progress};
  // bodies.csv where the scene has bodies that move (docs/physics.md, "Rigid bodies").
  std::unique_ptr<BodiesObserver> bodies;
  if (scene.has_dynamic_bodies()) {
    bodies = std::make_unique<BodiesObserver>(out.path("bodies.csv"));
    loop.add(*bodies);
  }
  RunLoopOptions until_the_end;
  until_the_end.stop_on_interrupt = true;
  const RunOutcome end = loop.run(sim, until_the_end);
  if (end.end != RunEnd::finished) return report_stopped_run(end, out);

  const FrameRunSummary f = frames->summary();
  VideoResult video;
  if (f.written > 0) video = make_video(out.path("frames"), out.path("video.mp4"), f.fps);
  out.write_summary(run_summary(prepared, totals.totals(), f, video.made).dump(2) + "\n");
  print_done(sim, totals.totals(), f, out, video.message);
  return kExitOk;
}

}  // namespace dfpbf::app
