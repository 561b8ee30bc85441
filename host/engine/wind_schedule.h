// When the wind blows and with which noise: the pulse windows of Figure 3 (Algorithm A3 lines
// 1-3) and the noise draws, turned into the per-step parameters the backends run
// (cuda/physics/wind_field.cuh). Written once for every backend; docs/physics.md, "Wind".
#pragma once

#include "cuda/physics/wind_field.cuh"
#include "scene/scene.h"

#include <cstdint>
#include <optional>

namespace dfpbf {

// Whether the step with index n (0 for the first), starting at time t and lasting dt, lies in a
// pulse window. Seconds form: (t + dt/2) mod T < pw, the step's middle in the window, so that a
// time summed step by step (and off by rounding) still decides like the exact one. Steps form:
// floor(n / pulse_width) mod period = 0, Algorithm A3's counters in closed form.
bool wind_blows(const WindPulse& pulse, long step_index, double t, double dt);

// The index k of the noise draw a blowing step uses: its step index, its pulse's index, or 0
// (noise_redraw step, pulse, never). Draw k uses the seed s + 3k, so that no two draws share a
// component's seed (eq. 22 takes s, s + 1 and s - 1).
uint64_t wind_noise_draw(const WindSettings& wind, long step_index, double t, double dt);
uint32_t wind_draw_seed(uint32_t scene_seed, uint64_t draw);

// The per-step parameters for a scene and a draw seed (the per-run constants in double, then
// rounded once).
WindStep make_wind_step(const Scene& scene, uint32_t seed);

class WindSchedule {
 public:
  explicit WindSchedule(const Scene& scene);
  // This step's wind, or nothing when the scene has none or the step is outside every pulse.
  std::optional<WindStep> at(long step_index, double t, double dt) const;

 private:
  WindSettings settings_;
  WindStep constants_;
};

}  // namespace dfpbf
