#include "reference/reference_wind.h"

#include <algorithm>
#include <cmath>

namespace dfpbf::reference {

namespace {

// MurmurHash3's fmix32, on 32-bit unsigned words (wrap-around is the definition).
uint32_t fmix32(uint32_t h) {
  h ^= h >> 16;
  h = static_cast<uint32_t>(h * 0x85ebca6bull);
  h ^= h >> 13;
  h = static_cast<uint32_t>(h * 0xc2b2ae35ull);
  h ^= h >> 16;
  return h;
}

// The gradient of lattice point (i, j, k): one of Perlin's 12 cube-edge vectors, picked by the
// hash of the point's two's-complement coordinates and the seed.
glm::dvec3 lattice_gradient(long i, long j, long k, uint32_t seed) {
  static const double g[12][3] = {{1, 1, 0}, {-1, 1, 0}, {1, -1, 0}, {-1, -1, 0}, {1, 0, 1},  {-1, 0, 1},
                                  {1, 0, -1}, {-1, 0, -1}, {0, 1, 1}, {0, -1, 1}, {0, 1, -1}, {0, -1, -1}};
  uint32_t h = fmix32(seed ^ 0x9e3779b9u);
  h = fmix32(h ^ static_cast<uint32_t>(static_cast<uint32_t>(i) * 0x8da6b343ull));
  h = fmix32(h ^ static_cast<uint32_t>(static_cast<uint32_t>(j) * 0xd8163841ull));
  h = fmix32(h ^ static_cast<uint32_t>(static_cast<uint32_t>(k) * 0xcb1ab31full));
  const double* v = g[h % 12];
  return glm::dvec3(v[0], v[1], v[2]);
}

double fade(double t) { return ((6.0 * t - 15.0) * t + 10.0) * t * t * t; }

}  // namespace

// sum over the cell's 8 corners c of w_c (g_c . (p - c)), w_c the product of the fades, times the
// normalisation 0.96492 (1 / 1.036354, the largest raw value; tools/perlin_noise_range.py).
double perlin_noise(const glm::dvec3& p, uint32_t seed) {
  const glm::dvec3 cell(std::floor(p.x), std::floor(p.y), std::floor(p.z));
  const glm::dvec3 f = p - cell;
  const glm::dvec3 s(fade(f.x), fade(f.y), fade(f.z));
  double sum = 0.0;
  for (int c = 0; c < 8; ++c) {
    const glm::dvec3 corner((c & 1) ? 1.0 : 0.0, (c & 2) ? 1.0 : 0.0, (c & 4) ? 1.0 : 0.0);
    const double w = (corner.x > 0 ? s.x : 1.0 - s.x) * (corner.y > 0 ? s.y : 1.0 - s.y) *
                     (corner.z > 0 ? s.z : 1.0 - s.z);
    const glm::dvec3 g = lattice_gradient(static_cast<long>(cell.x + corner.x), static_cast<long>(cell.y + corner.y),
                                          static_cast<long>(cell.z + corner.z), seed);
    const glm::dvec3 d = f - corner;
    sum += w * (g.x * d.x + g.y * d.y + g.z * d.z);
  }
  return std::fmin(1.0, std::fmax(-1.0, 0.96492 * sum));
}

PulseCounter::Blow PulseCounter::step(double t, double dt) {
  Blow b{false, 0};
  uint64_t draw = 0;
  const WindPulse& p = wind_.pulse;
  switch (p.form) {
    case WindPulseForm::always:
      b.on = true;
      break;
    case WindPulseForm::seconds: {
      // Figure 3: wind while t mod T < pw, t taken at the middle of the step.
      const double middle = t + 0.5 * dt;
      b.on = std::fmod(middle, p.period) < p.width;
      draw = static_cast<uint64_t>(std::floor(middle / p.period));
      break;
    }
    case WindPulseForm::steps:
      // Algorithm A3 lines 1-3: "if step % pulse_width == 0: period_count += 1; if period_count %
      // period == 1: apply", with the test written (period_count - 1) % period == 0, which is the
      // same for period >= 2 and makes period 1 mean "always" (A3 read literally would never blow).
      if (step_ % p.a3_pulse_width == 0) ++period_count_;
      b.on = (period_count_ - 1) % p.a3_period == 0;
      draw = static_cast<uint64_t>((period_count_ - 1) / p.a3_period);
      break;
  }
  if (wind_.noise_redraw == WindNoiseRedraw::step) draw = static_cast<uint64_t>(step_);
  if (wind_.noise_redraw == WindNoiseRedraw::never) draw = 0;
  b.seed = static_cast<uint32_t>((static_cast<uint64_t>(wind_.seed) + 3ull * draw) & 0xffffffffull);
  ++step_;  // A3 line 9
  return b;
}

glm::dvec3 wind_velocity_change(const WindSettings& w, double rest_density, const glm::dvec3& x,
                                double density_ratio, uint32_t seed) {
  // Where it acts: every fluid particle, or (acts_on surface) those under the density threshold.
  if (w.acts_on == WindTarget::surface && !(density_ratio < w.surface_density_ratio)) return glm::dvec3(0.0);
  // eq. (22): v_rand = A (noise(x, s), noise(x, s + 1), noise(x, s - 1)), x in noise cells.
  const glm::dvec3 p = x / w.noise_scale;
  const glm::dvec3 v_rand = w.amplitude * glm::dvec3(perlin_noise(p, seed), perlin_noise(p, seed + 1u),
                                                     perlin_noise(p, seed - 1u));
  // eq. (23): v_ref = v_hori + v_rand, the wind at h_ref above the bottom.
  const glm::dvec3 v_ref = w.velocity + v_rand;
  // eq. (25): v* = kappa v_ref / ln((h_ref + z0) / z0).
  const double z0 = w.roughness_length;
  const glm::dvec3 v_star = kVonKarman * v_ref / std::log((w.reference_height + z0) / z0);
  // eq. (24): Delta v = v* / kappa ln((z_i + z0) / z0), z_i above the bottom, at least 0.
  const double z = std::max(x.z - w.bottom, 0.0);
  const glm::dvec3 dv = v_star / kVonKarman * std::log((z + z0) / z0);
  // eq. (26): times beta rho_air / rho_i.
  return w.beta * w.air_density / (density_ratio * rest_density) * dv;
}

}  // namespace dfpbf::reference
