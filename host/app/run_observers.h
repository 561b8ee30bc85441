// The observers of a run (run_loop.h) that every build has: metrics.csv, VTK particle files,
// the progress line, and the totals that run.json and the closing lines report. The frames
// are frame_path.h's.
#pragma once

#include "app/progress.h"
#include "app/run_loop.h"
#include "io/metrics_writer.h"
#include "io/output_dir.h"

#include <string>

namespace dfpbf::app {

// metrics.csv: a row a step into metrics.csv.partial, renamed to metrics.csv when the run
// finishes; a run that stops early leaves the .partial file.
class MetricsObserver : public RunObserver {
 public:
  // Creates final_path.partial with its header (throws std::runtime_error when it cannot).
  explicit MetricsObserver(const std::string& final_path) : writer_(final_path) {}
  void on_step(Simulation&, const StepReport& r) override { writer_.write(r); }
  void on_finish(Simulation&) override { writer_.finish(); }
  void on_failure(const RunOutcome& outcome) noexcept override { writer_.abandon(outcome.reason); }
  const MetricsWriter& writer() const { return writer_; }

 private:
  MetricsWriter writer_;
};

// DIR/vtk/particles_NNNNNN.vtk of the initial state and of every `every`-th step (0: none).
class VtkObserver : public RunObserver {
 public:
  VtkObserver(const OutputDir& out, int every) : out_(out), every_(every) {}
  void on_start(Simulation& sim) override;
  void on_step(Simulation& sim, const StepReport& r) override;

 private:
  const OutputDir& out_;
  int every_;
};

// The progress line (progress.h), and a note the first time the trust region acts.
class ProgressObserver : public RunObserver {
 public:
  ProgressObserver(bool enabled, long planned_steps, double duration) : line_(enabled, planned_steps, duration) {}
  void on_step(Simulation& sim, const StepReport& r) override;
  void on_finish(Simulation&) override { line_.finish(); }
  void on_failure(const RunOutcome&) noexcept override { line_.finish(); }

 private:
  ProgressLine line_;
  bool bound_noted_ = false;
};

// Sums over the steps, for run.json and the closing lines.
struct StepTotals {
  long steps = 0;
  double ms = 0.0;
  long density_iterations = 0, velocity_iterations = 0;
  long windy_steps = 0;         // steps in which the wind blew
  // docs/physics.md, "A step that cannot explode": how often each safeguard acted.
  long split_steps = 0;         // steps split into sub-steps
  long capped_steps = 0;        // steps with a density solve stopped at its cap above eta
  long bounded_corrections = 0;  // corrections the trust region shortened

  void add(const StepReport& r);
  // Means a step (0 without steps).
  double mean_ms() const { return mean_of(ms); }
  double mean_density_iterations() const { return mean_of(static_cast<double>(density_iterations)); }
  double mean_velocity_iterations() const { return mean_of(static_cast<double>(velocity_iterations)); }

 private:
  double mean_of(double sum) const { return steps > 0 ? sum / steps : 0.0; }
};

class TotalsObserver : public RunObserver {
 public:
  void on_step(Simulation&, const StepReport& r) override { totals_.add(r); }
  const StepTotals& totals() const { return totals_; }

 private:
  StepTotals totals_;
};

}  // namespace dfpbf::app
