// The independent CPU reference: a plain, double-precision, literal reading of docs/physics.md
// (the paper's Appendices A, B and D). It shares no physics code with the engine, only the
// scene description, and is the oracle both backends are compared with. Slow on purpose.
#pragma once

#include "reference/reference_rigid_bodies.h"
#include "reference/reference_wind.h"
#include "scene/sampling.h"
#include "scene/scene.h"

#include <glm/vec3.hpp>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace dfpbf::reference {

// Iterations are summed over the step's sub-steps; errors are the last sub-step's.
struct ReferenceStepReport {
  double dt = 0.0;                // the whole step
  int substeps = 1;
  int density_iterations = 0;
  double density_error = 0.0;     // err_k of the last density iteration
  double density_max = 0.0;       // rho_max / rho0 of the last density iteration, largest of any sub-step
  bool density_capped = false;    // a density solve stopped at its cap above eta
  int velocity_iterations = 0;
  double divergence_error = 0.0;  // err^v of the last velocity iteration, NaN for PBF
  double velocity_max = 0.0;
  long bounded_corrections = 0;   // corrections the trust region shortened
  bool wind = false;
};

// Particle i of the reference is fluid particle i of InitialState: ids never change.
class ReferenceSolver {
 public:
  ReferenceSolver(const Scene& scene, const InitialState& initial);

  // One whole step of Algorithm A4 (docs/physics.md steps 0-9). Throws std::runtime_error
  // naming the step and particle on NaN or a particle outside the domain.
  ReferenceStepReport step();

  // The phases, for tests that feed both engine and reference the same inputs. They act on
  // predicted_positions() / velocities() as they stand.
  void find_neighbours();                 // step 2 at the predicted positions
  // Step 2's sets given from outside (fluid and boundary indices of this solver's particles), for
  // tests that feed the engine and the reference the same sets: pairs within rounding of h are in
  // one and not the other, and once the density iterations move them closer they count.
  void set_neighbours(std::vector<std::vector<int>> fluid, std::vector<std::vector<int>> boundary) {
    nf_ = std::move(fluid);
    nb_ = std::move(boundary);
  }
  void compute_alpha();                   // step 3
  void start_density_solve();             // step 4.0, the warm start (nothing when theta = 0)
  double density_iteration();             // step 4.1-4.6 once; returns err_k
  void update_velocities();               // step 5
  void apply_viscosity();                 // step 6
  // step 7 with noise seed s, whatever the pulse, Delta v times `scale` (dt / time.dt)
  void apply_wind(uint32_t seed, double scale = 1.0);
  double velocity_iteration();            // step 8.1-8.5 once; returns err^v_k

  std::vector<glm::dvec3>& positions() { return x_; }
  std::vector<glm::dvec3>& predicted_positions() { return xp_; }
  std::vector<glm::dvec3>& velocities() { return v_; }
  const std::vector<double>& densities() const { return rho_; }        // rho_i / rho0
  const std::vector<double>& alphas() const { return alpha_; }
  const std::vector<double>& lambdas() const { return lambda_; }
  const std::vector<double>& divergence() const { return cv_; }        // C^v_i
  const std::vector<glm::dvec3>& boundary_positions() const { return xb_; }
  const std::vector<double>& boundary_volumes() const { return vb_; }
  // v_b of the boundary particles, zero for the container (static: the positions never move);
  // C^v of step 8.1 sees v_i - v_b. Keep one entry a boundary particle.
  std::vector<glm::dvec3>& boundary_velocities() { return ub_; }
  const std::vector<glm::dvec3>& boundary_velocities() const { return ub_; }
  // The force (N) and the torque about the origin (N m) the fluid exerted on the boundary, all
  // boundary particles one body, over the last step(): the reaction of what the boundary terms of
  // eq. (12)/(13) and eq. (20)/(21) did to the fluid. Each position correction moved fluid
  // particle i by f (1 + omega) lambda_i V_b grad W_ib for boundary neighbour b (f < 1 where the
  // trust region shortened the whole correction), each velocity iteration changed v_i by
  // (1 + omega) lambda^v_i V_b grad W_ib; with m = rho0 V the impulse on b is
  //   J_b = -m (sum of the position changes) / dt_sub - m (sum of the velocity changes),
  // summed over the step's sub-steps and iterations (the warm start's correction included), and
  // F = sum_b J_b / dt of the whole step (with one sub-step: -m sum dx / dt^2 - m sum dv / dt),
  // torque = sum_b x_b x J_b / dt. Zero before the first step.
  glm::dvec3 boundary_force() const { return force_; }
  glm::dvec3 boundary_torque() const { return torque_; }
  // The same split by body (docs/physics.md, "Forces on bodies"): body 0 the container, body
  // k + 1 scene.bodies[k]; the torque about the origin; over the last step(), zero before the
  // first. Throws std::out_of_range for a body the scene does not have.
  glm::dvec3 body_force(std::size_t body) const { return body_force_.at(body); }
  glm::dvec3 body_torque(std::size_t body) const { return body_torque_.at(body); }
  // The body of each boundary particle (InitialState::boundary_bodies; all 0 where it is empty).
  const std::vector<std::uint32_t>& boundary_bodies() const { return body_of_; }
  // One a scene body, in scene order (docs/physics.md, "Rigid bodies"): a dynamic body's pose and
  // motion after the last step()'s body step, a static one's initial pose at rest.
  const std::vector<ReferenceBodyState>& bodies() const { return rigid_.states(); }
  const std::vector<std::vector<int>>& fluid_neighbours() const { return nf_; }
  const std::vector<std::vector<int>>& boundary_neighbours() const { return nb_; }
  double fluid_volume() const { return volume_; }
  // gamma in V_b = gamma / sum_k W_bk: scene.boundary_volume_scale, or the calibrated value
  // (docs/physics.md, "Boundary volume") when scene.boundary_volume_calibrated.
  double boundary_volume_scale() const { return gamma_; }
  double time() const { return time_; }
  long step_index() const { return step_; }
  void set_dt(double dt) { dt_ = dt; }    // the dt the phases use (step() sets it itself)

