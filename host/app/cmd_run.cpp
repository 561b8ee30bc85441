// dfpbf run: a scene from start to end, with metrics.csv, optional VTK files and run.json.
// Bad input fails before the output folder is touched; a failed or interrupted run leaves
// metrics.csv.partial and no run.json, so nothing looks finished that is not.
#include "app/commands.h"
#include "app/progress.h"
#include "engine/simulation.h"
#include "io/metrics_writer.h"
#include "io/output_dir.h"
#include "io/vtk_writer.h"
#include "scene/sampling.h"

#include <nlohmann/json.hpp>

#include <array>
#include <atomic>
#include <csignal>
#include <cstdio>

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

}  // namespace

int run_command(const RunOptions& o) {
  PreparedRun prepared = prepare_run(o.scene);
  const Scene& scene = prepared.scene;
  const InitialState& initial = prepared.initial;
  const std::string& backend_name = prepared.backend_name;
  const uint32_t boundary_count = prepared.boundary_count;
  Simulation& sim = *prepared.sim;
  const int vtk_every = o.vtk_every >= 0 ? o.vtk_every : scene.output.vtk_every;

  const std::string dir = o.out_dir.empty() ? "out/" + scene.name : o.out_dir;
  OutputDir out(dir);
  out.remove_stale();
  MetricsWriter metrics(out.path("metrics.csv"));

  std::printf("dfpbf run: scene '%s' (%s)\n", scene.name.c_str(), scene.source_path.c_str());
  std::printf("  %zu fluid + %u boundary particles, r = %g m, method %s (omega %g), dt %s %g s\n",
              initial.fluid_positions.size(), boundary_count, scene.particle_radius,
              to_string(scene.solver.method), scene.solver.omega, to_string(scene.time.mode), scene.time.dt);
  std::printf("  backend: %s\n  %s\n  output: %s\n", backend_name.c_str(), prepared.backend_note.c_str(), dir.c_str());
  std::fflush(stdout);

  g_interrupted = false;
  auto previous = std::signal(SIGINT, on_sigint);
  ProgressLine progress(!o.quiet, sim.planned_steps(), scene.time.duration);
  double ms_sum = 0.0;
  long density_it = 0, velocity_it = 0;
  try {
    if (vtk_every > 0) write_particles_vtk(sim.backend(), out.vtk_path(0));
    while (!sim.done()) {
      if (g_interrupted) {
        progress.finish();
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
      if (vtk_every > 0 && r.step % vtk_every == 0) write_particles_vtk(sim.backend(), out.vtk_path(r.step));
    }
  } catch (const SimulationError& e) {
    progress.finish();
    metrics.abandon(e.what());
    std::signal(SIGINT, previous);
    std::fprintf(stderr, "dfpbf run: simulation failed: %s\n  %s holds the steps before it; no run.json written\n",
                 e.what(), out.path("metrics.csv.partial").c_str());
    return kExitSimulation;
  }
  progress.finish();
  std::signal(SIGINT, previous);
  metrics.finish();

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
      {"complete", true}};
  out.write_summary(summary.dump(2) + "\n");
  std::printf("done: %ld steps, %.3f s simulated, %.2f ms a step, %.2f density + %.2f velocity iterations a step\n",
              steps, sim.time(), steps > 0 ? ms_sum / steps : 0.0,
              steps > 0 ? static_cast<double>(density_it) / steps : 0.0,
              steps > 0 ? static_cast<double>(velocity_it) / steps : 0.0);
  std::printf("  %s, %s\n", out.path("metrics.csv").c_str(), out.path("run.json").c_str());
  return kExitOk;
}

}  // namespace dfpbf::app
