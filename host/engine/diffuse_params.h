// The water style's diffuse particles (cuda/physics/diffuse_particles.cuh) as a scene sets them:
// the cap and lifetime from render.foam_max_particles and render.foam_lifetime, the potentials'
// thresholds and rates as docs/rendering.md gives them (Ihmsen et al. 2012's, moved to our
// support radius of 4r), gravity and the container from the scene.
#pragma once

#include "cuda/physics/diffuse_particles.cuh"
#include "scene/scene.h"

namespace dfpbf {

// For the step that has just ended (its number and its whole dt).
DiffuseParams make_diffuse_params(const Scene& scene, double dt, long step);

// Whether a scene's frames have diffuse particles: the water style and a cap above 0.
bool wants_diffuse_particles(const Scene& scene, const std::string& style);

}  // namespace dfpbf
