// The CUDA backend: particle state lives on the GPU for the whole run. The backend owns the
// device arrays and the order of the launches; every phase is a functor of cuda/phases/ (the
// CPU backend runs the same ones) launched by ParticleLauncher (launch_per_particle.cuh). The
// host reads back only what the algorithm needs: the stop rules are decided on the device and
// read back once per batch of solver iterations (device_solver.cuh), the neighbour-list length
// once a step, and the output asked for.
#include "engine/cuda_backend.h"

#include "cuda/bare_neighbour_timing.cuh"
#include "cuda/body_impulse_sum.cuh"
#include "cuda/body_surfaces_device.cuh"
#include "cuda/coarse_correction_device.cuh"
#include "cuda/core/cuda_check.cuh"
#include "cuda/core/device_buffer.cuh"
#include "cuda/core/device_transfer.cuh"
#include "cuda/counting_sort_grid.cuh"
#include "cuda/device_solver.cuh"
#include "cuda/dfsph_device.cuh"
#include "cuda/diffuse_device.cuh"
#include "cuda/kernel_timer.cuh"
#include "cuda/launch_per_particle.cuh"
#include "cuda/ordered_reduction.cuh"
#include "cuda/phase_events.cuh"
#include "cuda/phases/body_clamp_phase.cuh"
#include "cuda/phases/dfsph_phases.cuh"
#include "cuda/phases/grid_phases.cuh"
#include "cuda/phases/neighbour_row_phases.cuh"
#include "cuda/phases/particle_update_phases.cuh"
#include "cuda/render_attributes.cuh"
#include "cuda/rigid_boundary_device.cuh"

#include <cub/device/device_scan.cuh>

#include <algorithm>
#include <memory>
#include <string>

namespace dfpbf {

namespace {

constexpr uint32_t kNone = 0xffffffffu;
const TensileCorrection kNoTensileCorrection{0.0f, 1.0f, 0.0f};

class CudaBackend final : public Backend {
 public:
  CudaBackend(const EngineConfig& config, const FluidState& fluid, const BoundarySet& boundary,
              const CudaTuning& tuning, int device)
      : config_(config), n_(static_cast<uint32_t>(fluid.x.size())), lanes_(tuning.lanes),
        deterministic_(tuning.deterministic), row_scratch_(tuning.row_scratch) {
    grid_.set_deterministic(deterministic_);
    DFPBF_CUDA_CHECK(cudaSetDevice(device));
    cudaDeviceProp prop{};
    DFPBF_CUDA_CHECK(cudaGetDeviceProperties(&prop, device));
    device_name_ = prop.name;
    check_cuda_backend_fits(config_, n_, boundary.x.size(), device_name_, row_scratch_ ? row_scratch_bytes(n_) : 0);
    DFPBF_CUDA_CHECK(cudaStreamCreate(&stream_));
    DFPBF_CUDA_CHECK(cudaEventCreateWithFlags(&reduced_, cudaEventDisableTiming));
    DFPBF_CUDA_CHECK(cudaMallocHost(reinterpret_cast<void**>(&host_), sizeof(HostScalars)));
    if (tuning.kernel_times) timer_ = std::make_unique<KernelTimer>(stream_);
    launch_ = ParticleLauncher(stream_, lanes_, timer_.get());
    grid_.set_timer(timer_.get());
    solver_ = std::make_unique<DeviceSolver>(stream_, &host_->control);
    set_boundary(boundary);
    allocate_fluid(fluid);
  }

  ~CudaBackend() override {
    // Nothing to report from a destructor; the calls cannot fail for valid handles.
    cudaStreamSynchronize(stream_);
    solver_.reset();
    timer_.reset();
    cudaEventDestroy(reduced_);
    if (host_) cudaFreeHost(host_);
    cudaStreamDestroy(stream_);
  }

  std::string name() const override {
    return "cuda (" + device_name_ + ", " + std::to_string(lanes_) + " threads a particle" +
           (deterministic_ ? "" : ", not deterministic") + (timer_ ? ", every kernel timed" : "") +
           (row_scratch_ ? ", rows from one walk" : "") + ")";
  }
  uint32_t fluid_count() const override { return n_; }
  uint32_t boundary_count() const override { return static_cast<uint32_t>(bx_.size()); }

