// The CPU backend: OpenMP loops, each a thin wrapper around the per-particle functions of
// cuda/physics/ that the CUDA backend runs too.
#pragma once

#include "cuda/physics/density_constraint.cuh"
#include "cuda/physics/grid_cell.cuh"
#include "cuda/physics/neighbourhood.cuh"
#include "engine/backend.h"
#include "engine/counting_sort_grid_cpu.h"

#include <chrono>
#include <limits>

namespace dfpbf {

class CpuBackend final : public Backend {
 public:
  CpuBackend(const EngineConfig& config, const std::vector<Vec3>& fluid_x, const std::vector<Vec3>& fluid_v,
             const std::vector<Vec3>& boundary_x);

  std::string name() const override;
  uint32_t fluid_count() const override { return static_cast<uint32_t>(x_.size()); }
  uint32_t boundary_count() const override { return static_cast<uint32_t>(bx_.size()); }

  void predict(float dt) override;
  ParticleFault build_neighbourhoods() override;
  void compute_alpha(float epsilon) override;
  void start_density_solve(float omega) override;
  DensityIterationResult density_iteration(const DensityParams& p) override;
  void update_velocities(float dt) override;
  void apply_viscosity(float dt, float nu) override;
  void apply_wind(const WindStep& wind) override;
  double velocity_iteration(float dt, float omega) override;
  FinishResult finish_step() override;
  BoundReport take_bound_report(bool with_particle) override;
  double max_speed() override;

  void phase_begin(Phase p) override;
  void phase_end(Phase p) override;
  std::array<double, kPhaseCount> take_phase_times() override;

  void download(std::vector<Vec3>& x, std::vector<Vec3>& v, std::vector<uint32_t>& id) override;
  void download_densities(std::vector<float>& density_ratio) override;
  double time_bare_neighbour_pass(int repeats) override;
  void download_neighbour_lists(std::vector<uint32_t>& fluid_offsets, std::vector<uint32_t>& fluid_indices,
                                std::vector<uint32_t>& boundary_offsets,
                                std::vector<uint32_t>& boundary_indices) override {
    fluid_offsets = fluid_offsets_;
    fluid_indices = fluid_indices_;
    boundary_offsets = boundary_offsets_;
    boundary_indices = boundary_indices_;
  }

  // Direct access for the tests that feed the engine and the reference the same inputs.
  std::vector<Vec3>& positions() { return x_; }
  std::vector<Vec3>& predicted_positions() { return xp_; }
  std::vector<Vec3>& velocities() { return v_; }
  const std::vector<uint32_t>& ids() const { return id_; }
  const std::vector<float>& alphas() const { return alpha_; }
  const std::vector<float>& lambdas() const { return lambda_; }
  const std::vector<float>& densities() const { return density_; }
  const std::vector<float>& divergences() const { return divergence_; }
  const std::vector<Vec3>& boundary_positions() const { return bx_; }
  const std::vector<float>& boundary_volumes() const { return bvol_; }
  const std::vector<uint32_t>& fluid_neighbour_offsets() const { return fluid_offsets_; }
  const std::vector<uint32_t>& fluid_neighbour_indices() const { return fluid_indices_; }
  const std::vector<uint32_t>& boundary_neighbour_offsets() const { return boundary_offsets_; }
  const std::vector<uint32_t>& boundary_neighbour_indices() const { return boundary_indices_; }
  const GridGeometry& grid_geometry() const { return geometry_; }

 private:
  Neighbourhood neighbourhood() const;
  void apply_delta(std::vector<Vec3>& target, float scale);
  void correct_positions(const float* lambda, TensileCorrection scorr, float omega);

  EngineConfig config_;
  GridGeometry geometry_;
  CountingSortGridCpu fluid_grid_;
  // Fluid particles, in grid order after the first build_neighbourhoods().
  std::vector<Vec3> x_, xp_, v_, delta_;
  std::vector<uint32_t> id_;
  std::vector<float> alpha_, lambda_, density_, divergence_;
  // Warm start: the carried share of the last step's multipliers still unspent, and the sum of
  // this step's applied multipliers (carried share included), both in grid order.
  std::vector<float> carried_, multiplier_sum_;
  std::vector<float> scratch_float_;
  std::vector<Vec3> scratch_vec_;
  std::vector<uint32_t> scratch_id_;
  // Boundary particles, sorted into grid order once.
  std::vector<Vec3> bx_;
  std::vector<float> bvol_;
  std::vector<uint32_t> boundary_cell_start_;
  // Neighbour sets of the step (compressed rows).
  std::vector<uint32_t> fluid_offsets_, fluid_indices_, boundary_offsets_, boundary_indices_;
  std::vector<uint32_t> fluid_count_, boundary_count_;

  // The trust region's shortened corrections since the last report, and the lowest grid index
  // among them (grid order changes only between steps, so it names one particle).
  uint32_t bound_count_ = 0;
  long bound_first_ = std::numeric_limits<long>::max();

  std::array<double, kPhaseCount> phase_ms_{};
  std::array<std::chrono::steady_clock::time_point, kPhaseCount> phase_start_{};
};

}  // namespace dfpbf
