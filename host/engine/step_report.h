// What one step of the driver reports: iterations, errors and the time of each phase.
#pragma once

#include <array>
#include <cmath>

namespace dfpbf {

// The phases of Algorithm A4 as the driver times them.
enum class Phase : int {
  predict = 0,   // gravity and the predicted position (A4 lines 1-3)
  grid,          // counting-sort grid and neighbour lists (A4 lines 4-5)
  alpha,         // the alpha factor, once a step
  density,       // the constant-density solver (Algorithm A1)
  velocity,      // v = (x* - x)/dt (A4 line 8)
  viscosity,     // artificial viscosity, eq. (6)
  wind,          // the stochastic wind field, Algorithm A3 (A4 line 10); ~0 outside its pulses
  divergence,    // the divergence-free solver (Algorithm A2)
  finish,        // x = x*, velocity maximum, NaN and escape checks
  count
};
constexpr int kPhaseCount = static_cast<int>(Phase::count);

inline const char* phase_name(Phase p) {
  switch (p) {
    case Phase::predict: return "predict";
    case Phase::grid: return "grid";
    case Phase::alpha: return "alpha";
    case Phase::density: return "density";
    case Phase::velocity: return "velocity";
    case Phase::viscosity: return "viscosity";
    case Phase::wind: return "wind";
    case Phase::divergence: return "divergence";
    case Phase::finish: return "finish";
    default: return "?";
  }
}

// A step may be made of sub-steps (docs/physics.md, step 0): iterations are summed over them,
// errors are the last sub-step's, density_max the largest of any.
struct StepReport {
  long step = 0;                 // 1 for the first step
  double time = 0.0;             // simulated time at the end of the step, s
  double dt = 0.0;               // the whole step
  int substeps = 1;              // equal sub-steps of dt / substeps
  int density_iterations = 0;
  int velocity_iterations = 0;
  double density_error = 0.0;    // the stop criterion's value in the last density iteration
  double density_max = 0.0;      // largest rho_i / rho0 in the last density iteration of a sub-step
  bool density_capped = false;   // a density solve stopped at its iteration cap above eta
  long bounded_corrections = 0;  // corrections the trust region shortened (correction_bound.cuh)
  double divergence_error = std::nan("");  // last velocity-solver error; NaN for PBF/RPBF
  double velocity_max = 0.0;     // m/s, after the step
  bool wind = false;             // the wind blew in this step (a pulse window, docs/physics.md)
  std::array<double, kPhaseCount> ms{};  // wall time of each phase
  double ms_total = 0.0;
};

}  // namespace dfpbf
