// The reference's counterpart of each engine method (host/engine/method_registry.cpp): which
// constraint it enforces and which solvers run, read literally from docs/physics.md. The
// reference shares no code with the engine, so it keeps its own list.
#pragma once

#include <string>
#include <vector>

namespace dfpbf::reference {

struct ReferenceMethod {
  const char* name;
  bool equality;          // pbf_equality: C_i corrected on both sides of zero
  bool alpha_every_iteration;  // the PBF family, with s_corr where the scene asks for it
  bool velocity_solver;   // DFPBF and rDFPBF run Algorithm A2
  bool dfsph = false;     // Bender & Koschier's step instead (reference_dfsph.cpp)
};

// Throws std::invalid_argument naming the method when the reference has no counterpart.
const ReferenceMethod& reference_method(const std::string& name);
std::vector<std::string> reference_method_names();

}  // namespace dfpbf::reference