  // The kernel as the reference evaluates it, for the kernel tests.
  double kernel(const glm::dvec3& r) const;
  glm::dvec3 kernel_gradient(const glm::dvec3& r) const;

 private:
  Scene scene_;
  // Set-up (reference_setup.cpp).
  void init_particle_arrays();
  void init_lattice_constants();                   // volume_, epsilon_, lattice_alpha_magnitude_
  double calibrate_boundary_volume_scale() const;  // needs h_ and volume_ set
  void init_boundary_bodies(const InitialState& initial);  // body_of_ and the per-body sums
  void init_boundary_volumes();                    // gamma_ and vb_
  // eq. (12) for the given multipliers (s_corr where the scene asks for it), and eq. (13) with
  // the container clamp: x*_i += (1 + omega) dx_i.
  void apply_position_correction(const std::vector<double>& lambda, bool use_scorr);
  // Step 4.7: x*_i moved out of the rigid bodies past the nearest body particle's face, its
  // reaction added to the step's impulses.
  void clamp_to_bodies();
  // The boundary's part of fluid particle i's correction for the multiplier lambda (eqs. 12 and
  // 20): push = sum_b V_b lambda grad W_ib, each term also added to `sum` in turn (the order of
  // the equations' sums), and its moment sum_b x_b x (V_b lambda grad W_ib) about the origin.
  // The same terms are also summed by the body of b (`bodies`, in the order first met).
  struct BodyPush {
    std::uint32_t body = 0;
    glm::dvec3 push{0.0}, moment{0.0};
  };
  struct BoundaryPush {
    glm::dvec3 push{0.0}, moment{0.0};
    std::vector<BodyPush> bodies;
  };
  BoundaryPush boundary_push(std::size_t i, double lambda, glm::dvec3& sum) const;
  // Adds the reaction of what the boundary did to one fluid particle (p times `scale`) to this
  // step's impulse on the boundary.
  void add_boundary_reaction(const BoundaryPush& p, double scale);
  // The step driver (reference_solver.cpp).
  void substep(long step_number, const PulseCounter::Blow& blow, ReferenceStepReport& report);
  void move_bodies(double dt);                              // the rigid bodies' step, before step 1
  void predict();                                           // step 1
  void solve_density(ReferenceStepReport& report);          // step 4's loop
  double density_ratio(std::size_t i) const;                // eq. (5) at x*
  // Before step 4's iterations (solver.coarse_correction; reference_coarse.cpp): the coarse
  // pressure problem on the cells of the step's neighbour grid, and the move down its gradient.
  void coarse_correction();
  void move_by(const std::vector<glm::dvec3>& d, double s);  // the coarse move, as a correction is kept
  // x* = weight (x* - before_last) + before_last, within the container (Chebyshev acceleration).
  void extrapolate(const std::vector<glm::dvec3>& before_last, double weight);
  void solve_velocity(ReferenceStepReport& report);         // step 8's loop
  void check_state(long step_number) const;                 // the checks after step 9
  // DFSPH (reference_dfsph.cpp): one sub-step, and its parts.
  void dfsph_substep(ReferenceStepReport& report, const PulseCounter::Blow& blow);
  double dfsph_density_rate(std::size_t i) const;
  double dfsph_source(bool density, std::size_t i) const;
  void dfsph_warm_start(bool density, double share);
  double dfsph_iteration(bool density, double& largest);
  void dfsph_correct_velocities(const std::vector<double>& lambda, bool density);

  double h_ = 0.0, volume_ = 0.0, dt_ = 0.0, time_ = 0.0, gamma_ = 1.0, epsilon_ = 0.0;
  double lattice_alpha_magnitude_ = 0.0;  // 1 / (D0 + eps): the lambda unit of s_corr
  double warm_start_floor_ = -1e300;      // the lowest carried multiplier: -warm_start_cap / D0
  long step_ = 0;
  long bounded_corrections_ = 0;
  std::vector<glm::dvec3> x_, xp_, v_, xb_, ub_;
  glm::dvec3 impulse_{0.0}, angular_impulse_{0.0};  // on the boundary, this step so far
  glm::dvec3 force_{0.0}, torque_{0.0};             // of the last step
  std::vector<std::uint32_t> body_of_;              // body id of each boundary particle
  // Each scene body's placed mesh at t = 0 (the body clamp's; rigid_ poses its vertices).
  std::vector<TriangleMesh> body_meshes_;
  std::vector<glm::dvec3> body_impulse_, body_angular_impulse_;  // by body, this step so far
  std::vector<glm::dvec3> body_force_, body_torque_;             // by body, of the last step
  ReferenceRigidBodies rigid_;
  std::vector<double> vb_, rho_, alpha_, lambda_, cv_;
  std::vector<double> carried_, multiplier_sum_;  // the warm start's, by particle
  std::vector<double> dfsph_sum_[2];              // DFSPH's summed multipliers: divergence, density
  double dfsph_last_dt_ = 0.0;
  std::vector<std::vector<int>> nf_, nb_;
  std::vector<double> coarse_pressure_;  // the coarse correction's pressure, kept for the next step
  PulseCounter wind_pulses_;
};

}  // namespace dfpbf::reference
