#include "engine/cpu_backend.h"

#include "cuda/physics/artificial_viscosity.cuh"
#include "cuda/physics/bare_neighbour_pass.cuh"
#include "cuda/physics/boundary_volume.cuh"
#include "cuda/physics/correction_bound.cuh"
#include "cuda/physics/density_constraint.cuh"
#include "cuda/physics/divergence_constraint.cuh"
#include "cuda/physics/time_integration.cuh"
#include "engine/block_reduction.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace dfpbf {

namespace {

// Builds compressed neighbour rows: count, exclusive scan, fill. The fill order is the grid's
// scan order, so the rows do not depend on the number of threads.
template <class Visit>
void build_rows(long n, std::vector<uint32_t>& counts, std::vector<uint32_t>& offsets,
                std::vector<uint32_t>& indices, Visit visit) {
  counts.resize(static_cast<std::size_t>(n));
#pragma omp parallel for schedule(static)
  for (long i = 0; i < n; ++i) {
    uint32_t c = 0;
    visit(static_cast<uint32_t>(i), [&](uint32_t) { ++c; });
    counts[static_cast<std::size_t>(i)] = c;
  }
  offsets.resize(static_cast<std::size_t>(n) + 1);
  offsets[0] = 0;
  for (long i = 0; i < n; ++i) offsets[static_cast<std::size_t>(i) + 1] = offsets[static_cast<std::size_t>(i)] + counts[static_cast<std::size_t>(i)];
  indices.resize(offsets.back());
#pragma omp parallel for schedule(static)
  for (long i = 0; i < n; ++i) {
    uint32_t k = offsets[static_cast<std::size_t>(i)];
    visit(static_cast<uint32_t>(i), [&](uint32_t j) { indices[k++] = j; });
  }
}

}  // namespace

CpuBackend::CpuBackend(const EngineConfig& config, const std::vector<Vec3>& fluid_x,
                       const std::vector<Vec3>& fluid_v, const std::vector<Vec3>& boundary_x)
    : config_(config),
      geometry_(make_solver_grid(config.container_min, config.container_max, config.kernel.h)),
      x_(fluid_x),
      xp_(fluid_x),
      v_(fluid_v) {
  const std::size_t n = x_.size();
  if (v_.size() != n) v_.assign(n, Vec3{0, 0, 0});
  id_.resize(n);
  for (std::size_t i = 0; i < n; ++i) id_[i] = static_cast<uint32_t>(i);
  delta_.assign(n, Vec3{0, 0, 0});
  alpha_.assign(n, 0.0f);
  lambda_.assign(n, 0.0f);
  density_.assign(n, 1.0f);
  divergence_.assign(n, 0.0f);
  carried_.assign(n, 0.0f);
  multiplier_sum_.assign(n, 0.0f);

  // Boundary particles never move: sort them into cell order and weigh them once.
  CountingSortGridCpu boundary_grid;
  const long outside = boundary_grid.sort(geometry_, boundary_x);
  if (outside >= 0) {
    // The sampler puts boundary particles on the container; one outside means a broken scene.
    throw std::runtime_error("boundary particle " + std::to_string(outside) + " lies outside the grid");
  }
  gather(boundary_grid.permutation(), boundary_x, bx_);
  boundary_cell_start_ = boundary_grid.cell_start();
  bvol_.resize(bx_.size());
  const GridView bview{geometry_, bx_.data(), boundary_cell_start_.data()};
  const long nb = static_cast<long>(bx_.size());
#pragma omp parallel for schedule(static)
  for (long b = 0; b < nb; ++b) bvol_[static_cast<std::size_t>(b)] = config_.boundary_volume_scale * boundary_volume(static_cast<uint32_t>(b), bview, config_.kernel);
}

std::string CpuBackend::name() const {
  return "cpu (OpenMP, " + std::to_string(omp_get_max_threads()) + " threads)";
}

