// DIR/bodies.csv (docs/physics.md, "Rigid bodies", what a run writes): one row a step and a
// dynamic body, written to bodies.csv.partial while the run goes on and renamed to bodies.csv
// when it finishes, like metrics.csv; a run that stops early leaves the .partial file.
#pragma once

#include "app/run_loop.h"

#include <cstdio>
#include <string>

namespace dfpbf::app {

class BodiesObserver : public RunObserver {
 public:
  // Creates final_path.partial with its header (throws std::runtime_error when it cannot).
  explicit BodiesObserver(const std::string& final_path);
  ~BodiesObserver() override;
  BodiesObserver(const BodiesObserver&) = delete;
  BodiesObserver& operator=(const BodiesObserver&) = delete;

  void on_step(Simulation& sim, const StepReport& r) override;
  void on_finish(Simulation&) override;
  void on_failure(const RunOutcome& outcome) noexcept override;

  static const char* header();

 private:
  std::string final_path_, partial_path_;
  std::FILE* file_ = nullptr;
};

}  // namespace dfpbf::app
