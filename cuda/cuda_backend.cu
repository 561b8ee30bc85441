// The CUDA backend: particle state lives on the GPU for the whole run; every kernel is a thin
// wrapper around the per-particle functions of cuda/physics/ (the CPU backend runs the same
// ones). The host reads back only what the algorithm needs: the stop rules are decided on the
// device and read back once per batch of solver iterations, the neighbour-list length once a
// step, and the output asked for.
#include "engine/cuda_backend.h"

#include "cuda/core/cuda_check.cuh"
#include "cuda/core/device_buffer.cuh"
#include "cuda/counting_sort_grid.cuh"
#include "cuda/ordered_reduction.cuh"
#include "cuda/physics/artificial_viscosity.cuh"
#include "cuda/physics/bare_neighbour_pass.cuh"
#include "cuda/physics/boundary_volume.cuh"
#include "cuda/physics/container_clamp.cuh"
#include "cuda/physics/correction_bound.cuh"
#include "cuda/physics/density_constraint.cuh"
#include "cuda/physics/divergence_constraint.cuh"
#include "cuda/physics/stop_rule.cuh"
#include "cuda/physics/time_integration.cuh"
#include "cuda/render_attributes.cuh"
#include "cuda/warp_lanes.cuh"
#include "cuda/wind_kernel.cuh"
#include "engine/counting_sort_grid_cpu.h"
#include "engine/cuda_tuning.h"

#include <cub/device/device_scan.cuh>

#include <algorithm>
#include <climits>
#include <cstdlib>
#include <string>
#include <type_traits>

namespace dfpbf {

__global__ void reduce_partials_kernel(const SumMaxD* partial, int n, SumMaxD* total) {
  double sum = 0.0, max = -1e300;
  for (int k = threadIdx.x; k < n; k += blockDim.x) {
    sum += partial[k].sum;
    max = partial[k].max > max ? partial[k].max : max;
  }
  block_reduce_store(sum, max, total);
}

namespace {

// One solve (Algorithm A1 or A2) on the device. Every kernel of iteration k runs only while
// k <= last; the reduction of iteration k evaluates the stop rule and sets last = k when the
// solve is done, so the corrections of that iteration still run and the next iteration's
// kernels return at once. The host enqueues iterations in batches and reads this back once a
// batch instead of waiting for every iteration's error.
struct SolveControl {
  int last;
  int unused;
  double error;
  double max;
};

__global__ void start_solve_kernel(SolveControl* c) { *c = SolveControl{INT_MAX, 0, 0.0, 1.0}; }

// partial[0..n) -> total, then the stop rule on error = scale * sum / particles.
__global__ void reduce_and_decide_kernel(const SumMaxD* partial, int n, SumMaxD* total, SolveControl* c, int k,
                                         StopRule rule, double scale, uint32_t particles) {
  if (k > c->last) return;
  double sum = 0.0, max = -1e300;
  for (int b = threadIdx.x; b < n; b += blockDim.x) {
    sum += partial[b].sum;
    max = partial[b].max > max ? partial[b].max : max;
  }
  block_reduce_store(sum, max, total);
  if (threadIdx.x == 0) {
    const SumMaxD t = *total;
    const double error = scale * t.sum / particles;
    c->error = error;
    c->max = t.max;
    // t.max is the largest rho / rho0 in a density solve (and 0 in a divergence solve, whose rule
    // has no largest threshold).
    if (!keep_iterating(rule, error, k + 1, t.max - 1.0)) c->last = k;
  }
}

constexpr int kThreads = kReduceThreads;
inline unsigned blocks_for(uint32_t n) { return (n + kThreads - 1) / kThreads; }
constexpr uint32_t kNone = 0xffffffffu;

// ---- kernels: each one thread per particle around one per-particle function ----

__global__ void predict_kernel(Vec3* v, const Vec3* x, Vec3* xp, uint32_t n, Vec3 g, float dt, ContainerClamp clamp) {
  const uint32_t i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < n) predict_position(v[i], x[i], xp[i], g, dt, clamp);
}

template <class T>
__global__ void gather_kernel(const uint32_t* perm, const T* in, T* out, uint32_t n) {
  const uint32_t i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < n) out[i] = in[perm[i]];
}

__global__ void count_neighbours_kernel(GridView fluid, GridView boundary, uint32_t n, float h2, uint32_t* fluid_count,
                                        uint32_t* boundary_count) {
  const uint32_t i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i > n) return;
  if (i == n) {  // the spare last entry, so that the scan's last value is the total
    fluid_count[n] = 0;
    boundary_count[n] = 0;
    return;
  }
  const Vec3 p = fluid.x[i];
  uint32_t cf = 0, cb = 0;
  for_each_point_near(fluid, p, h2, [&](uint32_t j) { cf += (j != i); });
  for_each_point_near(boundary, p, h2, [&](uint32_t) { ++cb; });
  fluid_count[i] = cf;
  boundary_count[i] = cb;
}

__global__ void fill_neighbours_kernel(GridView fluid, GridView boundary, uint32_t n, float h2,
                                       const uint32_t* fluid_offsets, uint32_t* fluid_indices,
                                       const uint32_t* boundary_offsets, uint32_t* boundary_indices) {
  const uint32_t i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= n) return;
  const Vec3 p = fluid.x[i];
  uint32_t kf = fluid_offsets[i], kb = boundary_offsets[i];
  for_each_point_near(fluid, p, h2, [&](uint32_t j) {
    if (j != i) fluid_indices[kf++] = j;
  });
  for_each_point_near(boundary, p, h2, [&](uint32_t b) { boundary_indices[kb++] = b; });
}