Neighbourhood CpuBackend::neighbourhood() const {
  return Neighbourhood{xp_.data(), NeighbourList{fluid_offsets_.data(), fluid_indices_.data()}, bx_.data(),
                       bvol_.data(), NeighbourList{boundary_offsets_.data(), boundary_indices_.data()},
                       config_.fluid_volume, config_.kernel};
}

void CpuBackend::predict(float dt) {
  const long n = static_cast<long>(x_.size());
  const Vec3 g = config_.gravity;
  const ContainerClamp clamp = config_.clamp;
#pragma omp parallel for schedule(static)
  for (long i = 0; i < n; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    predict_position(v_[k], x_[k], xp_[k], g, dt, clamp);
  }
}

ParticleFault CpuBackend::build_neighbourhoods() {
  ParticleFault fault;
  const long outside = fluid_grid_.sort(geometry_, xp_);
  if (outside >= 0) {
    const std::size_t k = static_cast<std::size_t>(outside);
    fault.found = true;
    fault.not_finite = !is_finite(xp_[k]) || !is_finite(v_[k]);
    fault.id = id_[k];
    fault.position = xp_[k];
    fault.velocity = v_[k];
    return fault;
  }
  const auto& perm = fluid_grid_.permutation();
  gather(perm, x_, scratch_vec_); x_.swap(scratch_vec_);
  gather(perm, xp_, scratch_vec_); xp_.swap(scratch_vec_);
  gather(perm, v_, scratch_vec_); v_.swap(scratch_vec_);
  gather(perm, id_, scratch_id_); id_.swap(scratch_id_);
  gather(perm, multiplier_sum_, scratch_float_); multiplier_sum_.swap(scratch_float_);

  const long n = static_cast<long>(xp_.size());
  const float h2 = config_.kernel.h2;
  const GridView fluid_view{geometry_, xp_.data(), fluid_grid_.cell_start().data()};
  const GridView boundary_view{geometry_, bx_.data(), boundary_cell_start_.data()};
  const Vec3* xp = xp_.data();
  build_rows(n, fluid_count_, fluid_offsets_, fluid_indices_, [&](uint32_t i, auto&& emit) {
    for_each_point_near(fluid_view, xp[i], h2, [&](uint32_t j) { if (j != i) emit(j); });
  });
  build_rows(n, boundary_count_, boundary_offsets_, boundary_indices_, [&](uint32_t i, auto&& emit) {
    for_each_point_near(boundary_view, xp[i], h2, emit);
  });
  return fault;
}

void CpuBackend::compute_alpha(float eps) {
  const Neighbourhood nb = neighbourhood();
  const long n = static_cast<long>(xp_.size());
#pragma omp parallel for schedule(static)
  for (long i = 0; i < n; ++i) alpha_[static_cast<std::size_t>(i)] = alpha_factor(static_cast<uint32_t>(i), nb, eps);
}

void CpuBackend::apply_delta(std::vector<Vec3>& target, float scale) {
  const long n = static_cast<long>(target.size());
#pragma omp parallel for schedule(static)
  for (long i = 0; i < n; ++i) target[static_cast<std::size_t>(i)] += scale * delta_[static_cast<std::size_t>(i)];
}

void CpuBackend::start_density_solve(float omega) {
  const long n = static_cast<long>(xp_.size());
  const float theta = config_.warm_start;
#pragma omp parallel for schedule(static)
  for (long i = 0; i < n; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    carried_[k] = theta * multiplier_sum_[k];
    multiplier_sum_[k] = carried_[k];
  }
  // The carried multipliers' correction, as one more Jacobi iteration would apply it.
  if (theta > 0.0f) correct_positions(carried_.data(), TensileCorrection{0.0f, 1.0f, 0.0f}, omega);
}

