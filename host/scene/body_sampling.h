// Turns the scene's rigid bodies into boundary particles (paper section 4.2): each mesh, placed,
// moved inwards by 0.65 r (body_layer_inset) and Poisson-disk sampled at its own spacing (bodies[i].spacing), so
// that the fluid, which under load keeps about 1.3 r from a boundary particle layer, leaves the
// mesh's own volume free (docs/physics.md, "Rigid bodies"). Used by the engine and the reference
// alike.
#pragma once

#include "scene/sampling.h"
#include "scene/scene.h"

namespace dfpbf {

// Appends every body's samples to state.boundary_positions (body ids to boundary_bodies) and its
// description to state.bodies. Throws SceneError naming the scene and the body's key where a mesh
// cannot be read or sampled. Fluid particles whose lattice point lies inside a body (or within
// 1.5 r of its samples) are removed, so that a body placed in the water displaces it.
void sample_bodies(const Scene& scene, InitialState& state);

// How far a body's layer lies inside its mesh, m: 0.65 r (docs/physics.md, "Rigid bodies", says
// why). The contacts use it too: two bodies touch where their layers come within twice this.
double body_layer_inset(double particle_radius);

}  // namespace dfpbf
