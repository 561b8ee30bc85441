#include "app/run_observers.h"

#include "io/vtk_writer.h"

#include <cstdint>
#include <vector>

namespace dfpbf::app {

namespace {

void write_particles_vtk(Backend& b, const std::string& path) {
  std::vector<Vec3> x, v;
  std::vector<uint32_t> id;
  std::vector<float> rho;
  b.download(x, v, id);
  b.download_densities(rho);
  const std::vector<int> ids(id.begin(), id.end());  // legacy VTK has 32-bit signed ints
  write_vtk_particles(path, x, v, rho, ids);
}

}  // namespace

void VtkObserver::on_start(Simulation& sim) {
  if (every_ > 0) write_particles_vtk(sim.backend(), out_.vtk_path(sim.steps_done()));
}

void VtkObserver::on_step(Simulation& sim, const StepReport& r) {
  if (every_ > 0 && r.step % every_ == 0) write_particles_vtk(sim.backend(), out_.vtk_path(r.step));
}

void ProgressObserver::on_step(Simulation& sim, const StepReport& r) {
  line_.update(r);
  if (!bound_noted_ && sim.first_bound()) {
    bound_noted_ = true;
    line_.note("note: " + describe_first_bound(sim));
  }
}

void StepTotals::add(const StepReport& r) {
  ++steps;
  ms += r.ms_total;
  density_iterations += r.density_iterations;
  velocity_iterations += r.velocity_iterations;
  windy_steps += r.wind ? 1 : 0;
  split_steps += r.substeps > 1 ? 1 : 0;
  capped_steps += r.density_capped ? 1 : 0;
  bounded_corrections += r.bounded_corrections;
}

}  // namespace dfpbf::app
