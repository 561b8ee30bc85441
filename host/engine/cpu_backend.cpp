#include "engine/cpu_backend.h"

#include "cuda/phases/dfsph_phases.cuh"
#include "cuda/phases/grid_phases.cuh"
#include "cuda/phases/body_clamp_phase.cuh"
#include "cuda/phases/neighbour_row_phases.cuh"
#include "cuda/phases/particle_update_phases.cuh"
#include "engine/boundary_set.h"
#include "engine/parallel_for.h"

#include <omp.h>

#include <algorithm>
#include <limits>

namespace dfpbf {

namespace {
constexpr uint32_t kNone = 0xffffffffu;
}  // namespace

CpuBackend::CpuBackend(const EngineConfig& config, const FluidState& fluid, const BoundarySet& boundary)
    : config_(config), x_(fluid.x), xp_(fluid.x), v_(fluid.v), boundary_(boundary), rest_(boundary),
      poses_(boundary.body_count) {
  const std::size_t n = x_.size();
  if (v_.size() != n) v_.assign(n, Vec3{0, 0, 0});
  id_.resize(n);
  for (std::size_t i = 0; i < n; ++i) id_[i] = static_cast<uint32_t>(i);
  delta_.assign(n, Vec3{0, 0, 0});
  alpha_.assign(n, 0.0f);
  lambda_.assign(n, 0.0f);
  density_.assign(n, 1.0f);
  divergence_.assign(n, 0.0f);
  if (config_.warm_start > 0.0f) {
    carried_.assign(n, 0.0f);
    multiplier_sum_.assign(n, 0.0f);
  }
  if (config_.collect_body_forces) {
    lambda_sum_.assign(n, 0.0f);
    velocity_lambda_sum_.assign(n, 0.0f);
  }
  impulses_.assign(boundary_.body_count, BodyImpulse{});
}

CpuBackend::CpuBackend(const EngineConfig& config, const std::vector<Vec3>& fluid_x, const std::vector<Vec3>& fluid_v,
                       const std::vector<Vec3>& boundary_x)
    : CpuBackend(config, FluidState{fluid_x, fluid_v}, prepare_boundary(config, BoundaryInput{boundary_x, {}, {}, {}})) {}

std::string CpuBackend::name() const {
  return "cpu (OpenMP, " + std::to_string(omp_get_max_threads()) + " threads)";
}

Neighbourhood CpuBackend::neighbourhood() const {
  return Neighbourhood{xp_.data(), NeighbourList{fluid_offsets_.data(), fluid_indices_.data()}, boundary_.x.data(),
                       boundary_.volume.data(), boundary_.moving ? boundary_.v.data() : nullptr,
                       NeighbourList{boundary_offsets_.data(), boundary_indices_.data()}, config_.fluid_volume,
                       config_.kernel};
}

void CpuBackend::predict(float dt) {
  density_current_ = false;
  parallel_for(fluid_count(), PredictPhase{v_.data(), x_.data(), xp_.data(), config_.gravity, dt, config_.clamp});
}

ParticleFault CpuBackend::fault_at(uint32_t k, const std::vector<Vec3>& positions) const {
  ParticleFault f;
  f.found = true;
  f.not_finite = !is_finite(positions[k]) || !is_finite(v_[k]);
  f.id = id_[k];
  f.position = positions[k];
  f.velocity = v_[k];
  return f;
}

template <class T>
void CpuBackend::reorder(std::vector<T>& a, std::vector<T>& scratch) {
  scratch.resize(a.size());
  parallel_for(fluid_count(), GatherPhase<T>{fluid_grid_.permutation().data(), a.data(), scratch.data()});
  a.swap(scratch);
}

// The rows are filled in the grid's scan order, so they do not depend on the number of threads.
ParticleFault CpuBackend::build_neighbourhoods() {
  density_current_ = false;
  const long outside = fluid_grid_.sort(config_.grid, xp_);
  if (outside >= 0) return fault_at(static_cast<uint32_t>(outside), xp_);
  for (auto* a : {&x_, &xp_, &v_}) reorder(*a, scratch_vec_);
  reorder(id_, scratch_id_);
  if (!multiplier_sum_.empty()) reorder(multiplier_sum_, scratch_float_);
  for (std::vector<float>& sum : dfsph_sum_)
    if (!sum.empty()) reorder(sum, scratch_float_);

  build_rows();
  return ParticleFault{};
}

// The rows in blocks of kRowBlock particles: the block's count keeps each particle's hits in a
// scratch row (grid_phases.cuh, RowScratch), the block's offsets follow from its counts, and the
// fill copies the scratch rows into place. Blocks keep the scratch small at any particle count;
// the rows are the same entries in the same order as one walk a particle.
void CpuBackend::build_rows() {
  const uint32_t n = fluid_count();
  const GridView fluid{config_.grid, xp_.data(), fluid_grid_.cell_start().data()};
  const GridView boundary{config_.grid, boundary_.x.data(), boundary_.cell_start.data()};
  const float h2 = config_.kernel.h2;
  fluid_offsets_.resize(n + 1);
  boundary_offsets_.resize(n + 1);
  const uint32_t block = n < kRowBlock ? n : kRowBlock;
  row_scratch_fluid_.resize(std::size_t{block} * kRowScratchFluid);
  row_scratch_boundary_.resize(std::size_t{block} * kRowScratchBoundary);
  uint32_t fluid_total = 0, boundary_total = 0;
  for (uint32_t first = 0; first < n; first += block) {
    const uint32_t count = n - first < block ? n - first : block;
    const RowScratch scratch{row_scratch_fluid_.data(), row_scratch_boundary_.data(), kRowScratchFluid,
                             kRowScratchBoundary};
    uint32_t* const fo = fluid_offsets_.data() + first;
    uint32_t* const bo = boundary_offsets_.data() + first;
    parallel_for_lanes(count, CountNeighboursPhase{fluid, boundary, n, h2, fo, bo, scratch, first});
    for (uint32_t k = 0; k < count; ++k) {
      const uint32_t f = fo[k], b = bo[k];
      fo[k] = fluid_total;
      bo[k] = boundary_total;
      fluid_total += f;
      boundary_total += b;
    }
    fluid_offsets_[first + count] = fluid_total;
    boundary_offsets_[first + count] = boundary_total;
    if (fluid_indices_.size() < fluid_total) fluid_indices_.resize(fluid_total);
    if (boundary_indices_.size() < boundary_total) boundary_indices_.resize(boundary_total);
    parallel_for_lanes(count, FillNeighboursPhase{fluid, boundary, h2, fluid_offsets_.data(), fluid_indices_.data(),
                                                  boundary_offsets_.data(), boundary_indices_.data(), scratch,
                                                  first});
  }
  fluid_offsets_[n] = fluid_total;
  boundary_offsets_[n] = boundary_total;
  fluid_indices_.resize(fluid_total);
  boundary_indices_.resize(boundary_total);
}

// With the densities at x* in the same walk: the first density iteration (or the coarse
// correction) takes them while nothing has moved (density_current_).
void CpuBackend::compute_alpha(float epsilon) {
  parallel_for_lanes(fluid_count(), AlphaDensityPhase{neighbourhood(), epsilon, alpha_.data(), density_.data()});
  density_current_ = true;
}

void CpuBackend::start_density_solve(float omega) {
  chebyshev_ = ChebyshevSchedule{};
  if (config_.warm_start <= 0.0f) return;
  parallel_for(fluid_count(), CarryMultipliersPhase{carried_.data(), multiplier_sum_.data(), config_.warm_start,
                                                     config_.warm_start_floor});
  // The carried multipliers' correction, as one more Jacobi iteration would apply it.
  correct_positions(carried_.data(), TensileCorrection{0.0f, 1.0f, 0.0f}, omega);
}

double CpuBackend::coarse_density_correction() {
  const float h = config_.grid.cell_size;
  const CoarseGrid grid{config_.grid, fluid_grid_.cell_start().data(), boundary_.cell_start.data(),
                        boundary_.body.data(), config_.container_min, config_.container_max, h * h * h / config_.fluid_volume};
  const CoarseCorrectionInput in{grid, neighbourhood(), fluid_count(), config_.coarse_sweeps,
                                 config_.coarse_omega, config_.clamp, config_.max_correction, density_current_};
  const double scale = coarse_.apply(in, xp_.data(), density_.data(), delta_.data(), bound_count_, bound_first_);
  density_current_ = scale == 0.0;  // density holds rho at x* before the move; x* moved if scale > 0
  return scale;
}

// Eq. (12) for every particle from the same positions (Jacobi), then eq. (13).
void CpuBackend::correct_positions(const float* lambda, TensileCorrection scorr, float omega) {
  const uint32_t n = fluid_count();
  density_current_ = false;
  parallel_for_lanes(n, CorrectionPhase{neighbourhood(), lambda, scorr, delta_.data()});
  uint32_t count = 0, first = kNone;
  parallel_for(n, ApplyCorrectionPhase{xp_.data(), delta_.data(), 1.0f + omega, config_.clamp, config_.max_correction,
                                       &count, &first, lambda, lambda_sum_.empty() ? nullptr : lambda_sum_.data()});
  bound_count_ += count;
  bound_first_ = std::min(bound_first_, first);
}

DensityIterationResult CpuBackend::density_iteration(const DensityParams& p) {
  const uint32_t n = fluid_count();
  float* carried = carried_.empty() ? nullptr : carried_.data();
  const DensityLambdaPhase phase{neighbourhood(), p.inequality, p.recompute_alpha, p.epsilon, alpha_.data(),
                                 lambda_.data(), density_.data(), carried, multiplier_sum_.data()};
  // The same bits either way: AlphaDensityPhase formed density_ as density_ratio() does.
  const SumMax s = density_current_ && !p.recompute_alpha ? parallel_reduce(n, LambdaFromDensityPhase{phase})
                                                          : parallel_reduce_lanes(n, phase);
  const bool chebyshev = config_.chebyshev_rho > 0.0f;
  if (chebyshev) {
    chebyshev_start_.resize(n);
    chebyshev_before_last_.resize(n);
    parallel_for(n, CopyPositionsPhase{xp_.data(), chebyshev_start_.data()});
  }
  const double error = n > 0 ? s.sum / static_cast<double>(n) : 0.0;
  correct_positions(lambda_.data(), p.scorr, p.omega);
  if (chebyshev) {
    chebyshev_advance(chebyshev_, error, bound_count_, config_.chebyshev_delay, config_.chebyshev_rho,
                      config_.chebyshev_restart, config_.chebyshev_hold_error);
    parallel_for(n, ChebyshevPhase{xp_.data(), chebyshev_before_last_.data(), chebyshev_start_.data(), &chebyshev_,
                                   config_.clamp});
  }
  return DensityIterationResult{error, n > 0 ? s.max : 1.0};
}

void CpuBackend::clamp_to_bodies(float dt) {
  if (config_.body_clamp_margin <= 0.0f || !boundary_.surfaces || boundary_.surfaces->empty()) return;
  const uint32_t n = fluid_count();
  const bool keep = config_.collect_body_forces;
  if (keep) {
    push_.resize(n);
    push_body_.resize(n);
  }
  parallel_for(n, BodyClampPhase{xp_.data(), x_.data(), boundary_.surfaces->view(), poses_.data(),
                                 config_.body_clamp_margin, dt, keep ? push_.data() : nullptr,
                                 keep ? push_body_.data() : nullptr});
}

void CpuBackend::update_velocities(float dt) {
  parallel_for(fluid_count(), VelocityUpdatePhase{x_.data(), xp_.data(), v_.data(), 1.0f / dt});
}

void CpuBackend::apply_viscosity(float dt, float nu) {
  const uint32_t n = fluid_count();
  parallel_for_lanes(n, ViscosityPhase{neighbourhood(), v_.data(), density_.data(), dt, nu, delta_.data()});
  parallel_for(n, AddScaledPhase{v_.data(), delta_.data(), 1.0f, nullptr, nullptr});
}

void CpuBackend::apply_wind(const WindStep& wind) {
  parallel_for(fluid_count(), WindPhase{v_.data(), xp_.data(), density_.data(), wind});
}

// Algorithm A2, one iteration: C^v and lambda^v, the correction of eq. (20), eq. (21).
double CpuBackend::velocity_iteration(float dt, float omega) {
  const uint32_t n = fluid_count();
  const Neighbourhood nb = neighbourhood();
  const SumMax s = parallel_reduce_lanes(
      n, DivergenceLambdaPhase{nb, v_.data(), alpha_.data(), lambda_.data(), divergence_.data()});
  parallel_for_lanes(n, CorrectionPhase{nb, lambda_.data(), TensileCorrection{0.0f, 1.0f, 0.0f}, delta_.data()});
  float* sums = velocity_lambda_sum_.empty() ? nullptr : velocity_lambda_sum_.data();
  parallel_for(n, AddScaledPhase{v_.data(), delta_.data(), 1.0f + omega, lambda_.data(), sums});
  return n > 0 ? static_cast<double>(dt) * s.sum / static_cast<double>(n) : 0.0;
}

void CpuBackend::compute_density_and_alpha(float epsilon) {
  // [BK17] Algorithm 1 after the neighbour search (one walk for both, as step 3 of DFPBF).
  parallel_for_lanes(fluid_count(), AlphaDensityPhase{neighbourhood(), epsilon, alpha_.data(), density_.data()});
}

void CpuBackend::accelerate(float dt) {
  parallel_for(fluid_count(), AcceleratePhase{v_.data(), config_.gravity, dt});
}

void CpuBackend::advect(float dt) {
  parallel_for(fluid_count(), AdvectPhase{v_.data(), x_.data(), xp_.data(), dt, config_.clamp});
}

void CpuBackend::dfsph_start(DfsphSolver which, float dt, float carry, float omega) {
  const uint32_t n = fluid_count();
  std::vector<float>& sum = dfsph_sum_[static_cast<int>(which)];
  if (sum.size() != n) sum.assign(n, 0.0f);
  const Neighbourhood nb = neighbourhood();
  const float* density = which == DfsphSolver::density ? density_.data() : nullptr;
  parallel_for_lanes(n, DfsphWarmStartPhase{nb, v_.data(), density, dt, carry, sum.data(), lambda_.data()});
  parallel_for_lanes(n, CorrectionPhase{nb, lambda_.data(), TensileCorrection{0.0f, 1.0f, 0.0f}, delta_.data()});
  parallel_for(n, AddScaledPhase{v_.data(), delta_.data(), dfsph_velocity_scale(which == DfsphSolver::density, dt, omega), nullptr, nullptr});
}

// Jacobi like the position-based solvers: every lambda from the same velocities, then every
// correction.
DensityIterationResult CpuBackend::dfsph_iteration(DfsphSolver which, float dt, float omega) {
  const uint32_t n = fluid_count();
  std::vector<float>& sum = dfsph_sum_[static_cast<int>(which)];
  if (sum.size() != n) sum.assign(n, 0.0f);
  const Neighbourhood nb = neighbourhood();
  DensityIterationResult r{0.0, 1.0};
  if (which == DfsphSolver::density) {
    const SumMax s = parallel_reduce_lanes(
        n, DfsphDensityPhase{nb, v_.data(), density_.data(), alpha_.data(), dt, lambda_.data(), sum.data()});
    r = DensityIterationResult{n > 0 ? s.sum / static_cast<double>(n) : 0.0, n > 0 ? s.max : 1.0};
  } else {
    const SumMax s = parallel_reduce_lanes(
        n, DivergenceLambdaPhase{nb, v_.data(), alpha_.data(), lambda_.data(), divergence_.data(), sum.data()});
    r.error = n > 0 ? static_cast<double>(dt) * s.sum / static_cast<double>(n) : 0.0;
  }
  parallel_for_lanes(n, CorrectionPhase{nb, lambda_.data(), TensileCorrection{0.0f, 1.0f, 0.0f}, delta_.data()});
  parallel_for(n, AddScaledPhase{v_.data(), delta_.data(), dfsph_velocity_scale(which == DfsphSolver::density, dt, omega), nullptr, nullptr});
  return r;
}

void CpuBackend::set_body_poses(const std::vector<BodyPose>& poses) {
  boundary_ = posed_boundary(config_, rest_, poses);
  poses_ = poses;
}

// Each body's impulse as a sum over fluid particles in grid order (the same bits every run).
void CpuBackend::accumulate_body_impulses(float dt) {
  if (!config_.collect_body_forces) return;
  const uint32_t n = fluid_count();
  std::vector<Vec3> impulse(n), moment(n);
  for (uint32_t body = 0; body < boundary_.body_count; ++body) {
    const bool pushed = push_.size() == n;  // the body clamp ran in this sub-step
    parallel_for_lanes(n, BoundaryReactionPhase{neighbourhood(), boundary_.body.data(), body, lambda_sum_.data(),
                                                velocity_lambda_sum_.data(), config_.particle_mass, 1.0f / dt,
                                                impulse.data(), moment.data(), pushed ? push_.data() : nullptr,
                                                pushed ? push_body_.data() : nullptr});
    for (int axis = 0; axis < 3; ++axis) {
      const auto component = [axis](const Vec3& v) { return axis == 0 ? v.x : axis == 1 ? v.y : v.z; };
      const SumMax j = ordered_sum_max(n, [&](std::size_t i) { return SumMax{component(impulse[i]), 0.0}; });
      const SumMax m = ordered_sum_max(n, [&](std::size_t i) { return SumMax{component(moment[i]), 0.0}; });
      impulses_[body].impulse[axis] += j.sum;
      impulses_[body].moment[axis] += m.sum;
    }
  }
  std::fill(lambda_sum_.begin(), lambda_sum_.end(), 0.0f);
  std::fill(velocity_lambda_sum_.begin(), velocity_lambda_sum_.end(), 0.0f);
  push_.clear();
}

std::vector<BodyImpulse> CpuBackend::take_body_impulses() {
  if (!config_.collect_body_forces) return {};
  std::vector<BodyImpulse> out = impulses_;
  impulses_.assign(boundary_.body_count, BodyImpulse{});
  return out;
}

// After finish_step the state is x_ (still in the order of the step's grid and rows).
void CpuBackend::update_diffuse(const DiffuseParams& p) {
  if (fluid_offsets_.size() != fluid_count() + 1) return;  // no step yet: no rows, no grid
  Neighbourhood nb = neighbourhood();
  nb.x = x_.data();
  const GridView grid{config_.grid, x_.data(), fluid_grid_.cell_start().data()};
  diffuse_.update(p, nb, grid, v_.data(), id_.data(), fluid_count());
}

FinishResult CpuBackend::finish_step() {
  x_.swap(xp_);  // xp_ keeps its storage for the next predict, which overwrites it
  const float m = config_.domain_margin;
  uint32_t fault = kNone;
  const SumMax s = parallel_reduce(fluid_count(), FinishCheckPhase{x_.data(), v_.data(), config_.container_min - Vec3{m, m, m},
                                                                  config_.container_max + Vec3{m, m, m}, &fault});
  FinishResult r{x_.empty() ? 0.0 : std::max(0.0, s.max), ParticleFault{}};
  if (fault != kNone) r.fault = fault_at(fault, x_);
  return r;
}

BoundReport CpuBackend::take_bound_report(bool with_particle) {
  BoundReport r;
  r.count = bound_count_;
  if (with_particle && r.count > 0 && bound_first_ < fluid_count()) {
    const uint32_t k = bound_first_;
    r.id = id_[k];
    r.position = x_[k];
    r.density_ratio = density_[k];
    r.alpha = alpha_[k];
    r.fluid_neighbours = fluid_offsets_[k + 1] - fluid_offsets_[k];
    r.boundary_neighbours = boundary_offsets_[k + 1] - boundary_offsets_[k];
  }
  bound_count_ = 0;
  bound_first_ = kNone;
  return r;
}

double CpuBackend::max_speed() {
  const SumMax s = ordered_sum_max(v_.size(), [&](std::size_t i) { return SumMax{0.0, static_cast<double>(length(v_[i]))}; });
  return v_.empty() ? 0.0 : s.max;
}

void CpuBackend::phase_begin(Phase p) { phase_start_[static_cast<int>(p)] = std::chrono::steady_clock::now(); }

void CpuBackend::phase_end(Phase p) {
  const auto d = std::chrono::steady_clock::now() - phase_start_[static_cast<int>(p)];
  phase_ms_[static_cast<int>(p)] += std::chrono::duration<double, std::milli>(d).count();
}

std::array<double, kPhaseCount> CpuBackend::take_phase_times() {
  const auto t = phase_ms_;
  phase_ms_.fill(0.0);
  return t;
}

void CpuBackend::download(std::vector<Vec3>& x, std::vector<Vec3>& v, std::vector<uint32_t>& id) {
  x = x_;
  v = v_;
  id = id_;
}

double CpuBackend::time_bare_neighbour_pass(int repeats) {
  const GridView fluid{config_.grid, xp_.data(), fluid_grid_.cell_start().data()};
  std::vector<float> out(xp_.size());
  std::vector<double> times;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    parallel_for(fluid_count(), BareNeighbourPhase{fluid, config_.kernel, out.data()});
    times.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(times.begin(), times.end());
  return times.empty() ? 0.0 : times[times.size() / 2];
}

}  // namespace dfpbf
