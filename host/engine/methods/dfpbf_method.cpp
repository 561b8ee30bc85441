#include "engine/methods/dfpbf_method.h"

#include "engine/methods/step_phases.h"

namespace dfpbf {

namespace {

// Algorithm A4: alpha once a step (eq. 11), shared by both solvers (eq. 19).
class DfpbfMethod final : public TimeStepMethod {
 public:
  explicit DfpbfMethod(const Scene& scene)
      : solver_(scene.solver), density_(density_params(scene, true, false, false)) {}

  void substep(SubstepContext& c) override {
    predict_and_find_neighbours(c);
    {
      PhaseScope t(c.backend, Phase::alpha);
      c.backend.compute_alpha(density_.epsilon);
    }
    solve_density(c, solver_, density_);
    update_velocities(c, solver_);
    solve_divergence(c, solver_);
    finish_substep(c);
  }

 private:
  SolverSettings solver_;
  DensityParams density_;
};

}  // namespace

std::unique_ptr<TimeStepMethod> make_dfpbf_method(const Scene& scene) { return std::make_unique<DfpbfMethod>(scene); }

}  // namespace dfpbf
