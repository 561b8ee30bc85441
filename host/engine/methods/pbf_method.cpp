#include "engine/methods/pbf_method.h"

#include "engine/methods/step_phases.h"

namespace dfpbf {

namespace {

// Algorithm A4 without its alpha phase (the density iterations recompute alpha at the current
// positions, Macklin & Mueller) and without line 11, the velocity solver.
class PbfMethod final : public TimeStepMethod {
 public:
  PbfMethod(const Scene& scene, bool inequality)
      : solver_(scene.solver), density_(density_params(scene, inequality, true, true)) {}

  void substep(SubstepContext& c) override {
    predict_and_find_neighbours(c);
    solve_density(c, solver_, density_);
    update_velocities(c, solver_);
    finish_substep(c);
  }

 private:
  SolverSettings solver_;
  DensityParams density_;
};

}  // namespace

std::unique_ptr<TimeStepMethod> make_pbf_method(const Scene& scene) {
  return std::make_unique<PbfMethod>(scene, true);
}

std::unique_ptr<TimeStepMethod> make_pbf_equality_method(const Scene& scene) {
  return std::make_unique<PbfMethod>(scene, false);
}

}  // namespace dfpbf