// A kernel that walks neighbour rows runs L threads a particle (WarpLanes<L>). Thread t serves
// particle t / L; the groups past the last particle repeat it, because every lane of a warp
// must take part in the group sums, and write nothing.
template <int L>
struct ParticleLanes {
  uint32_t particle;  // the particle served, in range
  bool writes;        // this thread stores the result (lane 0 of a group with a real particle)
  WarpLanes<L> lanes;
};
template <int L>
__device__ inline ParticleLanes<L> particle_lanes(uint32_t n) {
  const uint32_t t = blockIdx.x * blockDim.x + threadIdx.x;
  const uint32_t i = t / L;
  const uint32_t lane = t % L;
  return ParticleLanes<L>{i < n ? i : n - 1, i < n && lane == 0, WarpLanes<L>{lane}};
}

template <int L>
__global__ void alpha_kernel(Neighbourhood nb, uint32_t n, float eps, float* alpha) {
  const ParticleLanes<L> p = particle_lanes<L>(n);
  const float a = alpha_factor(p.particle, nb, eps, p.lanes);
  if (p.writes) alpha[p.particle] = a;
}

// Algorithm A1 lines 4-7, with the block's share of the error (sum of max(C, 0), max rho).
template <int L>
__global__ void density_lambda_kernel(Neighbourhood nb, uint32_t n, bool inequality, bool recompute_alpha, float eps,
                                      float* alpha, float* lambda, float* density, float* carried,
                                      float* multiplier_sum, SumMaxD* partial, const SolveControl* control, int k) {
  if (k > control->last) return;  // the same for the whole grid
  const ParticleLanes<L> p = particle_lanes<L>(n);
  const float rho = density_ratio(p.particle, nb, p.lanes);
  const float a = recompute_alpha ? alpha_factor(p.particle, nb, eps, p.lanes) : 0.0f;
  double err = 0.0, rmax = -1e300;
  if (p.writes) {
    const uint32_t i = p.particle;
    if (recompute_alpha) alpha[i] = a;
    const float c = rho - 1.0f;
    density[i] = rho;
    float l;
    if (carried) {  // the warm start's buffers exist only when solver.warm_start > 0
      float carry = carried[i];
      l = warm_lambda(c, alpha[i], inequality, carry);
      carried[i] = carry;
      multiplier_sum[i] += l;
    } else {
      l = constraint_lambda(c, alpha[i], inequality);  // = warm_lambda with nothing carried
    }
    lambda[i] = l;
    err = c > 0.0f ? c : 0.0f;
    rmax = rho;
  }
  block_reduce_store(err, rmax, partial);
}

// Eq. (12), or eq. (20) with lambda^v: every correction from the same positions (Jacobi).
template <int L>
__global__ void correction_kernel(Neighbourhood nb, uint32_t n, const float* lambda, TensileCorrection scorr,
                                  Vec3* delta, const SolveControl* control, int k) {
  if (k > control->last) return;
  const ParticleLanes<L> p = particle_lanes<L>(n);
  const Vec3 d = constraint_correction(p.particle, nb, lambda, scorr, p.lanes);
  if (p.writes) delta[p.particle] = d;
}

// The warm start's carried share (docs/physics.md): carried = theta * sum, and the new sum
// starts from it.
__global__ void carry_multipliers_kernel(float* carried, float* multiplier_sum, uint32_t n, float theta) {
  const uint32_t i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= n) return;
  const float c = theta * multiplier_sum[i];
  carried[i] = c;
  multiplier_sum[i] = c;
}

// Line 11: x* += (1 + omega) dx (eq. 13), within the trust region and with the container's
// collision response. A shortened correction is counted (atomics only then, which is rare), and
// the lowest grid index among them kept for the run's log.
__global__ void apply_position_kernel(Vec3* xp, const Vec3* delta, uint32_t n, float scale, ContainerClamp clamp,
                                      float max_correction, uint32_t* bound_count, uint32_t* bound_first,
                                      const SolveControl* control, int k) {
  if (k > control->last) return;
  const uint32_t i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= n) return;
  bool bounded = false;
  const Vec3 step = bounded_correction(scale * delta[i], max_correction, bounded);
  xp[i] = clamp_to_container(xp[i] + step, clamp);
  if (bounded) {
    atomicAdd(bound_count, 1u);
    atomicMin(bound_first, i);
  }
}

// target += scale * delta; inside a solve (control set) only while iteration k runs.
__global__ void add_scaled_kernel(Vec3* target, const Vec3* delta, uint32_t n, float scale,
                                  const SolveControl* control, int k) {
  if (control && k > control->last) return;
  const uint32_t i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < n) target[i] += scale * delta[i];
}

__global__ void velocity_update_kernel(const Vec3* x, const Vec3* xp, Vec3* v, uint32_t n, float inv_dt) {
  const uint32_t i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < n) v[i] = velocity_from_positions(x[i], xp[i], inv_dt);
}

template <int L>
__global__ void viscosity_kernel(Neighbourhood nb, uint32_t n, const Vec3* v, const float* density, float dt, float nu,
                                 Vec3* delta) {
  const ParticleLanes<L> p = particle_lanes<L>(n);
  const Vec3 d = viscosity_delta(p.particle, nb, v, density, dt, nu, p.lanes);
  if (p.writes) delta[p.particle] = d;
}

// Algorithm A2: C^v (eq. 14) and lambda^v (eq. 19) with the step's alpha.
template <int L>
__global__ void divergence_lambda_kernel(Neighbourhood nb, uint32_t n, const Vec3* v, const float* alpha, float* lambda,
                                         float* divergence, SumMaxD* partial, const SolveControl* control, int k) {
  if (k > control->last) return;
  const ParticleLanes<L> p = particle_lanes<L>(n);
  const float cv = velocity_divergence(p.particle, nb, v, p.lanes);
  double err = 0.0;
  if (p.writes) {
    const uint32_t i = p.particle;
    divergence[i] = cv;
    lambda[i] = constraint_lambda(cv, alpha[i], true);
    err = cv > 0.0f ? cv : 0.0f;
  }
  block_reduce_store(err, 0.0, partial);
}