  void set_boundary(const BoundarySet& b) override {
    upload(bx_, b.x, stream_);
    upload(bv_, b.v, stream_);
    upload(bvol_, b.volume, stream_);
    upload(bbody_, b.body, stream_);
    upload(boundary_cell_start_, b.cell_start, stream_);
    boundary_moving_ = b.moving;
    body_count_ = b.body_count;
    impulse_sum_.reset(body_count_, stream_);
    if (body_count_ > 1) rigid_.keep_rest(boundary_arrays(), body_count_, stream_);
    surfaces_.upload(b.surfaces.get(), body_count_, stream_);
    posed_ = false;
  }

  void set_body_poses(const std::vector<BodyPose>& poses) override {
    if (poses.size() != body_count_)
      throw std::invalid_argument("set_body_poses: " + std::to_string(poses.size()) + " poses for " +
                                  std::to_string(body_count_) + " bodies");
    if (body_count_ < 2) return;  // the container alone never moves
    uint32_t outside = 0, body = 0;
    if (!rigid_.move(config_.grid, poses, launch_, boundary_arrays(), stream_, &outside, &body))
      throw std::runtime_error("boundary particle " + std::to_string(outside) + " of body " + std::to_string(body) +
                               " left the grid");
    boundary_moving_ = true;
    posed_ = true;
  }

  void predict(float dt) override {
    density_current_ = false;
    launch_.each(n_, PredictPhase{v_.data(), x_.data(), xp_.data(), config_.gravity, dt, config_.clamp}, "predict");
  }

  ParticleFault build_neighbourhoods() override {
    density_current_ = false;
    grid_.sort(config_.grid, xp_.data(), n_, fault_.data(), stream_);
    DFPBF_CUDA_CHECK(cudaMemcpyAsync(&host_->fault, fault_.data(), sizeof(uint32_t), cudaMemcpyDeviceToHost, stream_));
    DFPBF_CUDA_CHECK(cudaStreamSynchronize(stream_));
    if (host_->fault != kNone) return describe_fault(host_->fault, xp_);
    // delta_ is free until the density solver writes it, so it serves as the gather's target;
    // divergence_ likewise for the warm start's sums, which follow their particles.
    for (auto* a : {&x_, &xp_, &v_}) reorder(*a, delta_);
    reorder(id_, scratch_id_);
    if (config_.warm_start > 0.0f) reorder(multiplier_sum_, divergence_);
    for (DeviceBuffer<float>& sum : dfsph_.sums())
      if (sum.size() == n_) reorder(sum, divergence_);
    const GridView fluid{config_.grid, xp_.data(), grid_.cell_start()};
    const GridView boundary{config_.grid, bx_.data(), boundary_cell_start_.data()};
    // Counts go straight into the offset arrays and are scanned in place (CUB allows it).
    // With DFPBF_CUDA_ROW_SCRATCH=1 the count keeps each particle's hits for the fill to copy
    // (grid_phases.cuh, RowScratch; every particle at once, so first = 0).
    const RowScratch scratch = row_scratch_ ? RowScratch{row_scratch_fluid_.data(), row_scratch_boundary_.data(),
                                                         kRowScratchFluid, kRowScratchBoundary}
                                            : RowScratch{};
    const CountNeighboursPhase count{fluid, boundary, n_, config_.kernel.h2, fluid_offsets_.data(),
                                     boundary_offsets_.data(), scratch};
    launch_.each_lanes(n_ + 1, count, "count_neighbours");
    {
      const TimedRegion timed(timer_.get(), "scan_rows");
      scan_in_place(fluid_offsets_);
      scan_in_place(boundary_offsets_);
    }
    DFPBF_CUDA_CHECK(cudaMemcpyAsync(&host_->fluid_total, fluid_offsets_.data() + n_, sizeof(uint32_t),
                                     cudaMemcpyDeviceToHost, stream_));
    DFPBF_CUDA_CHECK(cudaMemcpyAsync(&host_->boundary_total, boundary_offsets_.data() + n_, sizeof(uint32_t),
                                     cudaMemcpyDeviceToHost, stream_));
    DFPBF_CUDA_CHECK(cudaStreamSynchronize(stream_));
    fluid_indices_.grow(host_->fluid_total);
    boundary_indices_.grow(host_->boundary_total);
    launch_.each_lanes(n_,
                       FillNeighboursPhase{fluid, boundary, config_.kernel.h2, fluid_offsets_.data(),
                                           fluid_indices_.data(), boundary_offsets_.data(), boundary_indices_.data(),
                                           scratch},
                       "fill_neighbours");
    return ParticleFault{};
  }

