// dfpbf bench: the median time of each phase over many steps, after a warm-up, and a CSV row
// per phase; with --render (or --render-only) also the frame path's medians and frames a
// second. Speed is measured here, never asserted in tests. The steps go through the RunLoop of
// `dfpbf run` (run_loop.h), with an observer that keeps each step's times.
#include "app/commands.h"
#include "app/frame_path.h"
#include "app/run_header.h"
#include "app/run_loop.h"
#include "engine/simulation.h"
#include "io/sample_statistics.h"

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

// The times and iterations of every timed step.
class StepSamples : public RunObserver {
 public:
  StepSamples() : phase(kPhaseCount) {}
  void on_step(Simulation&, const StepReport& r) override {
    for (int p = 0; p < kPhaseCount; ++p) phase[p].push_back(r.ms[p]);
    total.push_back(r.ms_total);
    density_it.push_back(r.density_iterations);
    velocity_it.push_back(r.velocity_iterations);
    density_per_it.push_back(r.ms[static_cast<int>(Phase::density)] / std::max(1, r.density_iterations));
    if (r.velocity_iterations > 0)
      divergence_per_it.push_back(r.ms[static_cast<int>(Phase::divergence)] / r.velocity_iterations);
  }

  std::vector<std::vector<double>> phase;
  std::vector<double> total, density_it, velocity_it, density_per_it, divergence_per_it;
};

void print_header(const BenchOptions& o, const PreparedRun& prepared, long steps) {
  const Scene& scene = prepared.scene;
  const bool time_steps = !o.render_only;
  RunHeader h;
  h.top = {format("dfpbf bench: scene '%s', %zu fluid + %u boundary particles, method %s, backend %s",
                  scene.name.c_str(), prepared.initial.fluid_positions.size(), prepared.boundary_count,
                  scene.solver.method.c_str(), prepared.backend_name.c_str())};
  if (time_steps) h.bottom.push_back(format("%d warm-up steps, then %ld timed steps", o.warmup, steps));
  if (o.render || o.render_only)
    h.bottom.push_back(format("frame path: %d frames at %dx%d of the %s state", o.frames, o.width, o.height,
                              time_steps ? "last" : "initial"));
  print_run_header(prepared, h);
}

// The warm-up steps, then `steps` timed ones into samples; false (having said why) when a step failed.
bool run_steps(Simulation& sim, int warmup, long steps, StepSamples& samples) {
  RunLoopOptions warm;
  warm.steps = warmup;
  const RunOutcome w = RunLoop{}.run(sim, warm);
  if (w.end == RunEnd::simulation_failed) {
    std::fprintf(stderr, "dfpbf bench: simulation failed during warm-up: %s\n", w.reason.c_str());
    return false;
  }
  sim.backend().take_kernel_times();  // the warm-up's go
  RunLoopOptions timed;
  timed.steps = steps;
  const RunOutcome t = RunLoop{&samples}.run(sim, timed);
  if (t.end == RunEnd::simulation_failed) {
    std::fprintf(stderr, "dfpbf bench: simulation failed: %s\n", t.reason.c_str());
    return false;
  }
  return true;
}

// Where the backend timed its kernels (DFPBF_CUDA_KERNEL_TIMES=1): each one's launches and ms a
// timed step, the dearest first, as rows kernel_NAME (median and mean both the mean a step).
void add_kernel_rows(std::vector<KernelTime> times, std::size_t steps, double step_ms, std::vector<Row>& rows) {
  if (times.empty() || steps == 0) return;
  std::stable_sort(times.begin(), times.end(), [](const KernelTime& a, const KernelTime& b) { return a.ms > b.ms; });
  const double per_step = 1.0 / static_cast<double>(steps);
  double sum = 0.0;
  std::printf("%-26s %12s %12s %10s\n", "kernel (timed one by one)", "launches", "ms_a_step", "of_step");
  for (const KernelTime& k : times) {
    const double ms = k.ms * per_step;
    sum += ms;
    std::printf("%-26s %12.1f %12.4f %9.1f%%\n", k.name.c_str(), k.launches * per_step, ms,
                step_ms > 0 ? 100.0 * ms / step_ms : 0.0);
    rows.push_back({"kernel_" + k.name, ms, ms});
  }
  std::printf("%-26s %12s %12.4f %9.1f%%  (the rest: host waits, copies, untimed launches)\n", "all timed kernels", "",
              sum, step_ms > 0 ? 100.0 * sum / step_ms : 0.0);
}

