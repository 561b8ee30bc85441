// The engine's own methods. One line a method: its name, what it is, its defaults, whether it
// runs a velocity solver, and its factory (the method's file in methods/).
#include "engine/method_registry.h"

#include "engine/methods/dfpbf_method.h"
#include "engine/methods/dfsph_method.h"
#include "engine/methods/pbf_method.h"

#include <stdexcept>

namespace dfpbf {

void MethodRegistry::add(MethodEntry entry) {
  if (entry.name.empty()) throw std::invalid_argument("a method needs a name");
  if (!entry.make) throw std::invalid_argument("method " + entry.name + " has no factory");
  if (find(entry.name)) throw std::invalid_argument("method " + entry.name + " is registered already");
  entries_.push_back(std::move(entry));
}

const MethodEntry* MethodRegistry::find(const std::string& name) const {
  for (const MethodEntry& e : entries_)
    if (e.name == name) return &e;
  return nullptr;
}

std::vector<std::string> MethodRegistry::names() const {
  std::vector<std::string> out;
  for (const MethodEntry& e : entries_) out.push_back(e.name);
  return out;
}

// epsilon (units of D0): DFPBF's alpha is computed once a step and reused, so it must stay
// finite for a particle that had few neighbours then; PBF recomputes it every iteration and
// takes SPlisHSPlasH's 1e-6; the equality form also pulls under-dense surface particles inward
// and needs Macklin & Mueller's constraint-force mixing (docs/physics.md). omega: the "r"
// methods are the relaxed ones (paper Table 2, eq. 13 and 21), 0.1 the paper's value. DFSPH
// computes its factor once a step as DFPBF does, so it takes DFPBF's epsilon (SPlisHSPlasH
// instead zeroes the factor of a particle whose denominator is below 1e-5).
const MethodRegistry& builtin_methods() {
  static const MethodRegistry registry = [] {
    MethodRegistry r;
    r.add({"pbf", "PBF as the field runs it: C clamped at zero, alpha every iteration, no velocity solver",
           {0.0, 1e-6}, false, true, make_pbf_method});
    r.add({"rpbf", "PBF with the relaxation of eq. (13)", {0.1, 1e-6}, false, true, make_pbf_method});
    r.add({"dfpbf", "the paper's DFPBF: inequality density constraint, alpha once a step, velocity solver",
           {0.0, 0.01}, true, true, make_dfpbf_method});
    r.add({"rdfpbf", "DFPBF with the relaxation of eq. (13) and (21) (the paper's rDFPBF)", {0.1, 0.01}, true,
           true, make_dfpbf_method});
    r.add({"pbf_equality", "Macklin & Mueller 2013: the equality density constraint, alpha every iteration",
           {0.0, 0.5}, false, true, make_pbf_equality_method});
    r.add({"dfsph",
           "Bender & Koschier's DFSPH: divergence and constant-density solvers on the velocities, warm started; "
           "no rigid bodies",
           {0.0, 0.01}, true, false, make_dfsph_method});
    return r;
  }();
  return registry;
}

}  // namespace dfpbf
