// The wind section of a scene (docs/scenes.md, "wind"): the stochastic fluctuating wind field of
// the paper's section 3 and Algorithm A3. Part of the scene description, so the engine and the
// reference read the same settings (docs/physics.md, "Wind", says what each one does).
#pragma once

#include <glm/vec3.hpp>

#include <cstdint>
#include <string>

namespace dfpbf {

// The von Karman constant of eqs. (24) and (25). It cancels between the two equations; it is
// kept so that the code reads as the paper does.
constexpr double kVonKarman = 0.41;

// When the wind blows (Figure 3). `always`: every step. `seconds`: during the first `width`
// seconds of every `period`. `steps`: Algorithm A3's counters, `a3_pulse_width` steps of wind at
// the start of every `a3_period` pulse widths.
enum class WindPulseForm { always, seconds, steps };

struct WindPulse {
  WindPulseForm form = WindPulseForm::always;
  double period = 0.0;     // T, s (seconds form)
  double width = 0.0;      // pw, s (seconds form)
  int a3_period = 0;       // A3's `period`: pulse widths in one period (steps form)
  int a3_pulse_width = 0;  // A3's `pulse_width`: steps of wind in one period (steps form)
};

// How often the Perlin noise is drawn anew (a new seed): every step, every pulse, or never.
enum class WindNoiseRedraw { step, pulse, never };

// Which fluid particles the wind acts on: all (the paper), or those at the free surface.
enum class WindTarget { all, surface };

struct WindSettings {
  bool enabled = false;             // a scene without a wind section has none
  glm::dvec3 velocity{0.0};         // v_hori of eq. (23), m/s
  double amplitude = 0.0;           // A of eq. (22), m/s
  double noise_scale = 1.0;         // the noise lattice's spacing, m
  uint32_t seed = 0;                // s of eq. (22), as used (the clock's value for "time")
  bool seed_from_clock = false;     // the scene said "time": the millisecond clock gave `seed`
  WindNoiseRedraw noise_redraw = WindNoiseRedraw::step;
  double beta = 1.0;                // control factor of eq. (26)
  double air_density = 1.293;       // rho_air, kg/m^3
  double reference_height = 10.0;   // h_ref of eq. (25), m
  double roughness_length = 0.01;   // z0 of eqs. (24) and (25), m
  double bottom = 0.0;              // z of the water's bottom (default: the container's floor), m
  WindPulse pulse;
  WindTarget acts_on = WindTarget::all;
  double surface_density_ratio = 0.9;  // surface particles: rho_i / rho0 below this
};

inline const char* to_string(WindNoiseRedraw r) {
  switch (r) {
    case WindNoiseRedraw::step: return "step";
    case WindNoiseRedraw::pulse: return "pulse";
    case WindNoiseRedraw::never: return "never";
  }
  return "?";
}

inline const char* to_string(WindTarget t) {
  switch (t) {
    case WindTarget::all: return "all";
    case WindTarget::surface: return "surface";
  }
  return "?";
}

// One line for the programs' headers: "wind: off" or what blows, when, and the seed used.
std::string describe_wind(const WindSettings& w);

}  // namespace dfpbf
