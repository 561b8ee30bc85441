// dfpbf bench: the median time of each phase over many steps, after a warm-up, and a CSV row
// per phase; with --render (or --render-only) also the frame path's medians and frames a
// second. Speed is measured here, never asserted in tests.
#include "app/bench_frame_path.h"
#include "app/commands.h"
#include "engine/simulation.h"
#include "io/sample_statistics.h"
#include "scene/sampling.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

namespace dfpbf::app {

namespace {

// One CSV row: a name and its median and mean.
struct Row {
  std::string name;
  double median_ms, mean_ms;
};
Row row_of(const std::string& name, const std::vector<double>& values) { return {name, median(values), mean(values)}; }
}  // namespace

int bench_command(const BenchOptions& o) {
  PreparedRun prepared = prepare_run(o.scene);
  const Scene& scene = prepared.scene;
  const InitialState& initial = prepared.initial;
  const std::string& backend_name = prepared.backend_name;
  const uint32_t boundary_count = prepared.boundary_count;
  Simulation& sim = *prepared.sim;
  const bool time_steps = !o.render_only;
  const bool time_frames = o.render || o.render_only;
  const long steps = !time_steps ? 0 : sim.planned_steps() > 0 ? sim.planned_steps() : 50;

  std::printf("dfpbf bench: scene '%s', %zu fluid + %u boundary particles, method %s, backend %s\n",
              scene.name.c_str(), initial.fluid_positions.size(), boundary_count, scene.solver.method.c_str(),
              backend_name.c_str());
  for (const std::string& line : prepared.sampling_notes) std::printf("  %s\n", line.c_str());
  std::printf("  %s\n", describe_wind(scene.wind).c_str());
  if (time_steps) std::printf("  %d warm-up steps, then %ld timed steps\n", o.warmup, steps);
  if (time_frames)
    std::printf("  frame path: %d frames at %dx%d of the %s state\n", o.frames, o.width, o.height,
                time_steps ? "last" : "initial");
  std::fflush(stdout);

  std::vector<Row> rows;
  std::vector<double> density_it, velocity_it;
  if (time_steps) {
    try {
      for (int i = 0; i < o.warmup; ++i) sim.step();
    } catch (const SimulationError& e) {
      std::fprintf(stderr, "dfpbf bench: simulation failed during warm-up: %s\n", e.what());
      return kExitSimulation;
    }
    std::vector<std::vector<double>> phase(kPhaseCount);
    std::vector<double> total, density_per_it, divergence_per_it;
    try {
      for (long s = 0; s < steps; ++s) {
        const StepReport r = sim.step();
        for (int p = 0; p < kPhaseCount; ++p) phase[p].push_back(r.ms[p]);
        total.push_back(r.ms_total);
        density_it.push_back(r.density_iterations);
        velocity_it.push_back(r.velocity_iterations);
        density_per_it.push_back(r.ms[static_cast<int>(Phase::density)] / std::max(1, r.density_iterations));
        if (r.velocity_iterations > 0)
          divergence_per_it.push_back(r.ms[static_cast<int>(Phase::divergence)] / r.velocity_iterations);
      }
    } catch (const SimulationError& e) {
      std::fprintf(stderr, "dfpbf bench: simulation failed: %s\n", e.what());
      return kExitSimulation;
    }
    for (int p = 0; p < kPhaseCount; ++p) rows.push_back(row_of(phase_name(static_cast<Phase>(p)), phase[p]));
    rows.push_back(row_of("total", total));
    rows.push_back(row_of("density_per_iteration", density_per_it));
    rows.push_back(row_of("divergence_per_iteration", divergence_per_it));

    std::printf("%-26s %12s %12s\n", "phase", "median_ms", "mean_ms");
    for (const Row& r : rows) std::printf("%-26s %12.3f %12.3f\n", r.name.c_str(), r.median_ms, r.mean_ms);
    std::printf("iterations a step: density %.2f (median %.0f), velocity %.2f (median %.0f)\n", mean(density_it),
                median(density_it), mean(velocity_it), median(velocity_it));
    // The least an iteration can cost, on the grid of the last step.
    const double bare = sim.backend().time_bare_neighbour_pass(20);
    const double per_it = median(density_per_it);
    std::printf("bare neighbour pass: %.3f ms (one density iteration = %.2f bare passes)\n", bare,
                bare > 0 ? per_it / bare : 0.0);
    const std::size_t device_bytes = sim.backend().device_bytes();
    if (device_bytes > 0)
      std::printf("device memory: %.1f MiB, %.0f bytes per fluid particle\n", device_bytes / 1048576.0,
                  static_cast<double>(device_bytes) / initial.fluid_positions.size());
    const double per_particle =
        static_cast<double>(device_bytes) / std::max<std::size_t>(1, initial.fluid_positions.size());
    rows.push_back({"bare_neighbour_pass", bare, bare});
    rows.push_back({"device_bytes_per_fluid_particle", per_particle, per_particle});
    const double med_total = median(total);
    std::printf("fluid particles x steps per second: %.3g\n",
                med_total > 0 ? initial.fluid_positions.size() / (med_total * 1e-3) : 0.0);
  }

  if (time_frames) {
    const FramePathTiming f = time_frame_path(o, prepared);
    const FrameTimingSummary& m = f.medians;
    std::printf("renderer: %s\n  render device: %s\n  particles to GL: %s\n", f.renderer.c_str(), f.device_note.c_str(),
                f.sharing.c_str());
    std::printf("%-26s %12s\n", "frame path", "median_ms");
    std::printf("%-26s %12.3f\n%-26s %12.3f\n%-26s %12.3f\n%-26s %12.3f\n", "render_attributes", m.attributes_ms,
                "render_draw", m.render_ms, "render_readback", m.readback_ms, "render_png", m.encode_ms);
    std::printf("whole frame path (pipelined, PNGs on the workers): %.2f ms a frame, %.1f frames/s (%s)\n",
                f.wall_ms_per_frame, f.frames_per_s, f.frames_dir.c_str());
    rows.push_back({"render_attributes", m.attributes_ms, m.attributes_ms});
    rows.push_back({"render_draw", m.render_ms, m.mean_render_ms});
    rows.push_back({"render_readback", m.readback_ms, m.mean_readback_ms});
    rows.push_back({"render_png", m.encode_ms, m.mean_encode_ms});
    rows.push_back({"render_frame_path", f.wall_ms_per_frame, f.wall_ms_per_frame});
    rows.push_back({"render_frames_per_s", f.frames_per_s, f.frames_per_s});
  }

  std::string csv = o.csv_path;
  if (csv.empty()) {
    std::string tag = o.scene.backend == "auto" ? "auto" : o.scene.backend;
    csv = "out/bench/" + scene.name + "-" + tag + ".csv";
  }
  const std::filesystem::path csv_path(csv);
  if (csv_path.has_parent_path()) std::filesystem::create_directories(csv_path.parent_path());
  const std::string partial = csv + ".partial";
  // The backend's description holds commas ("cpu (OpenMP, 2 threads)"): keep the CSV plain.
  std::string csv_backend = backend_name;
  for (char& c : csv_backend) if (c == ',') c = ';';
  {
    std::ofstream f(partial);
    if (!f) throw std::runtime_error("cannot write " + partial);
    f << "scene,backend,method,fluid_particles,boundary_particles,steps,phase,median_ms,mean_ms,"
         "mean_density_iterations,mean_velocity_iterations\n";
    for (const Row& r : rows) {
      f << scene.name << ',' << csv_backend << ',' << scene.solver.method << ','
        << initial.fluid_positions.size() << ',' << boundary_count << ',' << steps << ',' << r.name << ','
        << r.median_ms << ',' << r.mean_ms << ',' << mean(density_it) << ',' << mean(velocity_it) << '\n';
    }
    if (!f) throw std::runtime_error("cannot write " + partial);
  }
  std::filesystem::rename(partial, csv);
  std::printf("wrote %s\n", csv.c_str());
  return kExitOk;
}

}  // namespace dfpbf::app