  // With the densities at x* in the same walk, for the first density iteration (as the CPU's).
  void compute_alpha(float epsilon) override {
    launch_.each_lanes(n_, AlphaDensityPhase{neighbourhood(), epsilon, alpha_.data(), density_.data()}, "alpha");
    density_current_ = true;
  }

  void start_density_solve(float omega) override {
    if (config_.chebyshev_rho > 0.0f) solver_->reset_chebyshev();
    if (n_ == 0 || config_.warm_start <= 0.0f) return;
    launch_.each(n_, CarryMultipliersPhase{carried_.data(), multiplier_sum_.data(), config_.warm_start,
                                           config_.warm_start_floor}, "carry");
    // The carried multipliers' correction, as one more Jacobi iteration would apply it.
    solver_->start();
    correct_positions(carried_.data(), kNoTensileCorrection, omega, solver_->gate(0));
  }

  DensityIterationResult density_iteration(const DensityParams& p) override {
    const SolveResult r = density_solve(p, one_iteration());
    return DensityIterationResult{r.error, r.max_density};
  }

  SolveResult density_solve(const DensityParams& p, const StopRule& rule) override {
    if (n_ == 0) return SolveResult{1, 0.0, 1.0};
    const DensityLambdaPhase lambda{neighbourhood(), p.inequality, p.recompute_alpha, p.epsilon, alpha_.data(),
                                    lambda_.data(), density_.data(),
                                    config_.warm_start > 0.0f ? carried_.data() : nullptr, multiplier_sum_.data()};
    // Chebyshev's weights are advanced on the device from each iteration's error and trust region
    // (the restart needs them; the host does not wait); iterations past the stop are not run.
    const bool chebyshev = config_.chebyshev_rho > 0.0f;
    if (chebyshev) chebyshev_start_.grow(n_), chebyshev_before_last_.grow(n_);
    const DeviceSolveResult r = solver_->solve(rule, density_hint_, [&](int k) {
      if (density_current_ && !p.recompute_alpha) {  // rho at x* is in density_ (compute_alpha): no walk
        launch_.each_reduced(n_, LambdaFromDensityPhase{lambda}, partial_.data(), "lambda_from_density",
                             solver_->gate(k));
        solver_->decide(partial_.data(), particle_blocks(n_), total_.data(), rule, 1.0, k, n_);
      } else {
        launch_.each_lanes(n_, lambda, "density_lambda", partial_.data(), solver_->gate(k));
        solver_->decide(partial_.data(), launch_.lane_blocks(n_), total_.data(), rule, 1.0, k, n_);
      }
      if (chebyshev) launch_.each(n_, CopyPositionsPhase{xp_.data(), chebyshev_start_.data()}, "keep", solver_->gate(k));
      correct_positions(lambda_.data(), p.scorr, p.omega, solver_->gate(k));
      if (!chebyshev) return;
      solver_->advance_chebyshev(k, bound_.data(), config_.chebyshev_delay, config_.chebyshev_rho,
                                 config_.chebyshev_restart, config_.chebyshev_hold_error);
      launch_.each(n_, ChebyshevPhase{xp_.data(), chebyshev_before_last_.data(), chebyshev_start_.data(),
                                      solver_->chebyshev(), config_.clamp}, "chebyshev", solver_->gate(k));
    });
    return SolveResult{r.iterations, r.error, r.max};
  }

  double coarse_density_correction() override {
    const double scale =
        coarse_.apply(config_, {grid_.cell_start(), boundary_cell_start_.data(), bbody_.data()}, neighbourhood(), n_,
                      launch_, stream_, {xp_.data(), density_.data(), delta_.data(), bound_.data()}, density_current_);
    density_current_ = scale == 0.0;  // density_ holds rho at x* before the move; x* moved if scale > 0
    return scale;
  }
  void update_velocities(float dt) override {
    launch_.each(n_, VelocityUpdatePhase{x_.data(), xp_.data(), v_.data(), 1.0f / dt}, "velocity_update");
  }

  void apply_viscosity(float dt, float nu) override {
    launch_.each_lanes(n_, ViscosityPhase{neighbourhood(), v_.data(), density_.data(), dt, nu, delta_.data()},
                       "viscosity");
    launch_.each(n_, AddScaledPhase{v_.data(), delta_.data(), 1.0f, nullptr, nullptr}, "add_viscosity");
  }

