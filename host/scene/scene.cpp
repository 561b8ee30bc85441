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

bool uses_equality_constraint(Method m) { return m == Method::pbf || m == Method::rpbf; }

// The "r" methods are the relaxed ones (paper Table 2, eq. 13 and 21); 0.1 is the paper's value.
double default_omega(Method m) {
  return (m == Method::rpbf || m == Method::rdfpbf) ? 0.1 : 0.0;
}

// DFPBF's inequality constraint only needs alpha kept finite (docs/physics.md); PBF's equality
// constraint also pulls under-dense surface particles inward and needs Macklin & Mueller's
// constraint-force mixing to stay stable.
double default_epsilon(Method m) { return uses_equality_constraint(m) ? 0.5 : 0.01; }

}  // namespace dfpbf
