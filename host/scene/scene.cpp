// Names and properties of the scene's enums. The names are the ones the scene files use
// (docs/scenes.md), so to_string(x) read back by the loader gives x again.
#include "scene/scene.h"

namespace dfpbf {

const char* to_string(Method m) {
  switch (m) {
    case Method::pbf: return "pbf";
    case Method::rpbf: return "rpbf";
    case Method::dfpbf: return "dfpbf";
    case Method::rdfpbf: return "rdfpbf";
    case Method::pbf_equality: return "pbf_equality";
  }
  return "?";
}

const char* to_string(KernelKind k) {
  switch (k) {
    case KernelKind::cubic: return "cubic";
    case KernelKind::poly6_spiky: return "poly6_spiky";
  }
  return "?";
}

const char* to_string(TimeStepMode m) {
  switch (m) {
    case TimeStepMode::fixed: return "fixed";
    case TimeStepMode::cfl: return "cfl";
  }
  return "?";
}

bool uses_divergence_solver(Method m) { return m == Method::dfpbf || m == Method::rdfpbf; }

bool uses_equality_constraint(Method m) { return m == Method::pbf_equality; }

bool recomputes_alpha(Method m) { return m == Method::pbf || m == Method::rpbf || m == Method::pbf_equality; }

// The "r" methods are the relaxed ones (paper Table 2, eq. 13 and 21); 0.1 is the paper's value.
double default_omega(Method m) {
  return (m == Method::rpbf || m == Method::rdfpbf) ? 0.1 : 0.0;
}

// DFPBF's alpha is computed once a step and reused, so it must stay finite for a particle that
// had few neighbours then (docs/physics.md). PBF recomputes it every iteration at the current
// positions and takes SPlisHSPlasH's tiny 1e-6. The equality form also pulls under-dense
// surface particles inward and needs Macklin & Mueller's constraint-force mixing to stay stable.
double default_epsilon(Method m) {
  if (m == Method::pbf_equality) return 0.5;
  if (m == Method::pbf || m == Method::rpbf) return 1e-6;
  return 0.01;
}

}  // namespace dfpbf