// Step 9's checks: the largest speed, and the first particle (in grid order) that is not finite
// or outside the domain.
__global__ void finish_kernel(const Vec3* x, const Vec3* v, uint32_t n, Vec3 lo, Vec3 hi, SumMaxD* partial,
                              uint32_t* fault) {
  const uint32_t i = blockIdx.x * blockDim.x + threadIdx.x;
  double speed = 0.0;
  if (i < n) {
    const Vec3 p = x[i], u = v[i];
    const bool ok = is_finite(p) && is_finite(u) && p.x >= lo.x && p.y >= lo.y && p.z >= lo.z && p.x <= hi.x &&
                    p.y <= hi.y && p.z <= hi.z;
    if (!ok) atomicMin(fault, i);
    speed = length(u);
  }
  block_reduce_store(0.0, speed, partial);
}

__global__ void bare_pass_kernel(GridView fluid, SphKernel kernel, uint32_t n, float* out) {
  const uint32_t i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < n) out[i] = bare_neighbour_sum(i, fluid, kernel);
}

}  // namespace

std::size_t cuda_backend_bytes_needed(std::size_t fluid, std::size_t boundary, std::size_t cells, bool warm_start,
                                      double neighbours, double boundary_neighbours) {
  const double per_fluid = 4 * sizeof(Vec3)                        // x, x*, v, delta (also the gather's target)
                           + 2 * sizeof(uint32_t)                  // id and its scratch
                           + (warm_start ? 6 : 4) * sizeof(float)  // alpha, lambda, density, divergence (+ 2)
                           + 3 * sizeof(uint32_t)                  // keys, rank, permutation
                           + 2 * sizeof(uint32_t)                  // neighbour offsets (counts scanned in place)
                           + 1.1 * (neighbours + boundary_neighbours) * sizeof(uint32_t);
  const double per_boundary = sizeof(Vec3) + sizeof(float);
  const double per_cell = 2 * sizeof(uint32_t);  // fluid and boundary cell starts
  return static_cast<std::size_t>(per_fluid * fluid + per_boundary * boundary + per_cell * cells) + (64u << 20);
}

class CudaBackend final : public Backend {
 public:
  CudaBackend(const EngineConfig& config, const std::vector<Vec3>& fluid_x, const std::vector<Vec3>& fluid_v,
              const std::vector<Vec3>& boundary_x, int device)
      : config_(config),
        geometry_(make_solver_grid(config.container_min, config.container_max, config.kernel.h)),
        n_(static_cast<uint32_t>(fluid_x.size())) {
    // DFPBF_CUDA_LANES and DFPBF_CUDA_DETERMINISTIC (host/engine/cuda_tuning.h), first, so that a
    // bad value stops the run before any set-up; the latter's 0 skips the per-cell ordering of the
    // sort, to measure its cost.
    const CudaTuning tuning = cuda_tuning_from_environment();
    lanes_ = tuning.lanes;
    deterministic_ = tuning.deterministic;
    grid_.set_deterministic(deterministic_);
    DFPBF_CUDA_CHECK(cudaSetDevice(device));
    cudaDeviceProp prop{};
    DFPBF_CUDA_CHECK(cudaGetDeviceProperties(&prop, device));
    device_name_ = prop.name;
    // Refuse a run that cannot fit, with the numbers.
    std::size_t free_b = 0, total_b = 0;
    DFPBF_CUDA_CHECK(cudaMemGetInfo(&free_b, &total_b));
    const std::size_t need = cuda_backend_bytes_needed(fluid_x.size(), boundary_x.size(), geometry_.cell_count(),
                                                       config.warm_start > 0.0f);
    if (need > free_b) {
      throw std::runtime_error("--backend cuda: the scene needs about " + std::to_string(need >> 20) +
                               " MiB of device memory and " + device_name_ + " has " + std::to_string(free_b >> 20) +
                               " MiB free (" + std::to_string(fluid_x.size()) + " fluid, " +
                               std::to_string(boundary_x.size()) + " boundary particles)");
    }
    DFPBF_CUDA_CHECK(cudaStreamCreate(&stream_));
    for (auto& e : begin_) DFPBF_CUDA_CHECK(cudaEventCreate(&e));
    for (auto& e : end_) DFPBF_CUDA_CHECK(cudaEventCreate(&e));
    DFPBF_CUDA_CHECK(cudaMallocHost(reinterpret_cast<void**>(&host_scalars_), sizeof(HostScalars)));

    // Boundary particles never move: sort and weigh them once, on the host, with the same code
    // as the CPU backend, and upload the result.
    CountingSortGridCpu boundary_grid;
    if (boundary_grid.sort(geometry_, boundary_x) >= 0) throw std::runtime_error("a boundary particle lies outside the grid");
    std::vector<Vec3> bx;
    gather(boundary_grid.permutation(), boundary_x, bx);
    const std::vector<uint32_t>& bstart = boundary_grid.cell_start();
    std::vector<float> bvol(bx.size());
    const GridView bview{geometry_, bx.data(), bstart.data()};
    for (std::size_t b = 0; b < bx.size(); ++b)
      bvol[b] = config_.boundary_volume_scale * boundary_volume(static_cast<uint32_t>(b), bview, config_.kernel);
    upload(bx_, bx);
    upload(bvol_, bvol);
    upload(boundary_cell_start_, bstart);
    boundary_count_ = static_cast<uint32_t>(bx.size());

    upload(x_, fluid_x);
    std::vector<Vec3> v = fluid_v;
    if (v.size() != fluid_x.size()) v.assign(fluid_x.size(), Vec3{0, 0, 0});
    upload(v_, v);
    upload(xp_, fluid_x);
    std::vector<uint32_t> id(n_);
    for (uint32_t i = 0; i < n_; ++i) id[i] = i;
    upload(id_, id);
    delta_.resize(n_);
    for (auto* b : {&alpha_, &lambda_, &density_, &divergence_}) b->resize(n_);
    // The warm start's two floats a particle only where it is on (8 bytes and their traffic in
    // every density iteration otherwise).
    if (config_.warm_start > 0.0f) {
      carried_.resize(n_);
      upload(multiplier_sum_, std::vector<float>(n_, 0.0f));
    }
    scratch_id_.resize(n_);
    fluid_offsets_.resize(n_ + 1);
    boundary_offsets_.resize(n_ + 1);
    partial_.resize(blocks_for(n_ * static_cast<uint32_t>(lanes_)) + 1);
    total_.resize(1);
    control_.resize(1);
    fault_.resize(1);
    bound_.resize(2);
    reset_bound_counters();
    std::vector<float> ones(n_, 1.0f);
    upload(density_, ones);
    DFPBF_CUDA_CHECK(cudaStreamSynchronize(stream_));
  }

