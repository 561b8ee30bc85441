#include "scene/wind_settings.h"

#include <cstdio>

namespace dfpbf {

std::string describe_wind(const WindSettings& w) {
  if (!w.enabled) return "wind: off";
  char when[160];
  switch (w.pulse.form) {
    case WindPulseForm::always: std::snprintf(when, sizeof when, "every step"); break;
    case WindPulseForm::seconds:
      std::snprintf(when, sizeof when, "the first %g s of every %g s", w.pulse.width, w.pulse.period);
      break;
    case WindPulseForm::steps:
      std::snprintf(when, sizeof when, "the first %d steps of every %d x %d steps (Algorithm A3)", w.pulse.a3_pulse_width,
                    w.pulse.a3_period, w.pulse.a3_pulse_width);
      break;
  }
  const char* redraw = w.noise_redraw == WindNoiseRedraw::step    ? "noise drawn anew every step"
                       : w.noise_redraw == WindNoiseRedraw::pulse ? "noise drawn anew every pulse"
                                                                  : "one noise field for the whole run";
  char line[512];
  std::snprintf(line, sizeof line,
                "wind: v_hori (%g, %g, %g) m/s, A %g m/s at noise scale %g m, beta %g, %s; on %s particles; "
                "%s; seed %u%s",
                w.velocity.x, w.velocity.y, w.velocity.z, w.amplitude, w.noise_scale, w.beta, when,
                w.acts_on == WindTarget::all ? "all fluid" : "free-surface", redraw, w.seed,
                w.seed_from_clock ? " (from the millisecond clock: --set wind.seed=N repeats this run)" : "");
  return line;
}

}  // namespace dfpbf
