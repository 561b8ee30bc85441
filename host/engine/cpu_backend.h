// The CPU backend: it owns the particle arrays and runs each phase of cuda/phases/ with the
// OpenMP launcher of parallel_for.h; the CUDA backend runs the same functors.
#pragma once

#include "cuda/physics/chebyshev.cuh"
#include "cuda/physics/grid_cell.cuh"
#include "cuda/physics/neighbourhood.cuh"
#include "engine/cpu_diffuse.h"
#include "engine/backend.h"
#include "engine/counting_sort_grid_cpu.h"
#include "engine/cpu_coarse_correction.h"

#include <chrono>

namespace dfpbf {

class CpuBackend final : public Backend {
 public:
  CpuBackend(const EngineConfig& config, const FluidState& fluid, const BoundarySet& boundary);
  // The container's boundary at rest, prepared here (prepare_boundary): for tests.
  CpuBackend(const EngineConfig& config, const std::vector<Vec3>& fluid_x, const std::vector<Vec3>& fluid_v,
             const std::vector<Vec3>& boundary_x);

  std::string name() const override;
  uint32_t fluid_count() const override { return static_cast<uint32_t>(x_.size()); }
  uint32_t boundary_count() const override { return static_cast<uint32_t>(boundary_.x.size()); }

  void predict(float dt) override;
  ParticleFault build_neighbourhoods() override;
  void compute_alpha(float epsilon) override;
  void start_density_solve(float omega) override;
  double coarse_density_correction() override;
  DensityIterationResult density_iteration(const DensityParams& p) override;
  void clamp_to_bodies(float dt) override;
  void update_velocities(float dt) override;
  void apply_viscosity(float dt, float nu) override;
  void apply_wind(const WindStep& wind) override;
  double velocity_iteration(float dt, float omega) override;
  void compute_density_and_alpha(float epsilon) override;
  void accelerate(float dt) override;
  void advect(float dt) override;
  void dfsph_start(DfsphSolver which, float dt, float carry, float omega) override;
  DensityIterationResult dfsph_iteration(DfsphSolver which, float dt, float omega) override;
  void accumulate_body_impulses(float dt) override;
  std::vector<BodyImpulse> take_body_impulses() override;
  void set_boundary(const BoundarySet& boundary) override {
    boundary_ = boundary;
    rest_ = boundary;
    poses_.assign(boundary.body_count, BodyPose{});
  }
  void set_body_poses(const std::vector<BodyPose>& poses) override;
  FinishResult finish_step() override;
  BoundReport take_bound_report(bool with_particle) override;
  double max_speed() override;

  void phase_begin(Phase p) override;
  void phase_end(Phase p) override;
  std::array<double, kPhaseCount> take_phase_times() override;

  void download(std::vector<Vec3>& x, std::vector<Vec3>& v, std::vector<uint32_t>& id) override;
  void download_densities(std::vector<float>& density_ratio) override { density_ratio = density_; }
  double time_bare_neighbour_pass(int repeats) override;
  void download_neighbour_lists(std::vector<uint32_t>& fluid_offsets, std::vector<uint32_t>& fluid_indices,
                                std::vector<uint32_t>& boundary_offsets,
                                std::vector<uint32_t>& boundary_indices) override {
    fluid_offsets = fluid_offsets_;
    fluid_indices = fluid_indices_;
    boundary_offsets = boundary_offsets_;
    boundary_indices = boundary_indices_;
  }
  void update_diffuse(const DiffuseParams& p) override;
  void download_diffuse(std::vector<DiffuseParticle>& particles) override { particles = diffuse_.particles(); }

