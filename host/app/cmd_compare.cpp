// dfpbf compare: the engine and the independent double-precision reference from the same
// initial state, step by step. Exits 1 when a position difference passes the tolerance.
#include "app/commands.h"
#include "app/comparison.h"
#include "engine/simulation.h"
#include "reference/reference_solver.h"
#include "scene/sampling.h"

#include <cstdio>

namespace dfpbf::app {

int compare_command(const CompareOptions& o) {
  PreparedRun prepared = prepare_run(o.scene);
  const Scene& scene = prepared.scene;
  const InitialState& initial = prepared.initial;
  const std::string& backend_name = prepared.backend_name;
  Simulation& sim = *prepared.sim;
  reference::ReferenceSolver ref(scene, initial);
  const double tolerance = o.tolerance_radii * scene.particle_radius;

  std::printf("dfpbf compare: scene '%s', %zu fluid particles, method %s, engine %s vs double-precision reference\n",
              scene.name.c_str(), initial.fluid_positions.size(), scene.solver.method.c_str(), backend_name.c_str());
  for (const std::string& line : prepared.sampling_notes) std::printf("%s\n", line.c_str());
  std::printf("%s\n", describe_wind(scene.wind).c_str());
  std::printf("tolerance: largest position difference <= %g m (%g particle radii)\n", tolerance, o.tolerance_radii);
  std::printf("%5s %12s %12s %14s %14s %9s %9s\n", "step", "max_diff_m", "mean_diff_m", "engine_err", "reference_err",
              "iter_eng", "iter_ref");
  std::vector<Vec3> x, v;
  std::vector<uint32_t> id;
  double worst = 0.0;
  long worst_step = 0;
  bool failed = false;
  while (!sim.done()) {
    StepReport e;
    reference::ReferenceStepReport r;
    try {
      e = sim.step();
    } catch (const SimulationError& err) {
      std::fprintf(stderr, "dfpbf compare: engine failed: %s\n", err.what());
      return kExitSimulation;
    }
    try {
      r = ref.step();
    } catch (const std::runtime_error& err) {
      std::fprintf(stderr, "dfpbf compare: reference failed: %s\n", err.what());
      return kExitSimulation;
    }
    sim.backend().download(x, v, id);
    const StateDifference d = position_difference(x, id, ref.positions());
    std::printf("%5ld %12.4e %12.4e %13.4e%% %13.4e%% %4d+%-4d %4d+%-4d\n", e.step, d.max, d.mean,
                100.0 * e.density_error, 100.0 * r.density_error, e.density_iterations, e.velocity_iterations,
                r.density_iterations, r.velocity_iterations);
    std::fflush(stdout);
    if (d.max > worst) {
      worst = d.max;
      worst_step = e.step;
    }
    if (!(d.max <= tolerance)) failed = true;
  }
  if (failed) {
    std::printf("FAIL: largest position difference %.4e m at step %ld passes the tolerance %.4e m\n", worst, worst_step,
                tolerance);
    return kExitMismatch;
  }
  std::printf("PASS: largest position difference %.4e m (step %ld) within the tolerance %.4e m\n", worst, worst_step,
              tolerance);
  return kExitOk;
}

}  // namespace dfpbf::app
