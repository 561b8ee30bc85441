// Scenes nobody tuned for: a closed box anywhere (negative coordinates too), one to three fluid
// blocks of random size and place (some against one or several walls, some overlapping, some
// thrown at up to 6 m/s), a random particle radius and method, wind on or off. The same seed gives
// the same scene on every machine (std::mt19937 and our own uniform draws, no library
// distributions whose output may differ between standard libraries).
#pragma once

#include "engine/method_registry.h"
#include "scene/sampling.h"
#include "scene/scene.h"

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>
#include <random>
#include <string>

namespace dfpbf::test {

struct RandomSceneLimits {
  std::size_t min_particles = 100;
  std::size_t max_particles = 2000;
  double min_radius = 0.02, max_radius = 0.05;
};

class SceneDice {
 public:
  explicit SceneDice(unsigned seed) : rng_(seed) {}
  double uniform(double lo, double hi) {  // [lo, hi), from 32 random bits
    return lo + (hi - lo) * (static_cast<double>(rng_()) / 4294967296.0);
  }
  bool chance(double p) { return uniform(0.0, 1.0) < p; }
  int pick(int n) { return std::min(n - 1, static_cast<int>(uniform(0.0, n))); }

 private:
  std::mt19937 rng_;
};

// A description of the scene, for a failure message.
inline std::string describe_random_scene(const Scene& s) {
  char buf[256];
  std::string out = s.name + ": method " + s.solver.method;
  std::snprintf(buf, sizeof buf, ", r = %.4f, box (%.3f %.3f %.3f)..(%.3f %.3f %.3f)", s.particle_radius,
                s.container.min.x, s.container.min.y, s.container.min.z, s.container.max.x, s.container.max.y,
                s.container.max.z);
  out += buf;
  for (const FluidBlock& b : s.fluid_blocks) {
    std::snprintf(buf, sizeof buf, "; block (%.3f %.3f %.3f)..(%.3f %.3f %.3f) v (%.2f %.2f %.2f)", b.box.min.x,
                  b.box.min.y, b.box.min.z, b.box.max.x, b.box.max.y, b.box.max.z, b.velocity.x, b.velocity.y,
                  b.velocity.z);
    out += buf;
  }
  out += s.wind.enabled ? "; wind on" : "; no wind";
  return out;
}

// Particles the scene's sampling gives.
inline std::size_t sampled_fluid(const Scene& s) {
  try {
    return sample_scene(s).fluid_positions.size();
  } catch (const std::exception&) {
    return 0;  // no block holds a particle
  }
}

// Block k of a random scene: on each axis against a wall, spanning it, overlapping the block
// before, or anywhere; thrown in a random direction a third of the time.
inline FluidBlock random_block(SceneDice& d, const Scene& s, double side, double sp, int k) {
  FluidBlock b;
  for (int a = 0; a < 3; ++a) {
    const double lo = s.container.min[a], hi = s.container.max[a];
    const double len = std::min(hi - lo, side * d.uniform(0.3, 1.2) + 2.0 * sp);
    double start;
    const int place = d.pick(10);
    if (place < 3) {
      start = lo;  // against the min wall
    } else if (place < 5) {
      start = hi - len;  // against the max wall
    } else if (place < 6) {
      b.box.min[a] = lo, b.box.max[a] = hi;  // spanning the axis
      continue;
    } else if (k > 0 && place < 8) {
      // overlapping the block before on this axis
      const Box& prev = s.fluid_blocks.back().box;
      start = std::clamp(d.uniform(prev.min[a], prev.max[a]) - 0.5 * len, lo, hi - len);
    } else {
      start = d.uniform(lo, hi - len);
    }
    b.box.min[a] = start;
    b.box.max[a] = std::min(start + len, hi);
  }
  if (d.chance(0.35)) {
    // thrown: a random direction (rejection-sampled in the unit ball), up to 6 m/s
    glm::dvec3 dir(0.0);
    do dir = glm::dvec3(d.uniform(-1, 1), d.uniform(-1, 1), d.uniform(-1, 1));
    while (glm::dot(dir, dir) > 1.0 || glm::dot(dir, dir) < 1e-4);
    b.velocity = glm::normalize(dir) * d.uniform(0.5, 6.0);
  }
  return b;
}

// Too many particles: shrink the blocks about their min corners until the count fits; too few:
// grow them (inside the box) while that adds particles.
inline void fit_particle_count(Scene& s, const RandomSceneLimits& lim) {
  for (int tries = 0; tries < 40 && sampled_fluid(s) > lim.max_particles; ++tries)
    for (FluidBlock& b : s.fluid_blocks) b.box.max = b.box.min + 0.9 * (b.box.max - b.box.min);
  for (int tries = 0; tries < 40; ++tries) {
    const std::size_t n = sampled_fluid(s);
    if (n >= lim.min_particles) break;
    Scene grown = s;
    for (FluidBlock& b : grown.fluid_blocks)
      b.box.max = glm::min(b.box.min + 1.15 * (b.box.max - b.box.min), s.container.max);
    const std::size_t m = sampled_fluid(grown);
    if (m <= n || m > lim.max_particles) break;
    s = grown;
  }
}

inline Scene random_scene(unsigned seed, const RandomSceneLimits& lim = {}) {
  SceneDice d(seed);
  Scene s;
  s.name = "random_" + std::to_string(seed);
  s.source_path = "<random scene " + std::to_string(seed) + ">";
  s.particle_radius = d.uniform(lim.min_radius, lim.max_radius);
  const double sp = s.lattice_spacing();
  // A box of about the right size for the particle count asked for.
  const double target = d.uniform(static_cast<double>(lim.min_particles), static_cast<double>(lim.max_particles));
  const double side = std::cbrt(target) * sp;  // a cube of water of that many particles
  const glm::dvec3 origin(d.uniform(-3.0, 3.0), d.uniform(-3.0, 3.0), d.uniform(-3.0, 3.0));
  glm::dvec3 extent;
  for (int a = 0; a < 3; ++a) extent[a] = side * d.uniform(0.8, 3.0) + 3.0 * sp;
  s.container = Box{origin, origin + extent};
  const int blocks = 1 + d.pick(3);
  for (int k = 0; k < blocks; ++k) s.fluid_blocks.push_back(random_block(d, s, side, sp, k));
  fit_particle_count(s, lim);

  const std::string methods[] = {"rdfpbf", "rdfpbf", "dfpbf", "pbf", "rpbf"};
  s.solver.method = methods[d.pick(5)];
  s.solver.omega = builtin_methods().find(s.solver.method)->defaults.omega;
  s.solver.epsilon = builtin_methods().find(s.solver.method)->defaults.epsilon;
  s.solver.viscosity = 1e-3;
  s.time.mode = TimeStepMode::fixed;
  s.time.dt = 0.005;
  if (d.chance(0.3)) {
    WindSettings& w = s.wind;
    w.enabled = true;
    const double angle = d.uniform(0.0, 6.283185307179586);
    const double speed = d.uniform(5.0, 20.0);
    w.velocity = glm::dvec3(speed * std::cos(angle), speed * std::sin(angle), d.uniform(-1.0, 1.0));
    w.amplitude = 3.0;
    w.beta = 1.5;
    w.seed = seed;
    w.bottom = s.container.min.z;
  }
  return s;
}

}  // namespace dfpbf::test