// Eq. (12) for every particle from the same positions (Jacobi), then eq. (13),
// x* += (1 + omega) dx, within the trust region and with the container's collision response.
void CpuBackend::correct_positions(const float* lambda, TensileCorrection scorr, float omega) {
  const Neighbourhood nb = neighbourhood();
  const long n = static_cast<long>(xp_.size());
#pragma omp parallel for schedule(static)
  for (long i = 0; i < n; ++i) delta_[static_cast<std::size_t>(i)] = constraint_correction(static_cast<uint32_t>(i), nb, lambda, scorr);
  const float scale = 1.0f + omega;
  const ContainerClamp clamp = config_.clamp;
  const float bound = config_.max_correction;
  long count = 0;
  long first = n;
#pragma omp parallel for schedule(static) reduction(+ : count) reduction(min : first)
  for (long i = 0; i < n; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    bool bounded = false;
    const Vec3 step = bounded_correction(scale * delta_[k], bound, bounded);
    xp_[k] = clamp_to_container(xp_[k] + step, clamp);
    if (bounded) {
      ++count;
      first = std::min(first, i);
    }
  }
  bound_count_ += static_cast<uint32_t>(count);
  if (count > 0 && first < bound_first_) bound_first_ = first;
}

DensityIterationResult CpuBackend::density_iteration(const DensityParams& p) {
  const Neighbourhood nb = neighbourhood();
  const std::size_t n = xp_.size();
  const bool inequality = p.inequality;
  const bool recompute_alpha = p.recompute_alpha;
  const float eps = p.epsilon;
  // Algorithm A1 lines 4-7: density, constraint and lambda, with the error in a fixed order.
  const SumMax s = ordered_sum_max(n, [&](std::size_t i) {
    const uint32_t u = static_cast<uint32_t>(i);
    const float rho = density_ratio(u, nb);
    if (recompute_alpha) alpha_[i] = alpha_factor(u, nb, eps);
    const float c = rho - 1.0f;
    density_[i] = rho;
    lambda_[i] = warm_lambda(c, alpha_[i], inequality, carried_[i]);
    multiplier_sum_[i] += lambda_[i];
    return SumMax{c > 0.0f ? c : 0.0, rho};
  });
  // Lines 8-11: all corrections from the same positions (Jacobi), then the relaxed update.
  correct_positions(lambda_.data(), p.scorr, p.omega);
  return DensityIterationResult{n > 0 ? s.sum / static_cast<double>(n) : 0.0, n > 0 ? s.max : 1.0};
}

void CpuBackend::update_velocities(float dt) {
  const long n = static_cast<long>(x_.size());
  const float inv_dt = 1.0f / dt;
#pragma omp parallel for schedule(static)
  for (long i = 0; i < n; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    v_[k] = velocity_from_positions(x_[k], xp_[k], inv_dt);
  }
}

void CpuBackend::apply_viscosity(float dt, float nu) {
  const Neighbourhood nb = neighbourhood();
  const long n = static_cast<long>(x_.size());
  const Vec3* v = v_.data();
  const float* rho = density_.data();
#pragma omp parallel for schedule(static)
  for (long i = 0; i < n; ++i) delta_[static_cast<std::size_t>(i)] = viscosity_delta(static_cast<uint32_t>(i), nb, v, rho, dt, nu);
  apply_delta(v_, 1.0f);
}

void CpuBackend::apply_wind(const WindStep& wind) {
  const long n = static_cast<long>(v_.size());
#pragma omp parallel for schedule(static)
  for (long i = 0; i < n; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    v_[k] += wind_velocity_change(xp_[k], density_[k], wind);
  }
}

double CpuBackend::velocity_iteration(float dt, float omega) {
  const Neighbourhood nb = neighbourhood();
  const std::size_t n = xp_.size();
  const Vec3* v = v_.data();
  // Algorithm A2: C^v (eq. 14), lambda^v with the step's alpha (eq. 19), error in a fixed order.
  const SumMax s = ordered_sum_max(n, [&](std::size_t i) {
    const float cv = velocity_divergence(static_cast<uint32_t>(i), nb, v);
    divergence_[i] = cv;
    lambda_[i] = constraint_lambda(cv, alpha_[i], true);
    return SumMax{cv > 0.0f ? cv : 0.0, 0.0};
  });
  const long ln = static_cast<long>(n);
  const float* lambda = lambda_.data();
  const TensileCorrection none{0.0f, 1.0f, 0.0f};
#pragma omp parallel for schedule(static)
  for (long i = 0; i < ln; ++i) delta_[static_cast<std::size_t>(i)] = constraint_correction(static_cast<uint32_t>(i), nb, lambda, none);
  apply_delta(v_, 1.0f + omega);
  return n > 0 ? static_cast<double>(dt) * s.sum / static_cast<double>(n) : 0.0;
}

