// Diffuse particles: the spray, foam and bubbles of the water style (Ihmsen, Akinci, Akinci and
// Teschner 2012, "Unified spray, foam and air bubbles for particle-based fluids"). They are drawn,
// never felt: the fluid does not see them. Each step, after the fluid's:
//   1. every fluid particle's surface normal (the colour field's gradient, fluid neighbours);
//   2. its potentials for trapped air (eq. 2: neighbours closing in on it), wave crests (eq. 4:
//      a convex surface moving along its normal) and kinetic energy, each clamped to [0, 1] by
//      its thresholds (eq. 1), and from them the number of diffuse particles it emits this step
//      (eq. 5), an expected number rounded by a hashed uniform;
//   3. every diffuse particle classified by its fluid neighbours (spray with few, bubbles with
//      many, foam between) and moved (eqs. 8-10: spray ballistic, foam with the fluid's kernel-
//      averaged velocity, bubbles by buoyancy and drag towards it); one that outlives its
//      lifetime or leaves the container goes;
//   4. the emitted particles appended in fluid order until the cap is reached.
// Random numbers are hashes of (fluid particle id, step, draw), so a run repeats and the CPU and
// GPU emit the same particles. docs/rendering.md gives the constants.
#pragma once

#include "cuda/core/host_device.cuh"
#include "cuda/core/vec3.cuh"
#include "cuda/physics/grid_cell.cuh"
#include "cuda/physics/neighbour_lanes.cuh"
#include "cuda/physics/neighbourhood.cuh"
#include "cuda/physics/perlin_noise.cuh"

#include <cstdint>

