#include "engine/diffuse_params.h"

namespace dfpbf {

DiffuseParams make_diffuse_params(const Scene& scene, double dt, long step) {
  DiffuseParams p{};
  p.dt = static_cast<float>(dt);
  p.step = static_cast<uint32_t>(step);
  p.capacity = static_cast<uint32_t>(scene.render.foam_max_particles);
  p.lifetime = static_cast<float>(scene.render.foam_lifetime);
  // Ihmsen et al. sum over some 30 neighbours in a support of 2r; ours holds about as many
  // (h = 4r at a spacing of 2r), so their ranges carry over nearly as they are.
  p.trapped_air = {3.0f, 15.0f};  // m/s: neighbours closing in fast
  p.wave_crest = {1.0f, 5.0f};
  p.energy = {1.0f, 8.0f};        // J/kg: from 1.4 m/s, full at 4 m/s; water at rest emits nothing
  p.rate_trapped_air = 30.0f;     // a second, a fluid particle at full potentials
  p.rate_wave_crest = 30.0f;
  // Fluid neighbours within h: about 33 inside the fluid, half that at a flat surface.
  p.spray_below = 8;
  p.bubble_above = 24;
  p.buoyancy = 2.0f;
  p.drag = 0.5f;
  p.gravity = Vec3{static_cast<float>(scene.gravity.x), static_cast<float>(scene.gravity.y),
                   static_cast<float>(scene.gravity.z)};
  p.radius = static_cast<float>(scene.particle_radius);
  p.box_min = Vec3{static_cast<float>(scene.container.min.x), static_cast<float>(scene.container.min.y),
                   static_cast<float>(scene.container.min.z)};
  p.box_max = Vec3{static_cast<float>(scene.container.max.x), static_cast<float>(scene.container.max.y),
                   static_cast<float>(scene.container.max.z)};
  return p;
}

bool wants_diffuse_particles(const Scene& scene, const std::string& style) {
  return style == "water" && scene.render.foam_max_particles > 0;
}

}  // namespace dfpbf