FinishResult CpuBackend::finish_step() {
  const std::size_t n = x_.size();
  x_.swap(xp_);
  const float m = config_.domain_margin;
  const Vec3 lo = config_.container_min - Vec3{m, m, m};
  const Vec3 hi = config_.container_max + Vec3{m, m, m};
  // The sum slot carries "fault seen" so that the first faulty block is found in order.
  const long blocks = static_cast<long>((n + kReductionBlock - 1) / kReductionBlock);
  std::vector<long> first_fault(static_cast<std::size_t>(blocks), -1);
  std::vector<double> block_max(static_cast<std::size_t>(blocks), 0.0);
#pragma omp parallel for schedule(static)
  for (long b = 0; b < blocks; ++b) {
    const std::size_t begin = static_cast<std::size_t>(b) * kReductionBlock;
    const std::size_t end = std::min(n, begin + kReductionBlock);
    double vmax = 0.0;
    long fault = -1;
    for (std::size_t i = begin; i < end; ++i) {
      const Vec3 p = x_[i];
      const Vec3 v = v_[i];
      const bool ok = is_finite(p) && is_finite(v) && p.x >= lo.x && p.y >= lo.y && p.z >= lo.z &&
                      p.x <= hi.x && p.y <= hi.y && p.z <= hi.z;
      if (!ok && fault < 0) fault = static_cast<long>(i);
      vmax = std::max(vmax, static_cast<double>(length(v)));
    }
    first_fault[static_cast<std::size_t>(b)] = fault;
    block_max[static_cast<std::size_t>(b)] = vmax;
  }
  FinishResult r{0.0, ParticleFault{}};
  for (long b = 0; b < blocks; ++b) {
    r.velocity_max = std::max(r.velocity_max, block_max[static_cast<std::size_t>(b)]);
    const long f = first_fault[static_cast<std::size_t>(b)];
    if (f >= 0 && !r.fault.found) {
      const std::size_t k = static_cast<std::size_t>(f);
      r.fault.found = true;
      r.fault.not_finite = !is_finite(x_[k]) || !is_finite(v_[k]);
      r.fault.id = id_[k];
      r.fault.position = x_[k];
      r.fault.velocity = v_[k];
    }
  }
  // xp_ keeps its storage for the next predict; its values are overwritten there.
  return r;
}

BoundReport CpuBackend::take_bound_report(bool with_particle) {
  BoundReport r;
  r.count = bound_count_;
  if (with_particle && r.count > 0 && bound_first_ < static_cast<long>(x_.size())) {
    const std::size_t k = static_cast<std::size_t>(bound_first_);
    r.id = id_[k];
    r.position = x_[k];
    r.density_ratio = density_[k];
    r.alpha = alpha_[k];
    r.fluid_neighbours = fluid_offsets_[k + 1] - fluid_offsets_[k];
    r.boundary_neighbours = boundary_offsets_[k + 1] - boundary_offsets_[k];
  }
  bound_count_ = 0;
  bound_first_ = std::numeric_limits<long>::max();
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
  const GridView fluid_view{geometry_, xp_.data(), fluid_grid_.cell_start().data()};
  const long n = static_cast<long>(xp_.size());
  std::vector<float> out(xp_.size());
  std::vector<double> times;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
#pragma omp parallel for schedule(static)
    for (long i = 0; i < n; ++i) out[static_cast<std::size_t>(i)] = bare_neighbour_sum(static_cast<uint32_t>(i), fluid_view, config_.kernel);
    times.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(times.begin(), times.end());
  return times.empty() ? 0.0 : times[times.size() / 2];
}

void CpuBackend::download_densities(std::vector<float>& density_ratio) { density_ratio = density_; }

}  // namespace dfpbf
