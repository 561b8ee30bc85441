#include "app/run_loop.h"

#include <atomic>
#include <csignal>
#include <exception>

namespace dfpbf::app {

namespace {

std::atomic<bool> g_interrupted{false};
extern "C" void on_sigint(int) { g_interrupted = true; }

// While it lives (when asked for), SIGINT sets g_interrupted; the handler before it comes back
// at its end.
class InterruptGuard {
 public:
  explicit InterruptGuard(bool on) : on_(on) {
    if (!on_) return;
    g_interrupted = false;
    previous_ = std::signal(SIGINT, on_sigint);
  }
  ~InterruptGuard() {
    if (on_) std::signal(SIGINT, previous_);
  }
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;
  bool interrupted() const { return on_ && g_interrupted; }

 private:
  bool on_;
  void (*previous_)(int) = SIG_DFL;
};

// The steps themselves, each reported to every observer. A Ctrl-C is seen before a step, so a
// run interrupted in its last step still finishes.
RunOutcome step_to_the_end(Simulation& sim, const RunLoopOptions& options, const InterruptGuard& interrupt,
                           const std::vector<RunObserver*>& observers) {
  for (long k = 0; options.steps >= 0 ? k < options.steps : !sim.done(); ++k) {
    if (interrupt.interrupted()) return {RunEnd::interrupted, "interrupted", sim.steps_done()};
    StepReport r;
    try {
      r = sim.step();
    } catch (const SimulationError& e) {
      return {RunEnd::simulation_failed, e.what(), sim.steps_done()};
    }
    for (RunObserver* o : observers) o->on_step(sim, r);
  }
  return {RunEnd::finished, "", sim.steps_done()};
}

}  // namespace

RunOutcome RunLoop::run(Simulation& sim, const RunLoopOptions& options) {
  const InterruptGuard interrupt(options.stop_on_interrupt);
  std::size_t unfinished = observers_.size();  // the first `unfinished` have not had on_finish
  try {
    for (RunObserver* o : observers_) o->on_start(sim);
    const RunOutcome outcome = step_to_the_end(sim, options, interrupt, observers_);
    if (outcome.end != RunEnd::finished) {
      fail(unfinished, outcome);
      return outcome;
    }
    for (; unfinished > 0; --unfinished) observers_[unfinished - 1]->on_finish(sim);
    return outcome;
  } catch (const std::exception& e) {
    fail(unfinished, {RunEnd::error, e.what(), sim.steps_done()});
    throw;
  } catch (...) {
    fail(unfinished, {RunEnd::error, "unknown exception", sim.steps_done()});
    throw;
  }
}

void RunLoop::fail(std::size_t unfinished, const RunOutcome& outcome) noexcept {
  for (std::size_t k = unfinished; k > 0; --k) observers_[k - 1]->on_failure(outcome);
}

}  // namespace dfpbf::app