  ~CudaBackend() override {
    // Nothing to report from a destructor; the calls cannot fail for valid handles.
    cudaStreamSynchronize(stream_);
    for (auto& e : begin_) cudaEventDestroy(e);
    for (auto& e : end_) cudaEventDestroy(e);
    if (host_scalars_) cudaFreeHost(host_scalars_);
    cudaStreamDestroy(stream_);
  }

  std::string name() const override {
    return "cuda (" + device_name_ + ", " + std::to_string(lanes_) + " threads a particle" +
           (deterministic_ ? "" : ", not deterministic") + ")";
  }
  uint32_t fluid_count() const override { return n_; }
  uint32_t boundary_count() const override { return boundary_count_; }

  void predict(float dt) override {
    if (n_ == 0) return;
    predict_kernel<<<blocks_for(n_), kThreads, 0, stream_>>>(v_.data(), x_.data(), xp_.data(), n_, config_.gravity, dt,
                                                             config_.clamp);
    DFPBF_CUDA_LAUNCHED("predict_kernel");
  }

  ParticleFault build_neighbourhoods() override {
    ParticleFault fault;
    grid_.sort(geometry_, xp_.data(), n_, fault_.data(), stream_);
    DFPBF_CUDA_CHECK(cudaMemcpyAsync(&host_scalars_->fault, fault_.data(), sizeof(uint32_t), cudaMemcpyDeviceToHost, stream_));
    DFPBF_CUDA_CHECK(cudaStreamSynchronize(stream_));
    if (host_scalars_->fault != kNone) return describe_fault(host_scalars_->fault, xp_);
    reorder(x_);
    reorder(xp_);
    reorder(v_);
    const uint32_t* perm = grid_.permutation();
    if (n_ > 0) {
      gather_kernel<<<blocks_for(n_), kThreads, 0, stream_>>>(perm, id_.data(), scratch_id_.data(), n_);
      DFPBF_CUDA_LAUNCHED("gather_kernel<id>");
      id_.swap(scratch_id_);
      if (config_.warm_start > 0.0f) {
        // The warm start's sums follow their particles; divergence_ is free until the divergence
        // solver writes it, so it serves as the gather's target.
        gather_kernel<<<blocks_for(n_), kThreads, 0, stream_>>>(perm, multiplier_sum_.data(), divergence_.data(), n_);
        DFPBF_CUDA_LAUNCHED("gather_kernel<float>");
        multiplier_sum_.swap(divergence_);
      }
    }
    const GridView fluid{geometry_, xp_.data(), grid_.cell_start()};
    const GridView boundary{geometry_, bx_.data(), boundary_cell_start_.data()};
    // Counts go straight into the offset arrays and are scanned in place (CUB allows it).
    count_neighbours_kernel<<<blocks_for(n_ + 1), kThreads, 0, stream_>>>(fluid, boundary, n_, config_.kernel.h2,
                                                                          fluid_offsets_.data(), boundary_offsets_.data());
    DFPBF_CUDA_LAUNCHED("count_neighbours_kernel");
    scan_in_place(fluid_offsets_);
    scan_in_place(boundary_offsets_);
    DFPBF_CUDA_CHECK(cudaMemcpyAsync(&host_scalars_->fluid_total, fluid_offsets_.data() + n_, sizeof(uint32_t),
                                     cudaMemcpyDeviceToHost, stream_));
    DFPBF_CUDA_CHECK(cudaMemcpyAsync(&host_scalars_->boundary_total, boundary_offsets_.data() + n_, sizeof(uint32_t),
                                     cudaMemcpyDeviceToHost, stream_));
    DFPBF_CUDA_CHECK(cudaStreamSynchronize(stream_));
    fluid_indices_.grow(host_scalars_->fluid_total);
    boundary_indices_.grow(host_scalars_->boundary_total);
    if (n_ > 0) {
      fill_neighbours_kernel<<<blocks_for(n_), kThreads, 0, stream_>>>(fluid, boundary, n_, config_.kernel.h2,
                                                                       fluid_offsets_.data(), fluid_indices_.data(),
                                                                       boundary_offsets_.data(), boundary_indices_.data());
      DFPBF_CUDA_LAUNCHED("fill_neighbours_kernel");
    }
    return fault;
  }

  void compute_alpha(float epsilon) override {
    if (n_ == 0) return;
    const Neighbourhood nb = neighbourhood();
    with_lanes([&](auto lanes) {
      constexpr int L = decltype(lanes)::value;
      alpha_kernel<L><<<lane_blocks(), kThreads, 0, stream_>>>(nb, n_, epsilon, alpha_.data());
    });
    DFPBF_CUDA_LAUNCHED("alpha_kernel");
  }

  void start_density_solve(float omega) override {
    if (n_ == 0 || config_.warm_start <= 0.0f) return;
    carry_multipliers_kernel<<<blocks_for(n_), kThreads, 0, stream_>>>(carried_.data(), multiplier_sum_.data(), n_,
                                                                       config_.warm_start);
    DFPBF_CUDA_LAUNCHED("carry_multipliers_kernel");
    // The carried multipliers' correction, as one more Jacobi iteration would apply it.
    const Neighbourhood nb = neighbourhood();
    const TensileCorrection none{0.0f, 1.0f, 0.0f};
    start_solve_kernel<<<1, 1, 0, stream_>>>(control_.data());
    DFPBF_CUDA_LAUNCHED("start_solve_kernel");
    with_lanes([&](auto lanes) {
      constexpr int L = decltype(lanes)::value;
      correction_kernel<L><<<lane_blocks(), kThreads, 0, stream_>>>(nb, n_, carried_.data(), none, delta_.data(),
                                                                    control_.data(), 0);
    });
    DFPBF_CUDA_LAUNCHED("correction_kernel");
    apply_position_kernel<<<blocks_for(n_), kThreads, 0, stream_>>>(xp_.data(), delta_.data(), n_, 1.0f + omega,
                                                                    config_.clamp, config_.max_correction,
                                                                    bound_.data(), bound_.data() + 1, control_.data(), 0);
    DFPBF_CUDA_LAUNCHED("apply_position_kernel");
  }