  void apply_wind(const WindStep& wind) override {
    launch_.each(n_, WindPhase{v_.data(), xp_.data(), density_.data(), wind}, "wind");
  }

  double velocity_iteration(float dt, float omega) override { return velocity_solve(dt, omega, one_iteration()).error; }

  SolveResult velocity_solve(float dt, float omega, const StopRule& rule) override {
    if (n_ == 0) return SolveResult{1, 0.0, 1.0};
    const Neighbourhood nb = neighbourhood();
    const DivergenceLambdaPhase lambda{nb, v_.data(), alpha_.data(), lambda_.data(), divergence_.data()};
    const CorrectionPhase correction{nb, lambda_.data(), kNoTensileCorrection, delta_.data()};
    const AddScaledPhase apply{v_.data(), delta_.data(), 1.0f + omega, lambda_.data(),
                               config_.collect_body_forces ? velocity_lambda_sum_.data() : nullptr};
    const double scale = static_cast<double>(dt);  // err^v = dt * mean(max(C^v, 0))
    const DeviceSolveResult r = solver_->solve(rule, velocity_hint_, [&](int k) {
      launch_.each_lanes(n_, lambda, "divergence_lambda", partial_.data(), solver_->gate(k));
      solver_->decide(partial_.data(), launch_.lane_blocks(n_), total_.data(), rule, scale, k, n_);
      launch_.each_lanes(n_, correction, "velocity_correction", nullptr, solver_->gate(k));
      launch_.each(n_, apply, "velocity_apply", solver_->gate(k));
    });
    return SolveResult{r.iterations, r.error, r.max};
  }

  void compute_density_and_alpha(float epsilon) override {
    launch_.each_lanes(n_, AlphaDensityPhase{neighbourhood(), epsilon, alpha_.data(), density_.data()}, "dfsph_factor");
  }
  void accelerate(float dt) override { launch_.each(n_, AcceleratePhase{v_.data(), config_.gravity, dt}, "accelerate"); }
  void advect(float dt) override {
    launch_.each(n_, AdvectPhase{v_.data(), x_.data(), xp_.data(), dt, config_.clamp}, "advect");
  }
  void dfsph_start(DfsphSolver which, float dt, float carry, float omega) override {
    dfsph_.start(dfsph_arrays(), which == DfsphSolver::density, dt, carry, omega, launch_, stream_);
  }
  DensityIterationResult dfsph_iteration(DfsphSolver which, float dt, float omega) override {
    const SolveResult r = dfsph_solve(which, dt, omega, one_iteration());
    return DensityIterationResult{r.error, r.max_density};
  }
  SolveResult dfsph_solve(DfsphSolver which, float dt, float omega, const StopRule& rule) override {
    const DfsphDeviceResult r =
        dfsph_.solve(dfsph_arrays(), which == DfsphSolver::density, dt, omega, rule, launch_, *solver_, stream_);
    return SolveResult{r.iterations, r.error, r.max_density};
  }

  void accumulate_body_impulses(float dt) override;
  void clamp_to_bodies(float dt) override {
    if (config_.body_clamp_margin <= 0.0f || surfaces_.empty() || n_ == 0) return;
    const bool keep = config_.collect_body_forces;
    if (keep) {
      push_.grow(n_);
      push_body_.grow(n_);
      pushed_ = true;
    }
    const BodyPose* poses = posed_ ? rigid_.poses() : surfaces_.rest_poses();
    launch_.each(n_, BodyClampPhase{xp_.data(), x_.data(), surfaces_.view(), poses, config_.body_clamp_margin, dt,
                                    keep ? push_.data() : nullptr, keep ? push_body_.data() : nullptr}, "body_clamp");
  }
  std::vector<BodyImpulse> take_body_impulses() override {
    if (!config_.collect_body_forces) return {};
    const std::vector<double> sums = impulse_sum_.take(stream_);
    std::vector<BodyImpulse> out(body_count_);
    for (uint32_t b = 0; b < body_count_; ++b)
      for (int a = 0; a < 3; ++a) out[b].impulse[a] = sums[6 * b + a], out[b].moment[a] = sums[6 * b + 3 + a];
    return out;
  }

