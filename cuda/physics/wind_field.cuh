// The stochastic fluctuating wind field of section 3 (Algorithm A3 lines 5-8) for one fluid
// particle: Perlin noise (eq. 22), the reference wind (eq. 23), the log profile (eqs. 24, 25) and
// the air-to-water density conversion (eq. 26). Whether the wind blows in a step and which noise
// it draws is the driver's business (host/engine/wind_schedule.h); this is the per-particle part
// that both backends run.
#pragma once

#include "cuda/core/host_device.cuh"
#include "cuda/core/vec3.cuh"
#include "cuda/physics/perlin_noise.cuh"

#include <cmath>
#include <cstdint>

namespace dfpbf {

// Everything one wind step needs, by value. The per-run constants are computed once on the host
// in double (make_wind_step) so that the kernel does the per-particle part only.
struct WindStep {
  Vec3 horizontal;            // v_hori of eq. (23), m/s
  float amplitude;            // A of eq. (22), m/s
  float inverse_noise_scale;  // 1 / (the noise's spatial scale), 1/m
  uint32_t seed;              // s of eq. (22) for this draw: components use s, s + 1, s - 1
  float von_karman;           // kappa of eqs. (24) and (25)
  float friction_factor;      // kappa / ln((h_ref + z0) / z0): v* = friction_factor v_ref, eq. (25)
  float roughness_length;     // z0, m
  float bottom;               // z of the water's bottom, m: heights are measured from it
  float air_to_water;         // beta rho_air / rho0: eq. (26) with rho_i = (rho_i / rho0) rho0
  bool surface_only;          // act only where rho_i / rho0 < surface_density_ratio
  float surface_density_ratio;
};

// Whether the wind acts on a particle of density ratio rho_i / rho0 (docs/physics.md, "Where it
// acts"): every particle, or only those the free-surface test picks.
DFPBF_HD inline bool wind_acts_on(float density_ratio, const WindStep& w) {
  return !w.surface_only || density_ratio < w.surface_density_ratio;
}

// v_rand of eq. (22): the noise at the particle's position, one seed per component.
DFPBF_HD inline Vec3 wind_random_velocity(Vec3 x, const WindStep& w) {
  const Vec3 p{mul_rn(x.x, w.inverse_noise_scale), mul_rn(x.y, w.inverse_noise_scale),
               mul_rn(x.z, w.inverse_noise_scale)};
  return Vec3{mul_rn(w.amplitude, perlin_noise(p, w.seed)), mul_rn(w.amplitude, perlin_noise(p, w.seed + 1u)),
              mul_rn(w.amplitude, perlin_noise(p, w.seed - 1u))};
}

// Delta v_i,wind of eq. (26) for the particle at x (the predicted position x*) with density
// ratio rho_i / rho0 from the last density iteration. Zero where the wind does not act.
DFPBF_HD inline Vec3 wind_velocity_change(Vec3 x, float density_ratio, const WindStep& w) {
  if (!wind_acts_on(density_ratio, w)) return Vec3{0.0f, 0.0f, 0.0f};
  const Vec3 v_ref = w.horizontal + wind_random_velocity(x, w);  // eq. (23)
  const Vec3 v_friction = w.friction_factor * v_ref;             // eq. (25)
  const float z = fmaxf(x.z - w.bottom, 0.0f);                   // height above the bottom
  const float profile = logf((z + w.roughness_length) / w.roughness_length) / w.von_karman;  // eq. (24)
  return (w.air_to_water / density_ratio * profile) * v_friction;  // eq. (26)
}

}  // namespace dfpbf