  DensityIterationResult density_iteration(const DensityParams& p) override {
    const SolveResult r = density_solve(p, one_iteration());
    return DensityIterationResult{r.error, r.max_density};
  }

  SolveResult density_solve(const DensityParams& p, const StopRule& rule) override {
    if (n_ == 0) return SolveResult{1, 0.0, 1.0};
    const Neighbourhood nb = neighbourhood();
    const TensileCorrection scorr = p.scorr;
    const float omega = p.omega;
    const SolveControl* c = control_.data();
    return solve(rule, density_hint_, [&](int k) {
      with_lanes([&](auto lanes) {
        constexpr int L = decltype(lanes)::value;
        density_lambda_kernel<L><<<lane_blocks(), kThreads, 0, stream_>>>(
            nb, n_, p.inequality, p.recompute_alpha, p.epsilon, alpha_.data(), lambda_.data(),
            density_.data(), carried_.data(), multiplier_sum_.data(), partial_.data(), c, k);
      });
      DFPBF_CUDA_LAUNCHED("density_lambda_kernel");
      decide(rule, 1.0, k);
      with_lanes([&](auto lanes) {
        constexpr int L = decltype(lanes)::value;
        correction_kernel<L><<<lane_blocks(), kThreads, 0, stream_>>>(nb, n_, lambda_.data(), scorr, delta_.data(), c, k);
      });
      DFPBF_CUDA_LAUNCHED("correction_kernel");
      apply_position_kernel<<<blocks_for(n_), kThreads, 0, stream_>>>(xp_.data(), delta_.data(), n_, 1.0f + omega,
                                                                      config_.clamp, config_.max_correction,
                                                                      bound_.data(), bound_.data() + 1, c, k);
      DFPBF_CUDA_LAUNCHED("apply_position_kernel");
    });
  }

  void update_velocities(float dt) override {
    if (n_ == 0) return;
    velocity_update_kernel<<<blocks_for(n_), kThreads, 0, stream_>>>(x_.data(), xp_.data(), v_.data(), n_, 1.0f / dt);
    DFPBF_CUDA_LAUNCHED("velocity_update_kernel");
  }

  void apply_viscosity(float dt, float nu) override {
    if (n_ == 0) return;
    const Neighbourhood nb = neighbourhood();
    with_lanes([&](auto lanes) {
      constexpr int L = decltype(lanes)::value;
      viscosity_kernel<L><<<lane_blocks(), kThreads, 0, stream_>>>(nb, n_, v_.data(), density_.data(), dt, nu,
                                                                   delta_.data());
    });
    DFPBF_CUDA_LAUNCHED("viscosity_kernel");
    add_scaled_kernel<<<blocks_for(n_), kThreads, 0, stream_>>>(v_.data(), delta_.data(), n_, 1.0f, nullptr, 0);
    DFPBF_CUDA_LAUNCHED("add_scaled_kernel");
  }

  // The wind (Algorithm A3) at x*, with the densities of the last density iteration.
  void apply_wind(const WindStep& wind) override {
    launch_wind_kernel(v_.data(), xp_.data(), density_.data(), n_, wind, stream_);
  }

  double velocity_iteration(float dt, float omega) override {
    return velocity_solve(dt, omega, one_iteration()).error;
  }

  SolveResult velocity_solve(float dt, float omega, const StopRule& rule) override {
    if (n_ == 0) return SolveResult{1, 0.0, 1.0};
    const Neighbourhood nb = neighbourhood();
    const TensileCorrection none{0.0f, 1.0f, 0.0f};
    const SolveControl* c = control_.data();
    const double scale = static_cast<double>(dt);  // err^v = dt * mean(max(C^v, 0))
    return solve(rule, velocity_hint_, [&](int k) {
      with_lanes([&](auto lanes) {
        constexpr int L = decltype(lanes)::value;
        divergence_lambda_kernel<L><<<lane_blocks(), kThreads, 0, stream_>>>(
            nb, n_, v_.data(), alpha_.data(), lambda_.data(), divergence_.data(), partial_.data(), c, k);
      });
      DFPBF_CUDA_LAUNCHED("divergence_lambda_kernel");
      decide(rule, scale, k);
      with_lanes([&](auto lanes) {
        constexpr int L = decltype(lanes)::value;
        correction_kernel<L><<<lane_blocks(), kThreads, 0, stream_>>>(nb, n_, lambda_.data(), none, delta_.data(), c, k);
      });
      DFPBF_CUDA_LAUNCHED("correction_kernel");
      add_scaled_kernel<<<blocks_for(n_), kThreads, 0, stream_>>>(v_.data(), delta_.data(), n_, 1.0f + omega, c, k);
      DFPBF_CUDA_LAUNCHED("add_scaled_kernel");
    });
  }