  FinishResult finish_step() override {
    x_.swap(xp_);
    FinishResult r{0.0, ParticleFault{}};
    if (n_ == 0) return r;
    const float m = config_.domain_margin;
    check_state(config_.container_min - Vec3{m, m, m}, config_.container_max + Vec3{m, m, m});
    // The trust region's counters ride along with the step's one read-back, then start again.
    DFPBF_CUDA_CHECK(cudaMemcpyAsync(host_->bound, bound_.data(), 2 * sizeof(uint32_t), cudaMemcpyDeviceToHost, stream_));
    reset_bound_counters();
    reduce_to_host();
    DFPBF_CUDA_CHECK(cudaEventSynchronize(reduced_));
    r.velocity_max = host_->total.max;
    if (host_->fault != kNone) r.fault = describe_fault(host_->fault, x_);
    bound_count_seen_ += host_->bound[0];
    if (host_->bound[0] > 0) bound_first_seen_ = std::min(bound_first_seen_, host_->bound[1]);
    return r;
  }

  BoundReport take_bound_report(bool with_particle) override;

  double max_speed() override {
    if (n_ == 0) return 0.0;
    // The finish check with an infinite box computes the largest speed and finds no fault.
    const float inf = 3.0e38f;
    check_state(Vec3{-inf, -inf, -inf}, Vec3{inf, inf, inf});
    reduce_to_host();
    DFPBF_CUDA_CHECK(cudaEventSynchronize(reduced_));
    return host_->total.max;
  }

  void phase_begin(Phase p) override { phase_events_.begin(static_cast<int>(p), stream_); }
  void phase_end(Phase p) override { phase_events_.end(static_cast<int>(p), stream_); }
  std::array<double, kPhaseCount> take_phase_times() override { return phase_events_.take(); }
  std::vector<KernelTime> take_kernel_times() override { return timer_ ? timer_->take() : std::vector<KernelTime>{}; }

  void download(std::vector<Vec3>& x, std::vector<Vec3>& v, std::vector<uint32_t>& id) override {
    copy_back(x_, n_, x, stream_);
    copy_back(v_, n_, v, stream_);
    copy_back(id_, n_, id, stream_);
  }
  void download_densities(std::vector<float>& rho) override { copy_back(density_, n_, rho, stream_); }
  // After finish_step the state is x_, still in the order of the step's grid and rows.
  void update_diffuse(const DiffuseParams& p) override {
    if (fluid_offsets_.size() < n_ + 1 || n_ == 0) return;  // no step yet: no rows, no grid
    Neighbourhood nb = neighbourhood();
    nb.x = x_.data();
    diffuse_.update(p, {nb, GridView{config_.grid, x_.data(), grid_.cell_start()}, v_.data(), id_.data(), n_}, launch_,
                    stream_);
  }
  void download_diffuse(std::vector<DiffuseParticle>& d) override { diffuse_.download(d, stream_); }
  long write_diffuse_attributes(void* out, std::size_t capacity, float lifetime) override {
    return diffuse_.write_render_attributes(static_cast<float4*>(out), capacity, lifetime, stream_);
  }
  void download_neighbour_lists(std::vector<uint32_t>& fluid_offsets, std::vector<uint32_t>& fluid_indices,
                                std::vector<uint32_t>& boundary_offsets,
                                std::vector<uint32_t>& boundary_indices) override {
    copy_back(fluid_offsets_, n_ + 1, fluid_offsets, stream_);
    copy_back(boundary_offsets_, n_ + 1, boundary_offsets, stream_);
    copy_back(fluid_indices_, fluid_offsets.empty() ? 0 : fluid_offsets.back(), fluid_indices, stream_);
    copy_back(boundary_indices_, boundary_offsets.empty() ? 0 : boundary_offsets.back(), boundary_indices, stream_);
  }
  double time_bare_neighbour_pass(int repeats) override;

  // CUDA-GL sharing (cuda/render_attributes.cu): x and v after the last step, as download() has them.
  bool write_render_attributes(void* device_float4, std::size_t capacity) override {
    write_render_attributes_now(x_.data(), v_.data(), n_, device_float4, capacity, stream_);
    return true;
  }

  std::size_t device_bytes() const override;

 private:
  struct HostScalars {
    SumMaxD total;
    SolveControl control;
    uint32_t fault;
    uint32_t bound[2];  // the trust region's count and lowest grid index of the step
    uint32_t fluid_total;
    uint32_t boundary_total;
  };

  DeviceBoundaryArrays boundary_arrays() { return {&bx_, &bv_, &bvol_, &bbody_, &boundary_cell_start_}; }
  void allocate_fluid(const FluidState& fluid);
  ParticleFault describe_fault(uint32_t slot, DeviceBuffer<Vec3>& positions);

