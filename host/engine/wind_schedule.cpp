#include "engine/wind_schedule.h"

#include "engine/point_conversion.h"

#include <cmath>

namespace dfpbf {

namespace {
// Index of the pulse that the step lies in (the pulse windows of wind_blows).
uint64_t pulse_index(const WindPulse& pulse, long step_index, double t, double dt) {
  switch (pulse.form) {
    case WindPulseForm::seconds: return static_cast<uint64_t>(std::floor((t + 0.5 * dt) / pulse.period));
    case WindPulseForm::steps:
      return static_cast<uint64_t>(step_index) /
             (static_cast<uint64_t>(pulse.a3_period) * static_cast<uint64_t>(pulse.a3_pulse_width));
    case WindPulseForm::always: return 0;
  }
  return 0;
}
}  // namespace

bool wind_blows(const WindPulse& pulse, long step_index, double t, double dt) {
  switch (pulse.form) {
    case WindPulseForm::always: return true;
    case WindPulseForm::seconds: return std::fmod(t + 0.5 * dt, pulse.period) < pulse.width;
    case WindPulseForm::steps: return (step_index / pulse.a3_pulse_width) % pulse.a3_period == 0;
  }
  return false;
}

uint64_t wind_noise_draw(const WindSettings& wind, long step_index, double t, double dt) {
  switch (wind.noise_redraw) {
    case WindNoiseRedraw::step: return static_cast<uint64_t>(step_index);
    case WindNoiseRedraw::pulse: return pulse_index(wind.pulse, step_index, t, dt);
    case WindNoiseRedraw::never: return 0;
  }
  return 0;
}

uint32_t wind_draw_seed(uint32_t scene_seed, uint64_t draw) {
  return scene_seed + static_cast<uint32_t>(3u * draw);  // modulo 2^32
}

WindStep make_wind_step(const Scene& scene, uint32_t seed) {
  const WindSettings& w = scene.wind;
  WindStep s{};
  s.horizontal = to_vec3(w.velocity);
  s.amplitude = static_cast<float>(w.amplitude);
  s.inverse_noise_scale = static_cast<float>(1.0 / w.noise_scale);
  s.seed = seed;
  s.von_karman = static_cast<float>(kVonKarman);
  // eq. (25): v* = kappa v_ref / ln((h_ref + z0) / z0).
  s.friction_factor =
      static_cast<float>(kVonKarman / std::log((w.reference_height + w.roughness_length) / w.roughness_length));
  s.roughness_length = static_cast<float>(w.roughness_length);
  s.bottom = static_cast<float>(w.bottom);
  // eq. (26): beta rho_air / rho_i with rho_i = (rho_i / rho0) rho0; the ratio is the particle's.
  s.air_to_water = static_cast<float>(w.beta * w.air_density / scene.rest_density);
  s.surface_only = w.acts_on == WindTarget::surface;
  s.surface_density_ratio = static_cast<float>(w.surface_density_ratio);
  return s;
}

WindSchedule::WindSchedule(const Scene& scene) : settings_(scene.wind), constants_(make_wind_step(scene, scene.wind.seed)) {}

std::optional<WindStep> WindSchedule::at(long step_index, double t, double dt) const {
  if (!settings_.enabled || !wind_blows(settings_.pulse, step_index, t, dt)) return std::nullopt;
  WindStep s = constants_;
  s.seed = wind_draw_seed(settings_.seed, wind_noise_draw(settings_, step_index, t, dt));
  return s;
}

}  // namespace dfpbf