// The rows of the timed steps, printed as a table with the bare neighbour pass and the memory.
void add_step_rows(const StepSamples& s, const PreparedRun& prepared, std::vector<Row>& rows) {
  const std::size_t first = rows.size();
  for (int p = 0; p < kPhaseCount; ++p) rows.push_back(row_of(phase_name(static_cast<Phase>(p)), s.phase[p]));
  rows.push_back(row_of("total", s.total));
  rows.push_back(row_of("density_per_iteration", s.density_per_it));
  rows.push_back(row_of("divergence_per_iteration", s.divergence_per_it));

  std::printf("%-26s %12s %12s\n", "phase", "median_ms", "mean_ms");
  for (auto r = rows.begin() + first; r != rows.end(); ++r)
    std::printf("%-26s %12.3f %12.3f\n", r->name.c_str(), r->median_ms, r->mean_ms);
  std::printf("iterations a step: density %.2f (median %.0f), velocity %.2f (median %.0f)\n", mean(s.density_it),
              median(s.density_it), mean(s.velocity_it), median(s.velocity_it));
  Backend& backend = prepared.sim->backend();
  add_kernel_rows(backend.take_kernel_times(), s.total.size(), mean(s.total), rows);
  // The least an iteration can cost, on the grid of the last step.
  const std::size_t fluid = prepared.initial.fluid_positions.size();
  const double bare = backend.time_bare_neighbour_pass(20);
  const double per_it = median(s.density_per_it);
  std::printf("bare neighbour pass: %.3f ms (one density iteration = %.2f bare passes)\n", bare,
              bare > 0 ? per_it / bare : 0.0);
  const std::size_t device_bytes = backend.device_bytes();
  if (device_bytes > 0)
    std::printf("device memory: %.1f MiB, %.0f bytes per fluid particle\n", device_bytes / 1048576.0,
                static_cast<double>(device_bytes) / fluid);
  const double per_particle = static_cast<double>(device_bytes) / std::max<std::size_t>(1, fluid);
  rows.push_back({"bare_neighbour_pass", bare, bare});
  rows.push_back({"device_bytes_per_fluid_particle", per_particle, per_particle});
  const double med_total = median(s.total);
  std::printf("fluid particles x steps per second: %.3g\n", med_total > 0 ? fluid / (med_total * 1e-3) : 0.0);
}

// The rows of the frame path, printed.
void add_frame_rows(const FramePathTiming& f, std::vector<Row>& rows) {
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

// The CSV (through CSV.partial and a rename); returns its path.
std::string write_csv(const BenchOptions& o, const PreparedRun& prepared, long steps, const std::vector<Row>& rows,
                      const StepSamples& s) {
  const Scene& scene = prepared.scene;
  std::string csv = o.csv_path;
  if (csv.empty()) {
    std::string tag = o.scene.backend == "auto" ? "auto" : o.scene.backend;
    csv = "out/bench/" + scene.name + "-" + tag + ".csv";
  }
  const std::filesystem::path csv_path(csv);
  if (csv_path.has_parent_path()) std::filesystem::create_directories(csv_path.parent_path());
  const std::string partial = csv + ".partial";
  // The backend's description holds commas ("cpu (OpenMP, 2 threads)"): keep the CSV plain.
  std::string csv_backend = prepared.backend_name;
  for (char& c : csv_backend) if (c == ',') c = ';';
  {
    std::ofstream f(partial);
    if (!f) throw std::runtime_error("cannot write " + partial);
    f << "scene,backend,method,fluid_particles,boundary_particles,steps,phase,median_ms,mean_ms,"
         "mean_density_iterations,mean_velocity_iterations\n";
    for (const Row& r : rows) {
      f << scene.name << ',' << csv_backend << ',' << scene.solver.method << ','
        << prepared.initial.fluid_positions.size() << ',' << prepared.boundary_count << ',' << steps << ','
        << r.name << ',' << r.median_ms << ',' << r.mean_ms << ',' << mean(s.density_it) << ','
        << mean(s.velocity_it) << '\n';
    }
    if (!f) throw std::runtime_error("cannot write " + partial);
  }
  std::filesystem::rename(partial, csv);
  return csv;
}

}  // namespace

int bench_command(const BenchOptions& o) {
  PreparedRun prepared = prepare_run(o.scene);
  Simulation& sim = *prepared.sim;
  const bool time_steps = !o.render_only;
  const long steps = !time_steps ? 0 : sim.planned_steps() > 0 ? sim.planned_steps() : 50;
  print_header(o, prepared, steps);

  std::vector<Row> rows;
  StepSamples samples;
  if (time_steps) {
    if (!run_steps(sim, o.warmup, steps, samples)) return kExitSimulation;
    add_step_rows(samples, prepared, rows);
  }
  if (o.render || o.render_only) add_frame_rows(time_frame_path(o, prepared), rows);
  std::printf("wrote %s\n", write_csv(o, prepared, steps, rows, samples).c_str());
  return kExitOk;
}

}  // namespace dfpbf::app