  // a follows the grid sort, through `scratch` (same element type, free at this point).
  template <class T>
  void reorder(DeviceBuffer<T>& a, DeviceBuffer<T>& scratch) {
    launch_.each(n_, GatherPhase<T>{grid_.permutation(), a.data(), scratch.data()}, "gather");
    a.swap(scratch);
  }

  void scan_in_place(DeviceBuffer<uint32_t>& a) {
    std::size_t temp = 0;
    DFPBF_CUDA_CHECK(cub::DeviceScan::ExclusiveSum(nullptr, temp, a.data(), a.data(), static_cast<int>(n_ + 1), stream_));
    if (temp > scan_temp_.size()) scan_temp_.grow(temp);
    DFPBF_CUDA_CHECK(
        cub::DeviceScan::ExclusiveSum(scan_temp_.data(), temp, a.data(), a.data(), static_cast<int>(n_ + 1), stream_));
  }

  DfsphDeviceArrays dfsph_arrays() {
    return DfsphDeviceArrays{neighbourhood(), v_.data(),      density_.data(), alpha_.data(), lambda_.data(),
                             divergence_.data(), delta_.data(), partial_.data(), total_.data(), n_};
  }

  // Eq. (12) for every particle from the same positions (Jacobi), then eq. (13).
  void correct_positions(const float* lambda, TensileCorrection scorr, float omega, SolveGate gate) {
    density_current_ = false;
    launch_.each_lanes(n_, CorrectionPhase{neighbourhood(), lambda, scorr, delta_.data()}, "correction", nullptr, gate);
    launch_.each(n_,
                 ApplyCorrectionPhase{xp_.data(), delta_.data(), 1.0f + omega, config_.clamp, config_.max_correction,
                                      bound_.data(), bound_.data() + 1, lambda,
                                      config_.collect_body_forces ? lambda_sum_.data() : nullptr},
                 "apply_correction", gate);
  }

  // The largest speed into partial_, and the first particle outside [lo, hi] into fault_ and
  // host_->fault (arriving with reduce_to_host()).
  void check_state(Vec3 lo, Vec3 hi) {
    DFPBF_CUDA_CHECK(cudaMemsetAsync(fault_.data(), 0xff, sizeof(uint32_t), stream_));
    launch_.each_reduced(n_, FinishCheckPhase{x_.data(), v_.data(), lo, hi, fault_.data()}, partial_.data(), "finish");
    DFPBF_CUDA_CHECK(cudaMemcpyAsync(&host_->fault, fault_.data(), sizeof(uint32_t), cudaMemcpyDeviceToHost, stream_));
  }

  // Reduces partial_ into total_ and starts its copy to the host; reduced_ marks its arrival.
  void reduce_to_host() {
    reduce_partials_kernel<<<1, kParticleThreads, 0, stream_>>>(partial_.data(), static_cast<int>(particle_blocks(n_)),
                                                                total_.data());
    DFPBF_CUDA_LAUNCHED("reduce_partials_kernel");
    DFPBF_CUDA_CHECK(cudaMemcpyAsync(&host_->total, total_.data(), sizeof(SumMaxD), cudaMemcpyDeviceToHost, stream_));
    DFPBF_CUDA_CHECK(cudaEventRecord(reduced_, stream_));
  }

  // bound_[0] counts shortened corrections (0), bound_[1] keeps the lowest index (all ones).
  void reset_bound_counters() {
    DFPBF_CUDA_CHECK(cudaMemsetAsync(bound_.data(), 0, sizeof(uint32_t), stream_));
    DFPBF_CUDA_CHECK(cudaMemsetAsync(bound_.data() + 1, 0xff, sizeof(uint32_t), stream_));
  }

  Neighbourhood neighbourhood() {
    return Neighbourhood{xp_.data(), NeighbourList{fluid_offsets_.data(), fluid_indices_.data()}, bx_.data(),
                         bvol_.data(), boundary_moving_ ? bv_.data() : nullptr,
                         NeighbourList{boundary_offsets_.data(), boundary_indices_.data()}, config_.fluid_volume,
                         config_.kernel};
  }