  FinishResult finish_step() override {
    x_.swap(xp_);
    FinishResult r{0.0, ParticleFault{}};
    if (n_ == 0) return r;
    const float m = config_.domain_margin;
    DFPBF_CUDA_CHECK(cudaMemsetAsync(fault_.data(), 0xff, sizeof(uint32_t), stream_));
    finish_kernel<<<blocks_for(n_), kThreads, 0, stream_>>>(x_.data(), v_.data(), n_, config_.container_min - Vec3{m, m, m},
                                                            config_.container_max + Vec3{m, m, m}, partial_.data(),
                                                            fault_.data());
    DFPBF_CUDA_LAUNCHED("finish_kernel");
    DFPBF_CUDA_CHECK(cudaMemcpyAsync(&host_scalars_->fault, fault_.data(), sizeof(uint32_t), cudaMemcpyDeviceToHost, stream_));
    // The trust region's counters ride along with the step's one read-back, then start again.
    DFPBF_CUDA_CHECK(cudaMemcpyAsync(host_scalars_->bound, bound_.data(), 2 * sizeof(uint32_t), cudaMemcpyDeviceToHost,
                                     stream_));
    reset_bound_counters();
    reduce_to_host();
    DFPBF_CUDA_CHECK(cudaEventSynchronize(reduced_));
    r.velocity_max = host_scalars_->total.max;
    if (host_scalars_->fault != kNone) r.fault = describe_fault(host_scalars_->fault, x_);
    bound_count_seen_ += host_scalars_->bound[0];
    if (host_scalars_->bound[0] > 0) bound_first_seen_ = std::min(bound_first_seen_, host_scalars_->bound[1]);
    return r;
  }

  BoundReport take_bound_report(bool with_particle) override {
    BoundReport b;
    b.count = bound_count_seen_;
    if (with_particle && b.count > 0 && bound_first_seen_ < n_) {
      const uint32_t k = bound_first_seen_;
      DFPBF_CUDA_CHECK(cudaMemcpy(&b.id, id_.data() + k, sizeof(uint32_t), cudaMemcpyDeviceToHost));
      DFPBF_CUDA_CHECK(cudaMemcpy(&b.position, x_.data() + k, sizeof(Vec3), cudaMemcpyDeviceToHost));
      DFPBF_CUDA_CHECK(cudaMemcpy(&b.density_ratio, density_.data() + k, sizeof(float), cudaMemcpyDeviceToHost));
      DFPBF_CUDA_CHECK(cudaMemcpy(&b.alpha, alpha_.data() + k, sizeof(float), cudaMemcpyDeviceToHost));
      uint32_t rows[4];
      DFPBF_CUDA_CHECK(cudaMemcpy(rows, fluid_offsets_.data() + k, 2 * sizeof(uint32_t), cudaMemcpyDeviceToHost));
      DFPBF_CUDA_CHECK(cudaMemcpy(rows + 2, boundary_offsets_.data() + k, 2 * sizeof(uint32_t), cudaMemcpyDeviceToHost));
      b.fluid_neighbours = rows[1] - rows[0];
      b.boundary_neighbours = rows[3] - rows[2];
    }
    bound_count_seen_ = 0;
    bound_first_seen_ = kNone;
    return b;
  }

  double max_speed() override {
    if (n_ == 0) return 0.0;
    // The finish kernel with an infinite box computes the largest speed and finds no fault.
    const float inf = 3.0e38f;
    DFPBF_CUDA_CHECK(cudaMemsetAsync(fault_.data(), 0xff, sizeof(uint32_t), stream_));
    finish_kernel<<<blocks_for(n_), kThreads, 0, stream_>>>(x_.data(), v_.data(), n_, Vec3{-inf, -inf, -inf},
                                                            Vec3{inf, inf, inf}, partial_.data(), fault_.data());
    DFPBF_CUDA_LAUNCHED("finish_kernel");
    reduce_to_host();
    DFPBF_CUDA_CHECK(cudaEventSynchronize(reduced_));
    return host_scalars_->total.max;
  }

  // One begin/end event pair a phase; the times are read once a step, in take_phase_times(), so
  // timing adds no synchronisation inside the step.
  void phase_begin(Phase p) override {
    const int k = static_cast<int>(p);
    DFPBF_CUDA_CHECK(cudaEventRecord(begin_[k], stream_));
    recorded_[k] = true;
  }
  void phase_end(Phase p) override { DFPBF_CUDA_CHECK(cudaEventRecord(end_[static_cast<int>(p)], stream_)); }
  std::array<double, kPhaseCount> take_phase_times() override {
    std::array<double, kPhaseCount> t{};
    for (int k = 0; k < kPhaseCount; ++k) {
      if (!recorded_[k]) continue;
      DFPBF_CUDA_CHECK(cudaEventSynchronize(end_[k]));
      float ms = 0.0f;
      DFPBF_CUDA_CHECK(cudaEventElapsedTime(&ms, begin_[k], end_[k]));
      t[k] = ms;
      recorded_[k] = false;
    }
    return t;
  }

  void download(std::vector<Vec3>& x, std::vector<Vec3>& v, std::vector<uint32_t>& id) override {
    x.resize(n_);
    v.resize(n_);
    id.resize(n_);
    DFPBF_CUDA_CHECK(cudaMemcpyAsync(x.data(), x_.data(), n_ * sizeof(Vec3), cudaMemcpyDeviceToHost, stream_));
    DFPBF_CUDA_CHECK(cudaMemcpyAsync(v.data(), v_.data(), n_ * sizeof(Vec3), cudaMemcpyDeviceToHost, stream_));
    DFPBF_CUDA_CHECK(cudaMemcpyAsync(id.data(), id_.data(), n_ * sizeof(uint32_t), cudaMemcpyDeviceToHost, stream_));
    DFPBF_CUDA_CHECK(cudaStreamSynchronize(stream_));
  }
  void download_densities(std::vector<float>& rho) override {
    rho.resize(n_);
    DFPBF_CUDA_CHECK(cudaMemcpyAsync(rho.data(), density_.data(), n_ * sizeof(float), cudaMemcpyDeviceToHost, stream_));
    DFPBF_CUDA_CHECK(cudaStreamSynchronize(stream_));
  }

  void download_neighbour_lists(std::vector<uint32_t>& fluid_offsets, std::vector<uint32_t>& fluid_indices,
                                std::vector<uint32_t>& boundary_offsets,
                                std::vector<uint32_t>& boundary_indices) override {
    copy_back(fluid_offsets_, n_ + 1, fluid_offsets);
    copy_back(boundary_offsets_, n_ + 1, boundary_offsets);
    copy_back(fluid_indices_, fluid_offsets.empty() ? 0 : fluid_offsets.back(), fluid_indices);
    copy_back(boundary_indices_, boundary_offsets.empty() ? 0 : boundary_offsets.back(), boundary_indices);
  }

