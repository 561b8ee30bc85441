// The time-step methods by name, each with its defaults (docs/architecture.md, "How to add a
// method"). The scene loader fills a scene's omitted solver.omega and solver.epsilon from here and
// refuses a method it does not list; Simulation builds the scene's method from here. A registry
// is a value: builtin_methods() lists the engine's own, and a caller (a test, a tool) may copy it
// and add its own entries.
#pragma once

#include <memory>
#include <string>
#include <vector>

namespace dfpbf {

class TimeStepMethod;
struct Scene;

struct MethodDefaults {
  double omega;    // relaxation factor of eq. (13) and (21)
  double epsilon;  // the alpha denominator's regulariser, in units of D0 (docs/physics.md)
};

using MethodFactory = std::unique_ptr<TimeStepMethod> (*)(const Scene& scene);

struct MethodEntry {
  std::string name;
  std::string summary;  // one line: what it is and which solvers it runs
  MethodDefaults defaults;
  bool velocity_solver;  // runs a velocity (divergence) solver, so solver.*velocity* keys matter
  // Couples rigid bodies (the body clamp and the bodies' forces are written for the
  // position-based step); the loader refuses a scene with bodies for a method without.
  bool rigid_bodies;
  MethodFactory make;
};

class MethodRegistry {
 public:
  // Throws std::invalid_argument when the name is taken or empty, or the factory is null.
  void add(MethodEntry entry);
  const MethodEntry* find(const std::string& name) const;  // null when not listed
  std::vector<std::string> names() const;                 // in the order they were added
  const std::vector<MethodEntry>& entries() const { return entries_; }

 private:
  std::vector<MethodEntry> entries_;
};

// PBF, RPBF, DFPBF, rDFPBF, pbf_equality and DFSPH (method_registry.cpp).
const MethodRegistry& builtin_methods();

}  // namespace dfpbf
