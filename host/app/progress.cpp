#include "app/progress.h"

#include <unistd.h>

#include <cstdio>

namespace dfpbf::app {

ProgressLine::ProgressLine(bool enabled, long planned_steps, double duration)
    : enabled_(enabled), tty_(isatty(fileno(stderr)) != 0), planned_(planned_steps), duration_(duration),
      start_(std::chrono::steady_clock::now()), last_print_(start_) {}

void ProgressLine::update(const StepReport& r) {
  ++steps_;
  ms_sum_ += r.ms_total;
  iterations_ += r.density_iterations;
  velocity_iterations_ += r.velocity_iterations;
  if (!enabled_) return;
  const double fraction = planned_ > 0 ? static_cast<double>(r.step) / planned_ : r.time / duration_;
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const int decile = static_cast<int>(fraction * 10.0);
  const bool due = tty_ ? std::chrono::duration<double>(now - last_print_).count() > 0.25 : decile > last_decile_;
  if (!due) return;
  last_print_ = now;
  last_decile_ = decile;
  const double eta = fraction > 0.0 ? elapsed * (1.0 - fraction) / fraction : 0.0;
  std::fprintf(stderr, "%s[%3.0f%%] step %ld t=%.3f s  %.1f ms/step  iterations %.1f + %.1f  density err %.3g%%  vmax %.2f m/s  ETA %.0f s%s",
               tty_ ? "\r" : "", 100.0 * fraction, r.step, r.time, ms_sum_ / steps_,
               static_cast<double>(iterations_) / steps_, static_cast<double>(velocity_iterations_) / steps_,
               100.0 * r.density_error, r.velocity_max, eta, tty_ ? "   " : "\n");
  std::fflush(stderr);
}

void ProgressLine::note(const std::string& text) {
  // On a terminal the progress line is rewritten in place: end it first.
  std::fprintf(stderr, "%s%s\n", enabled_ && tty_ && steps_ > 0 ? "\n" : "", text.c_str());
  std::fflush(stderr);
}

void ProgressLine::finish() {
  if (enabled_ && tty_) std::fprintf(stderr, "\n");
}

}  // namespace dfpbf::app