  double time_bare_neighbour_pass(int repeats) override {
    if (n_ == 0 || repeats <= 0) return 0.0;
    const GridView fluid{geometry_, xp_.data(), grid_.cell_start()};
    std::vector<double> times;
    cudaEvent_t a, b;
    DFPBF_CUDA_CHECK(cudaEventCreate(&a));
    DFPBF_CUDA_CHECK(cudaEventCreate(&b));
    for (int r = 0; r < repeats + 2; ++r) {  // two warm-up launches
      DFPBF_CUDA_CHECK(cudaEventRecord(a, stream_));
      bare_pass_kernel<<<blocks_for(n_), kThreads, 0, stream_>>>(fluid, config_.kernel, n_, divergence_.data());
      DFPBF_CUDA_LAUNCHED("bare_pass_kernel");
      DFPBF_CUDA_CHECK(cudaEventRecord(b, stream_));
      DFPBF_CUDA_CHECK(cudaEventSynchronize(b));
      float ms = 0.0f;
      DFPBF_CUDA_CHECK(cudaEventElapsedTime(&ms, a, b));
      if (r >= 2) times.push_back(ms);
    }
    DFPBF_CUDA_CHECK(cudaEventDestroy(a));
    DFPBF_CUDA_CHECK(cudaEventDestroy(b));
    std::sort(times.begin(), times.end());
    return times[times.size() / 2];
  }

  // Render attributes for CUDA-GL sharing (cuda/render_attributes.cu): x and v are the state
  // after the last step, as download() gives them.
  bool write_render_attributes(void* device_float4, std::size_t capacity) override {
    if (capacity < n_)
      throw std::runtime_error("write_render_attributes: " + std::to_string(capacity) + " slots for " +
                               std::to_string(n_) + " particles");
    launch_render_attributes(x_.data(), v_.data(), n_, static_cast<float4*>(device_float4), stream_);
    DFPBF_CUDA_CHECK(cudaStreamSynchronize(stream_));
    return true;
  }

  std::size_t device_bytes() const override {
    std::size_t total = grid_.bytes() + scan_temp_.bytes() + partial_.bytes() + total_.bytes() + fault_.bytes() +
                        bound_.bytes() + control_.bytes();
    for (const auto* b : {&x_, &xp_, &v_, &delta_, &bx_}) total += b->bytes();
    for (const auto* b : {&id_, &scratch_id_, &boundary_cell_start_, &fluid_offsets_, &boundary_offsets_,
                          &fluid_indices_, &boundary_indices_})
      total += b->bytes();
    for (const auto* b : {&alpha_, &lambda_, &density_, &divergence_, &carried_, &multiplier_sum_, &bvol_})
      total += b->bytes();
    return total;
  }

 private:
  static void copy_back(const DeviceBuffer<uint32_t>& src, std::size_t n, std::vector<uint32_t>& dst) {
    dst.resize(n);
    if (n > 0) DFPBF_CUDA_CHECK(cudaMemcpy(dst.data(), src.data(), n * sizeof(uint32_t), cudaMemcpyDeviceToHost));
  }

  struct HostScalars {
    SumMaxD total;
    SolveControl control;
    uint32_t fault;
    uint32_t bound[2];  // the trust region's count and lowest grid index of the step
    uint32_t fluid_total;
    uint32_t boundary_total;
  };

  template <class T>
  void upload(DeviceBuffer<T>& dst, const std::vector<T>& src) {
    dst.resize(src.size());
    if (!src.empty())
      DFPBF_CUDA_CHECK(cudaMemcpyAsync(dst.data(), src.data(), src.size() * sizeof(T), cudaMemcpyHostToDevice, stream_));
    DFPBF_CUDA_CHECK(cudaStreamSynchronize(stream_));
  }

  void reorder(DeviceBuffer<Vec3>& a) {
    if (n_ == 0) return;
    // delta_ is free until the density solver writes it, so it serves as the gather's target.
    gather_kernel<<<blocks_for(n_), kThreads, 0, stream_>>>(grid_.permutation(), a.data(), delta_.data(), n_);
    DFPBF_CUDA_LAUNCHED("gather_kernel<Vec3>");
    a.swap(delta_);
  }

  void scan_in_place(DeviceBuffer<uint32_t>& a) {
    std::size_t temp = 0;
    DFPBF_CUDA_CHECK(cub::DeviceScan::ExclusiveSum(nullptr, temp, a.data(), a.data(), static_cast<int>(n_ + 1), stream_));
    if (temp > scan_temp_.size()) scan_temp_.grow(temp);
    DFPBF_CUDA_CHECK(
        cub::DeviceScan::ExclusiveSum(scan_temp_.data(), temp, a.data(), a.data(), static_cast<int>(n_ + 1), stream_));
  }

  // Calls f(std::integral_constant<int, L>) for the chosen L, so that each kernel is compiled
  // for every lane count and launched with the one in use.
  template <class F>
  void with_lanes(F&& f) const {
    switch (lanes_) {
      case 1: f(std::integral_constant<int, 1>{}); break;
      case 2: f(std::integral_constant<int, 2>{}); break;
      case 8: f(std::integral_constant<int, 8>{}); break;
      case 16: f(std::integral_constant<int, 16>{}); break;
      default: f(std::integral_constant<int, 4>{}); break;
    }
  }
  unsigned lane_blocks() const { return blocks_for(n_ * static_cast<uint32_t>(lanes_)); }

  // Iteration k's error from the blocks' partial sums, and the stop rule, on the device.
  void decide(const StopRule& rule, double scale, int k) {
    reduce_and_decide_kernel<<<1, kThreads, 0, stream_>>>(partial_.data(), static_cast<int>(lane_blocks()),
                                                          total_.data(), control_.data(), k, rule, scale, n_);
    DFPBF_CUDA_LAUNCHED("reduce_and_decide_kernel");
  }