namespace dfpbf {

enum DiffuseKind : uint32_t { kSpray = 0, kFoam = 1, kBubble = 2 };

struct DiffuseParticle {
  Vec3 x;
  float life;  // seconds left
  Vec3 v;
  uint32_t kind;  // DiffuseKind, as last classified
};

// The fourth of the renderer's 4 floats a diffuse particle (render/water_renderer.h,
// set_diffuse; after x, y, z): its kind as the integer part, the share of its lifetime left,
// below 1, as the fraction. The host's upload and the CUDA-GL shared buffer both use it.
DFPBF_HD inline float diffuse_kind_and_life(const DiffuseParticle& d, float lifetime) {
  float share = d.life / lifetime;
  share = share < 0.0f ? 0.0f : (share > 0.999f ? 0.999f : share);
  return static_cast<float>(d.kind) + share;
}

// A potential's clamp range (Ihmsen et al.'s tau_min, tau_max).
struct PotentialRange {
  float lo, hi;
};

struct DiffuseParams {
  float dt;
  uint32_t step;             // seeds the hash
  uint32_t capacity;         // the cap on diffuse particles
  float lifetime;            // s; each particle gets between half of it and all of it
  PotentialRange trapped_air;   // sum of |v_ij| (1 - v^_ij . x^_ij) W~, m/s
  PotentialRange wave_crest;    // sum of (1 - n^_i . n^_j) W~ over the convex neighbours
  PotentialRange energy;        // 1/2 |v|^2, J/kg
  float rate_trapped_air;    // particles a second a fluid particle at full potentials
  float rate_wave_crest;
  uint32_t spray_below;      // fewer fluid neighbours than this: spray
  uint32_t bubble_above;     // more than this: a bubble
  float buoyancy;            // k_b: bubbles rise with -k_b g
  float drag;                // k_d: a bubble's velocity moves this share towards the fluid's a step
  Vec3 gravity;
  float radius;              // the fluid particle radius r: the emission cylinder's radius
  Vec3 box_min, box_max;     // the container: a particle outside it goes
};

// Ihmsen et al.'s eq. (1): I clamped to [lo, hi] and mapped onto [0, 1].
DFPBF_HD inline float clamp_potential(float value, PotentialRange r) {
  const float a = value < r.hi ? value : r.hi;
  const float b = value < r.lo ? value : r.lo;
  return (a - b) / (r.hi - r.lo);
}

// Their radially symmetric weight W~ = 1 - |x| / h within the support, 0 beyond.
DFPBF_HD inline float diffuse_weight(float r2, const SphKernel& k) {
  return r2 < k.h2 ? 1.0f - sqrtf(r2) * k.inv_h : 0.0f;
}

// A uniform number in [0, 1) from (id, step, draw).
DFPBF_HD inline float hashed_uniform(uint32_t id, uint32_t step, uint32_t draw) {
  uint32_t h = hash_mix(id * 0x9e3779b1u ^ 0x85ebca6bu);
  h = hash_mix(h ^ (step * 0xc2b2ae35u));
  h = hash_mix(h ^ (draw * 0x27d4eb2fu + 0x165667b1u));
  return static_cast<float>(h >> 8) * (1.0f / 16777216.0f);
}

// The outward surface normal: minus the colour field's gradient sum_j V grad W_ij, normalised;
// zero inside the fluid, where the gradient is less than a tenth of a lone surface particle's.
DFPBF_HD inline Vec3 surface_normal(uint32_t i, const Neighbourhood& nb) {
  const Vec3 xi = nb.x[i];
  Vec3 g{0.0f, 0.0f, 0.0f};
  for_each_neighbour(nb.fluid, i, SingleLane{}, [&](uint32_t j) {
    const Vec3 xij = xi - nb.x[j];
    g += nb.kernel.grad(xij, length_squared(xij));
  });
  g = -(nb.volume * g);
  const float len = length(g);
  return len > 0.1f * nb.kernel.inv_h ? (1.0f / len) * g : Vec3{0.0f, 0.0f, 0.0f};
}

// The expected number of diffuse particles fluid particle i emits this step (eq. 5).
DFPBF_HD inline float expected_emission(uint32_t i, const Neighbourhood& nb, const Vec3* v, const Vec3* normal,
                                        const DiffuseParams& p) {
  const Vec3 vi = v[i];
  const float energy = clamp_potential(0.5f * length_squared(vi), p.energy);
  if (energy <= 0.0f) return 0.0f;
  const Vec3 xi = nb.x[i];
  const Vec3 ni = normal[i];
  const float speed = length(vi);
  // Wave crests only where the surface moves along its normal (their delta^vn, 0.6).
  const bool crest = speed > 0.0f && dot(ni, vi) >= 0.6f * speed && length_squared(ni) > 0.0f;
  float trapped = 0.0f, curvature = 0.0f;
  for_each_neighbour(nb.fluid, i, SingleLane{}, [&](uint32_t j) {
    const Vec3 xij = xi - nb.x[j];
    const float r2 = length_squared(xij);
    const float w = diffuse_weight(r2, nb.kernel);
    if (w <= 0.0f || r2 <= 0.0f) return;
    const Vec3 vij = vi - v[j];
    const float vlen = length(vij);
    if (vlen > 0.0f) trapped += vlen * (1.0f - dot(vij, xij) / (vlen * sqrtf(r2))) * w;
    // Convex: the neighbour lies behind i along i's normal (x^_ji . n^_i < 0).
    if (crest && dot(ni, xij) > 0.0f) curvature += (1.0f - dot(ni, normal[j])) * w;
  });
  const float rate = p.rate_trapped_air * clamp_potential(trapped, p.trapped_air) +
                     p.rate_wave_crest * clamp_potential(curvature, p.wave_crest);
  return energy * rate * p.dt;
}

// How many it emits: the expected number, rounded up with the probability of its fraction.
DFPBF_HD inline uint32_t emission_count(float expected, uint32_t id, uint32_t step) {
  if (!(expected > 0.0f)) return 0;
  const float capped = expected < 64.0f ? expected : 64.0f;
  return static_cast<uint32_t>(capped + hashed_uniform(id, step, 0));
}

// Emitted particle k of fluid particle (x, v, id): in the cylinder of radius r around the
// particle, along its velocity over one step (eq. 7), with the fluid's velocity.
DFPBF_HD inline DiffuseParticle emitted_particle(Vec3 x, Vec3 v, uint32_t id, uint32_t k, const DiffuseParams& p) {
  const float u1 = hashed_uniform(id, p.step, 4 * k + 1), u2 = hashed_uniform(id, p.step, 4 * k + 2);
  const float u3 = hashed_uniform(id, p.step, 4 * k + 3), u4 = hashed_uniform(id, p.step, 4 * k + 4);
  const float speed = length(v);
  const Vec3 dir = speed > 0.0f ? (1.0f / speed) * v : Vec3{0.0f, 0.0f, 1.0f};
  // Two unit vectors across the direction.
  const Vec3 helper = dir.z * dir.z < 0.81f ? Vec3{0.0f, 0.0f, 1.0f} : Vec3{1.0f, 0.0f, 0.0f};
  const Vec3 e1 = (1.0f / length(cross(dir, helper))) * cross(dir, helper);
  const Vec3 e2 = cross(dir, e1);
  const float rad = p.radius * sqrtf(u1), angle = 6.2831853f * u2;
  DiffuseParticle d;
  d.x = x + rad * cosf(angle) * e1 + rad * sinf(angle) * e2 + (u3 * speed * p.dt) * dir;
  d.v = v;
  d.life = p.lifetime * (0.5f + 0.5f * u4);
  d.kind = kSpray;
  return d;
}

// Classifies and moves one diffuse particle through the fluid (positions in grid order, their
// velocities beside them); returns whether it lives on.
DFPBF_HD inline bool advance_diffuse(DiffuseParticle& d, GridView fluid, const Vec3* v, const SphKernel& kernel,
                                     const DiffuseParams& p) {
  uint32_t count = 0;
  float weight = 0.0f;
  Vec3 mean{0.0f, 0.0f, 0.0f};
  for_each_point_near(fluid, d.x, kernel.h2, [&](uint32_t j) {
    const float w = diffuse_weight(length_squared(d.x - fluid.x[j]), kernel);
    ++count;
    weight += w;
    mean += w * v[j];
  });
  if (weight > 0.0f) mean = (1.0f / weight) * mean;
  if (count < p.spray_below) {
    d.kind = kSpray;
    d.v += p.dt * p.gravity;
  } else if (count > p.bubble_above) {
    d.kind = kBubble;
    d.v += (-p.buoyancy * p.dt) * p.gravity + p.drag * (mean - d.v);
  } else {
    d.kind = kFoam;
    d.v = mean;
  }
  d.x += p.dt * d.v;
  d.life -= p.dt;
  const bool inside = d.x.x >= p.box_min.x && d.x.y >= p.box_min.y && d.x.z >= p.box_min.z &&
                      d.x.x <= p.box_max.x && d.x.y <= p.box_max.y && d.x.z <= p.box_max.z;
  return d.life > 0.0f && inside && is_finite(d.x);
}

}  // namespace dfpbf