  // Direct access for the tests that feed the engine and the reference the same inputs.
  std::vector<Vec3>& positions() { return x_; }
  std::vector<Vec3>& predicted_positions() { return xp_; }
  std::vector<Vec3>& velocities() { return v_; }
  const std::vector<uint32_t>& ids() const { return id_; }
  const std::vector<float>& alphas() const { return alpha_; }
  const std::vector<float>& lambdas() const { return lambda_; }
  const std::vector<float>& densities() const { return density_; }
  const std::vector<float>& divergences() const { return divergence_; }
  const std::vector<Vec3>& boundary_positions() const { return boundary_.x; }
  const BoundarySet& boundary() const { return boundary_; }
  const std::vector<float>& boundary_volumes() const { return boundary_.volume; }
  const std::vector<uint32_t>& fluid_neighbour_offsets() const { return fluid_offsets_; }
  const std::vector<uint32_t>& fluid_neighbour_indices() const { return fluid_indices_; }
  const std::vector<uint32_t>& boundary_neighbour_offsets() const { return boundary_offsets_; }
  const std::vector<uint32_t>& boundary_neighbour_indices() const { return boundary_indices_; }
  const GridGeometry& grid_geometry() const { return config_.grid; }

 private:
  Neighbourhood neighbourhood() const;
  void build_rows();  // the neighbour rows of build_neighbourhoods(), in blocks
  CpuDiffuse diffuse_;
  void correct_positions(const float* lambda, TensileCorrection scorr, float omega);
  ParticleFault fault_at(uint32_t k, const std::vector<Vec3>& positions) const;
  template <class T>
  void reorder(std::vector<T>& a, std::vector<T>& scratch);

  EngineConfig config_;
  CountingSortGridCpu fluid_grid_;
  // Fluid particles, in grid order after the first build_neighbourhoods().
  std::vector<Vec3> x_, xp_, v_, delta_;
  std::vector<uint32_t> id_;
  std::vector<float> alpha_, lambda_, density_, divergence_;
  // Warm start: the carried share of the last step's multipliers still unspent, and the sum of
  // this step's applied multipliers (carried share included), both in grid order; empty when off.
  std::vector<float> carried_, multiplier_sum_;
  // Forces on bodies (config.collect_body_forces): the multipliers as applied, summed over the
  // sub-step, and the impulses since the last take.
  std::vector<float> lambda_sum_, velocity_lambda_sum_;
  // DFSPH's summed multipliers of each solver, kept for the next step's warm start (they follow
  // the grid sort); empty until a DFSPH solve first runs.
  std::array<std::vector<float>, 2> dfsph_sum_;
  // Chebyshev acceleration (config.chebyshev_rho > 0): x* of the iteration before last and at the
  // start of this one, and where the solve's weights stand.
  std::vector<Vec3> chebyshev_before_last_, chebyshev_start_;
  ChebyshevSchedule chebyshev_{};
  CpuCoarseCorrection coarse_;
  // The body clamp's pushes of this sub-step and their bodies (forces collected only); emptied
  // when accumulate_body_impulses() has taken them.
  std::vector<Vec3> push_;
  std::vector<uint32_t> push_body_;
  std::vector<BodyImpulse> impulses_;
  std::vector<float> scratch_float_;
  std::vector<Vec3> scratch_vec_, scratch_vec2_;
  std::vector<uint32_t> scratch_id_;
  BoundarySet boundary_;
  BoundarySet rest_;  // the set as given: set_body_poses moves it
  std::vector<BodyPose> poses_;  // by body id, as set_body_poses last gave them (the body clamp's)
  // Neighbour sets of the step (compressed rows).
  std::vector<uint32_t> fluid_offsets_, fluid_indices_, boundary_offsets_, boundary_indices_;
  // The count phase's scratch rows (grid_phases.cuh, RowScratch): a row longer than its capacity
  // is walked again by the fill, so these only set the speed.
  static constexpr uint32_t kRowBlock = 16384;  // the capacities: grid_phases.cuh
  std::vector<uint32_t> row_scratch_fluid_, row_scratch_boundary_;
  // density_ holds rho / rho0 at the current x* (compute_alpha() formed it, nothing moved since).
  bool density_current_ = false;

  // The trust region's shortened corrections since the last report, and the lowest grid index
  // among them (grid order changes only between steps, so it names one particle).
  uint32_t bound_count_ = 0;
  uint32_t bound_first_ = 0xffffffffu;

  std::array<double, kPhaseCount> phase_ms_{};
  std::array<std::chrono::steady_clock::time_point, kPhaseCount> phase_start_{};
};

}  // namespace dfpbf