  EngineConfig config_;
  uint32_t n_ = 0;
  int lanes_ = 4;
  bool deterministic_ = true;
  bool row_scratch_ = false;  // DFPBF_CUDA_ROW_SCRATCH: the count's hits, n + 1 rows of each capacity
  std::string device_name_;
  cudaStream_t stream_ = nullptr;
  cudaEvent_t reduced_ = nullptr;
  PhaseEvents<kPhaseCount> phase_events_;  // the step's phase times (phase_events.cuh)
  HostScalars* host_ = nullptr;
  std::unique_ptr<KernelTimer> timer_;  // DFPBF_CUDA_KERNEL_TIMES=1 only
  ParticleLauncher launch_{nullptr, 4};
  std::unique_ptr<DeviceSolver> solver_;
  CountingSortGridGpu grid_;
  DeviceBuffer<Vec3> x_, xp_, v_, delta_;
  DeviceBuffer<uint32_t> id_, scratch_id_;
  DeviceBuffer<float> alpha_, lambda_, density_, divergence_;
  DeviceBuffer<float> carried_, multiplier_sum_;          // the warm start's (cpu_backend.h)
  DeviceBuffer<float> lambda_sum_, velocity_lambda_sum_;  // forces on bodies (cpu_backend.h)
  DfsphDevice dfsph_;                                     // DFSPH's solvers and warm-start sums
  DiffuseDevice diffuse_;                                 // the water style's spray, foam and bubbles
  DeviceBuffer<Vec3> chebyshev_start_, chebyshev_before_last_;  // Chebyshev acceleration (cpu_backend.h)
  CoarseCorrectionGpu coarse_;                                  // the coarse correction (solver.coarse_correction)
  // The boundary (backend.h, BoundarySet).
  DeviceBuffer<Vec3> bx_, bv_;
  DeviceBuffer<float> bvol_;
  DeviceBuffer<uint32_t> bbody_, boundary_cell_start_;
  bool boundary_moving_ = false;
  uint32_t body_count_ = 1;
  RigidBoundaryDevice rigid_;        // where bodies move (set_body_poses)
  DeviceBodySurfaces surfaces_;      // the body clamp's meshes; rigid_'s poses once a body moved (posed_)
  bool posed_ = false;
  BodyImpulseSum impulse_sum_;       // the fluid's impulse on each body, on the device
  DeviceBuffer<Vec3> impulse_, moment_;  // per fluid particle, for one body at a time
  DeviceBuffer<Vec3> push_;              // the body clamp's pushes of the sub-step (cpu_backend.h)
  DeviceBuffer<uint32_t> push_body_;
  bool pushed_ = false;                  // the body clamp ran since the last accumulate
  DeviceBuffer<uint32_t> fluid_offsets_, boundary_offsets_, fluid_indices_, boundary_indices_;
  DeviceBuffer<uint32_t> row_scratch_fluid_, row_scratch_boundary_;
  DeviceBuffer<unsigned char> scan_temp_;
  DeviceBuffer<SumMaxD> partial_, total_;
  int density_hint_ = 1, velocity_hint_ = 1;
  bool density_current_ = false;  // density_ holds rho at x* and x* has not moved since (cpu_backend.h)
  DeviceBuffer<uint32_t> fault_;
  DeviceBuffer<uint32_t> bound_;  // the trust region's counters (reset_bound_counters)
  uint32_t bound_count_seen_ = 0, bound_first_seen_ = kNone;
};

void CudaBackend::allocate_fluid(const FluidState& fluid) {
  upload(x_, fluid.x, stream_);
  upload(v_, fluid.v.size() == fluid.x.size() ? fluid.v : std::vector<Vec3>(n_, Vec3{0, 0, 0}), stream_);
  upload(xp_, fluid.x, stream_);
  std::vector<uint32_t> id(n_);
  for (uint32_t i = 0; i < n_; ++i) id[i] = i;
  upload(id_, id, stream_);
  delta_.resize(n_);
  for (auto* b : {&alpha_, &lambda_, &divergence_}) b->resize(n_);
  // The warm start's two floats a particle only where it is on (8 bytes and their traffic in
  // every density iteration otherwise); the same for the forces on bodies.
  if (config_.warm_start > 0.0f) {
    carried_.resize(n_);
    upload(multiplier_sum_, std::vector<float>(n_, 0.0f), stream_);
  }
  if (config_.collect_body_forces) {
    upload(lambda_sum_, std::vector<float>(n_, 0.0f), stream_);
    upload(velocity_lambda_sum_, std::vector<float>(n_, 0.0f), stream_);
    impulse_.resize(n_);
    moment_.resize(n_);
  }
  scratch_id_.resize(n_);
  fluid_offsets_.resize(n_ + 1);
  boundary_offsets_.resize(n_ + 1);
  if (row_scratch_) {
    row_scratch_fluid_.resize((std::size_t{n_} + 1) * kRowScratchFluid);
    row_scratch_boundary_.resize((std::size_t{n_} + 1) * kRowScratchBoundary);
  }
  partial_.resize(launch_.lane_blocks(n_) + 1);
  total_.resize(1);
  fault_.resize(1);
  bound_.resize(2);
  reset_bound_counters();
  upload(density_, std::vector<float>(n_, 1.0f), stream_);
}

ParticleFault CudaBackend::describe_fault(uint32_t slot, DeviceBuffer<Vec3>& positions) {
  ParticleFault f;
  f.found = true;
  DFPBF_CUDA_CHECK(cudaMemcpy(&f.position, positions.data() + slot, sizeof(Vec3), cudaMemcpyDeviceToHost));
  DFPBF_CUDA_CHECK(cudaMemcpy(&f.velocity, v_.data() + slot, sizeof(Vec3), cudaMemcpyDeviceToHost));
  DFPBF_CUDA_CHECK(cudaMemcpy(&f.id, id_.data() + slot, sizeof(uint32_t), cudaMemcpyDeviceToHost));
  f.not_finite = !is_finite(f.position) || !is_finite(f.velocity);
  return f;
}

// Each body's impulse as a sum over fluid particles in grid order, in double on the device
// (body_impulse_sum.cuh: a fixed tree, the same bits every run).
void CudaBackend::accumulate_body_impulses(float dt) {
  if (!config_.collect_body_forces || n_ == 0) return;
  for (uint32_t body = 0; body < body_count_; ++body) {
    launch_.each_lanes(n_,
                       BoundaryReactionPhase{neighbourhood(), bbody_.data(), body, lambda_sum_.data(),
                                             velocity_lambda_sum_.data(), config_.particle_mass, 1.0f / dt,
                                             impulse_.data(), moment_.data(), pushed_ ? push_.data() : nullptr,
                                             pushed_ ? push_body_.data() : nullptr},
                       "boundary_reaction");
    impulse_sum_.add(body, impulse_.data(), moment_.data(), n_, stream_);
  }
  pushed_ = false;
  DFPBF_CUDA_CHECK(cudaMemsetAsync(lambda_sum_.data(), 0, n_ * sizeof(float), stream_));
  DFPBF_CUDA_CHECK(cudaMemsetAsync(velocity_lambda_sum_.data(), 0, n_ * sizeof(float), stream_));
}

BoundReport CudaBackend::take_bound_report(bool with_particle) {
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

double CudaBackend::time_bare_neighbour_pass(int repeats) {
  const GridView fluid{config_.grid, xp_.data(), grid_.cell_start()};
  return median_bare_neighbour_pass_ms(fluid, config_.kernel, divergence_.data(), n_, repeats, launch_, stream_);
}

std::size_t CudaBackend::device_bytes() const {
  std::size_t total = grid_.bytes() + scan_temp_.bytes() + partial_.bytes() + total_.bytes() + fault_.bytes() +
                      bound_.bytes() + solver_->bytes() + rigid_.bytes() + impulse_sum_.bytes() +
                      diffuse_.bytes() + dfsph_.bytes() + surfaces_.bytes() + coarse_.bytes();
  for (const auto* b : {&x_, &xp_, &v_, &delta_, &bx_, &bv_, &impulse_, &moment_, &push_,
                        &chebyshev_start_, &chebyshev_before_last_}) total += b->bytes();
  for (const auto* b : {&id_, &scratch_id_, &boundary_cell_start_, &bbody_, &fluid_offsets_, &boundary_offsets_,
                        &fluid_indices_, &boundary_indices_, &push_body_, &row_scratch_fluid_,
                        &row_scratch_boundary_})
    total += b->bytes();
  for (const auto* b : {&alpha_, &lambda_, &density_, &divergence_, &carried_, &multiplier_sum_, &bvol_, &lambda_sum_,
                        &velocity_lambda_sum_})
    total += b->bytes();
  return total;
}

}  // namespace

std::unique_ptr<Backend> make_cuda_backend(const EngineConfig& config, const FluidState& fluid,
                                           const BoundarySet& boundary, const CudaTuning& tuning, int device) {
  return std::make_unique<CudaBackend>(config, fluid, boundary, tuning, device);
}

}  // namespace dfpbf
