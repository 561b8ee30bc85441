// The fluid particle volume V: chosen so that a particle inside the initial lattice has
// exactly the rest density (docs/physics.md, "Fluid volume").
#pragma once

#include "cuda/physics/sph_kernel.cuh"

namespace dfpbf {

// V = 1 / sum_k W(x_k) over the infinite cubic lattice of the given spacing.
float lattice_fluid_volume(const SphKernel& kernel, float spacing);

// D0 = sum_k |V grad W(x_k)|^2 over the lattice: the alpha denominator (eq. 11) of a particle
// inside the resting lattice, where the first sum vanishes by symmetry. solver.epsilon is
// given in units of D0, so that one value means the same at every particle radius.
float lattice_constraint_denominator(const SphKernel& kernel, float spacing, float fluid_volume);

// gamma such that a particle of a resting lattice (spacing s, volume V) one spacing above a flat
// wall of boundary particles (square grid of spacing b, V_b = gamma / sum_k W_bk) has density
// exactly rho0. Plain Akinci volumes (gamma = 1) make a single layer weigh about 1.4 lattice
// layers, so every resting block would start 6 % compressed at each wall and 20 % at corners.
float calibrated_boundary_volume_scale(const SphKernel& kernel, float fluid_spacing, float boundary_spacing,
                                       float fluid_volume);

}  // namespace dfpbf
