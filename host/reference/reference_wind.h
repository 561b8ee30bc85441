// The reference's wind (docs/physics.md, "Wind"): section 3 and Algorithm A3 read literally, in
// double precision. Written apart from the engine's (cuda/physics/perlin_noise.cuh,
// wind_field.cuh, host/engine/wind_schedule.h) so that a mistake in one is not repeated in the
// other; only the scene's WindSettings are shared.
#pragma once

#include "scene/scene.h"

#include <glm/vec3.hpp>

#include <cstdint>

namespace dfpbf::reference {

// The 3D Perlin noise of docs/physics.md at p (in noise lattice units), in [-1, 1].
double perlin_noise(const glm::dvec3& p, uint32_t seed);

// Algorithm A3's pulse counters, kept step by step: step() says whether the wind blows in the
// step it is called for, and which noise draw (seed s + 3k) that step uses.
class PulseCounter {
 public:
  explicit PulseCounter(const WindSettings& wind) : wind_(wind) {}
  struct Blow {
    bool on;
    uint32_t seed;
  };
  // Call once a step, in order; t is the time at the start of the step.
  Blow step(double t, double dt);

 private:
  WindSettings wind_;
  long step_ = 0;          // A3's `step`
  long period_count_ = 0;  // A3's `period_count`
};

// Delta v_wind of eqs. (22)-(26) for a particle at x with density ratio rho_i / rho0, drawing the
// noise with seed s (components s, s + 1, s - 1). Zero where the wind does not act.
glm::dvec3 wind_velocity_change(const WindSettings& wind, double rest_density, const glm::dvec3& x,
                                double density_ratio, uint32_t seed);

}  // namespace dfpbf::reference
