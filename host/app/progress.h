// The progress line of long runs: on a terminal one line rewritten in place, elsewhere (logs,
// CI) a plain line every tenth of the run.
#pragma once

#include "engine/step_report.h"

#include <chrono>
#include <string>

namespace dfpbf::app {

class ProgressLine {
 public:
  // planned_steps < 0: CFL steps, progress by simulated time against duration.
  ProgressLine(bool enabled, long planned_steps, double duration);
  void update(const StepReport& r);
  // A line of its own on stderr between progress lines (shown even with the line off).
  void note(const std::string& text);
  void finish();

 private:
  bool enabled_;
  bool tty_;
  long planned_;
  double duration_;
  int last_decile_ = -1;
  double ms_sum_ = 0.0;
  long iterations_ = 0, velocity_iterations_ = 0, steps_ = 0;
  std::chrono::steady_clock::time_point start_, last_print_;
};

}  // namespace dfpbf::app