  // Runs one solve: enqueues iterations in batches and waits once a batch for the device's
  // decision. The first batch is as long as the last solve of this kind took (the count
  // changes slowly from step to step); iterations enqueued past the end return at once.
  template <class Enqueue>
  SolveResult solve(const StopRule& rule, int& hint, Enqueue&& enqueue_iteration) {
    start_solve_kernel<<<1, 1, 0, stream_>>>(control_.data());
    DFPBF_CUDA_LAUNCHED("start_solve_kernel");
    int k = 0;
    int batch = std::clamp(hint, 1, rule.max_iterations);
    for (;;) {
      const int stop = std::min(rule.max_iterations, k + batch);
      for (; k < stop; ++k) enqueue_iteration(k);
      if (!reduced_) DFPBF_CUDA_CHECK(cudaEventCreateWithFlags(&reduced_, cudaEventDisableTiming));
      DFPBF_CUDA_CHECK(cudaMemcpyAsync(&host_scalars_->control, control_.data(), sizeof(SolveControl),
                                       cudaMemcpyDeviceToHost, stream_));
      DFPBF_CUDA_CHECK(cudaEventRecord(reduced_, stream_));
      DFPBF_CUDA_CHECK(cudaEventSynchronize(reduced_));
      if (host_scalars_->control.last != INT_MAX || k >= rule.max_iterations) break;
      batch = std::max(2, hint / 8);
    }
    const SolveControl c = host_scalars_->control;
    SolveResult r;
    r.iterations = c.last != INT_MAX ? c.last + 1 : k;
    r.error = c.error;
    r.max_density = c.max;
    if (rule.max_iterations > 1) hint = r.iterations;
    return r;
  }

  // Reduces partial_ into total_ and starts its copy to the host; reduced_ marks its arrival.
  void reduce_to_host() {
    if (!reduced_) DFPBF_CUDA_CHECK(cudaEventCreateWithFlags(&reduced_, cudaEventDisableTiming));
    reduce_partials_kernel<<<1, kThreads, 0, stream_>>>(partial_.data(), static_cast<int>(blocks_for(n_)), total_.data());
    DFPBF_CUDA_LAUNCHED("reduce_partials_kernel");
    DFPBF_CUDA_CHECK(cudaMemcpyAsync(&host_scalars_->total, total_.data(), sizeof(SumMaxD), cudaMemcpyDeviceToHost, stream_));
    DFPBF_CUDA_CHECK(cudaEventRecord(reduced_, stream_));
  }

  // bound_[0] counts shortened corrections (0), bound_[1] keeps the lowest index (all ones).
  void reset_bound_counters() {
    DFPBF_CUDA_CHECK(cudaMemsetAsync(bound_.data(), 0, sizeof(uint32_t), stream_));
    DFPBF_CUDA_CHECK(cudaMemsetAsync(bound_.data() + 1, 0xff, sizeof(uint32_t), stream_));
  }

  ParticleFault describe_fault(uint32_t slot, DeviceBuffer<Vec3>& positions) {
    ParticleFault f;
    f.found = true;
    DFPBF_CUDA_CHECK(cudaMemcpy(&f.position, positions.data() + slot, sizeof(Vec3), cudaMemcpyDeviceToHost));
    DFPBF_CUDA_CHECK(cudaMemcpy(&f.velocity, v_.data() + slot, sizeof(Vec3), cudaMemcpyDeviceToHost));
    DFPBF_CUDA_CHECK(cudaMemcpy(&f.id, id_.data() + slot, sizeof(uint32_t), cudaMemcpyDeviceToHost));
    f.not_finite = !is_finite(f.position) || !is_finite(f.velocity);
    return f;
  }

  Neighbourhood neighbourhood() {
    return Neighbourhood{xp_.data(), NeighbourList{fluid_offsets_.data(), fluid_indices_.data()}, bx_.data(),
                         bvol_.data(), NeighbourList{boundary_offsets_.data(), boundary_indices_.data()},
                         config_.fluid_volume, config_.kernel};
  }

  EngineConfig config_;
  GridGeometry geometry_;
  uint32_t n_ = 0, boundary_count_ = 0;
  std::string device_name_;
  cudaStream_t stream_ = nullptr;
  cudaEvent_t reduced_ = nullptr;
  std::array<cudaEvent_t, kPhaseCount> begin_{}, end_{};
  std::array<bool, kPhaseCount> recorded_{};
  HostScalars* host_scalars_ = nullptr;
  CountingSortGridGpu grid_;
  DeviceBuffer<Vec3> x_, xp_, v_, delta_, bx_;
  DeviceBuffer<uint32_t> id_, scratch_id_, boundary_cell_start_;
  DeviceBuffer<float> alpha_, lambda_, density_, divergence_, bvol_;
  DeviceBuffer<float> carried_, multiplier_sum_;  // the warm start's (cpu_backend.h)
  DeviceBuffer<uint32_t> fluid_offsets_, boundary_offsets_, fluid_indices_, boundary_indices_;
  DeviceBuffer<unsigned char> scan_temp_;
  DeviceBuffer<SumMaxD> partial_, total_;
  DeviceBuffer<SolveControl> control_;
  int lanes_ = 4;
  bool deterministic_ = true;
  int density_hint_ = 1, velocity_hint_ = 1;
  DeviceBuffer<uint32_t> fault_;
  DeviceBuffer<uint32_t> bound_;  // the trust region's counters (reset_bound_counters)
  uint32_t bound_count_seen_ = 0, bound_first_seen_ = kNone;
};

std::unique_ptr<Backend> make_cuda_backend(const EngineConfig& config, const std::vector<Vec3>& fluid_x,
                                           const std::vector<Vec3>& fluid_v, const std::vector<Vec3>& boundary_x,
                                           int device) {
  return std::make_unique<CudaBackend>(config, fluid_x, fluid_v, boundary_x, device);
}

}  // namespace dfpbf
