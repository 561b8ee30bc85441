// The loop that steps a Simulation, for `dfpbf run` and `dfpbf bench`, and the observers that
// watch it. Whatever a run writes (metrics.csv, VTK files, frames, the progress line, the
// totals of run.json) is an observer; the loop gives every one of them the same end: on_finish
// for a run that reached its end, on_failure for one that stopped early (a failed step, Ctrl-C,
// or an exception from an observer or the backend), so that there is one cleanup path.
#pragma once

#include "engine/simulation.h"
#include "engine/step_report.h"

#include <initializer_list>
#include <string>
#include <vector>

namespace dfpbf::app {

// How a run ended.
enum class RunEnd {
  finished,           // every step the loop was asked for
  interrupted,        // Ctrl-C, with RunLoopOptions::stop_on_interrupt
  simulation_failed,  // a step threw SimulationError (a NaN or an escaped particle)
  error,              // another exception (an observer's, the backend's): the loop rethrows it
};

struct RunOutcome {
  RunEnd end = RunEnd::finished;
  std::string reason;   // empty when finished; "interrupted", or the exception's message
  long steps_done = 0;  // the simulation's steps at the end
};

// What watches a run. The loop calls, for each observer: on_start once, on_step after every
// step (in order, each step once), then exactly one of on_finish (a finished run) or on_failure
// (every other end, also when on_start or on_finish threw).
class RunObserver {
 public:
  virtual ~RunObserver() = default;
  // Before the first step, on the initial state.
  virtual void on_start(Simulation& sim) { (void)sim; }
  virtual void on_step(Simulation& sim, const StepReport& r) = 0;
  // The run reached its end: write what marks it finished.
  virtual void on_finish(Simulation& sim) { (void)sim; }
  // The run stopped early: keep what was written so far and mark nothing finished.
  virtual void on_failure(const RunOutcome& outcome) noexcept { (void)outcome; }
};

struct RunLoopOptions {
  long steps = -1;  // >= 0: exactly this many steps, past the scene's end too; < 0: until sim.done()
  // Ctrl-C (SIGINT) stops the run before its next step, for the time of run(); off, SIGINT
  // keeps whatever handler the process has.
  bool stop_on_interrupt = false;
};

class RunLoop {
 public:
  // Observers are called in the order added for on_start and on_step, and in the reverse order
  // for on_finish and on_failure (like destructors: the first added closes last). The loop
  // does not own them.
  RunLoop() = default;
  RunLoop(std::initializer_list<RunObserver*> observers) : observers_(observers) {}  // none null
  void add(RunObserver& observer) { observers_.push_back(&observer); }

  // Steps sim and returns how the run ended: finished, interrupted or simulation_failed. Any
  // other exception reaches on_failure (RunEnd::error) and is then rethrown.
  RunOutcome run(Simulation& sim, const RunLoopOptions& options = {});

 private:
  // on_failure of the observers that have not finished (the first `unfinished`), last first.
  void fail(std::size_t unfinished, const RunOutcome& outcome) noexcept;

  std::vector<RunObserver*> observers_;
};

}  // namespace dfpbf::app
