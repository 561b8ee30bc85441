// The phases the position-based methods share, each timed as its Phase, so that a method's file
// says only its order (pbf_method.cpp, dfpbf_method.cpp). Algorithm A4's line numbers are the
// paper's.
#pragma once

#include "engine/time_step_method.h"

namespace dfpbf {

// The density constraint's parameters a method passes its backend: epsilon from units of D0 to
// the absolute value, s_corr in the units of lambda (docs/physics.md, step 4.5) where asked for.
DensityParams density_params(const Scene& scene, bool inequality, bool recompute_alpha, bool tensile_correction);

// Times one phase on the backend (its events or clocks) for as long as it lives.
class PhaseScope {
 public:
  PhaseScope(Backend& b, Phase p) : b_(b), p_(p) { b_.phase_begin(p_); }
  ~PhaseScope() { b_.phase_end(p_); }
  PhaseScope(const PhaseScope&) = delete;
  PhaseScope& operator=(const PhaseScope&) = delete;

 private:
  Backend& b_;
  Phase p_;
};

// A4 lines 1-5: v += dt g, x* = x + dt v, then the grid and the neighbour sets at x*.
void predict_and_find_neighbours(SubstepContext& c);
// A4 line 6, Algorithm A1 under its stop rule (solver.density_error, the iteration bounds and
// solver.max_density_error); the warm start first where solver.warm_start > 0; then the body clamp
// (step 4.7).
void solve_density(SubstepContext& c, const SolverSettings& s, const DensityParams& p);
// A4 lines 8-10: v = (x* - x) / dt, the artificial viscosity, the wind.
void update_velocities(SubstepContext& c, const SolverSettings& s);
// A4 line 11, Algorithm A2 under its stop rule (solver.divergence_error and the bounds).
void solve_divergence(SubstepContext& c, const SolverSettings& s);
// Step 9: the fluid's impulse on the bodies where it is collected (boundary_reaction.cuh), then
// x = x*, the largest speed, the NaN and escape checks.
void finish_substep(SubstepContext& c);

}  // namespace dfpbf
