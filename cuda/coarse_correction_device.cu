#include "cuda/coarse_correction_device.cuh"

#include "cuda/core/cuda_check.cuh"
#include "cuda/phases/coarse_phases.cuh"
#include "cuda/phases/particle_update_phases.cuh"
#include "cuda/phases/phase_value.cuh"

namespace dfpbf {

namespace {

// All cells of one colour, every sweep (the CPU backend walks lists of them instead: the same
// updates, in an order that cannot matter, since a colour reads only the other).
struct CoarseSweepGridPhase {
  CoarseSweepPhase sweep;
  int colour;
  DFPBF_HD void operator()(uint32_t c) const {
    if (sweep.type[c] != kFluidCell || !coarse_colour(sweep.grid.geometry, c, colour)) return;
    sweep.pressure[c] = coarse_relaxed_pressure(sweep.grid, sweep.type, sweep.source, sweep.diagonal, sweep.pressure,
                                                c, sweep.omega);
  }
};

struct FitValuePhase {
  const float* values;
  DFPBF_HD PhaseValue operator()(uint32_t c) const { return PhaseValue{values[c], -1e300}; }
};

}  // namespace

CoarseCorrectionGpu::~CoarseCorrectionGpu() {
  if (host_) cudaFreeHost(host_);  // nothing to report from a destructor
}

double CoarseCorrectionGpu::apply(const EngineConfig& config, CoarseCellRanges cells_of, const Neighbourhood& nb,
                                  uint32_t n, const ParticleLauncher& launch, cudaStream_t stream, CoarseTargets out,
                                  bool density_current) {
  const float h = config.grid.cell_size;
  CoarseGrid grid{config.grid,          cells_of.fluid_start, cells_of.boundary_start, cells_of.boundary_body,
                  config.container_min, config.container_max, h * h * h / config.fluid_volume};
  const uint32_t cells = config.grid.cell_count();
  if (!host_) DFPBF_CUDA_CHECK(cudaMallocHost(reinterpret_cast<void**>(&host_), 2 * sizeof(SumMaxD)));
  type_.resize(cells);
  for (auto* a : {&fill_, &source_, &diagonal_, &ghost_, &fit_a_, &fit_b_}) a->resize(cells);
  if (pressure_.size() != cells) {
    pressure_.resize(cells);
    DFPBF_CUDA_CHECK(cudaMemsetAsync(pressure_.data(), 0, cells * sizeof(float), stream));
  }
  change_.resize(n);
  grid.x = out.xp;
  grid.fill = fill_.data();  // after the resize: the buffer may have moved
  partial_.resize(particle_blocks(cells));
  total_.resize(2);
  if (!density_current) launch.each_lanes(n, DensityRatioPhase{nb, out.density}, "coarse_density");
  launch.each(cells, CoarseSourcePhase{grid, out.density, fill_.data(), type_.data(), source_.data(), pressure_.data()},
              "coarse_source");
  launch.each(cells, CoarseDiagonalPhase{grid, type_.data(), diagonal_.data()}, "coarse_diagonal");
  const CoarseSweepPhase sweep{grid,          type_.data(), source_.data(), diagonal_.data(), pressure_.data(),
                               config.coarse_omega, nullptr};
  for (int s = 0; s < config.coarse_sweeps; ++s)
    for (int colour = 0; colour < 2; ++colour)
      launch.each(cells, CoarseSweepGridPhase{sweep, colour}, "coarse_sweep");
  launch.each(cells, CoarseGhostPhase{grid, type_.data(), pressure_.data(), ghost_.data()}, "coarse_ghost");
  launch.each(n, CoarseDisplacementPhase{grid.geometry, ghost_.data(), out.xp, out.delta}, "coarse_move");
  launch.each_lanes(n, DensityChangePhase{nb, out.delta, change_.data()}, "coarse_change");
  launch.each(cells, CoarseFitPhase{grid, type_.data(), source_.data(), change_.data(), fit_a_.data(), fit_b_.data()},
              "coarse_fit");
  const int blocks = static_cast<int>(particle_blocks(cells));
  for (int k = 0; k < 2; ++k) {
    launch.each_reduced(cells, FitValuePhase{k == 0 ? fit_a_.data() : fit_b_.data()}, partial_.data(), "coarse_sum");
    reduce_partials_kernel<<<1, kReduceThreads, 0, stream>>>(partial_.data(), blocks, total_.data() + k);
    DFPBF_CUDA_LAUNCHED("reduce_partials_kernel");
  }
  DFPBF_CUDA_CHECK(cudaMemcpyAsync(host_, total_.data(), 2 * sizeof(SumMaxD), cudaMemcpyDeviceToHost, stream));
  DFPBF_CUDA_CHECK(cudaStreamSynchronize(stream));
  const double num = host_[0].sum, den = host_[1].sum;
  const double scale = den > 0.0 && num < 0.0 ? -num / den : 0.0;
  if (scale == 0.0) return 0.0;
  launch.each(n, ApplyCorrectionPhase{out.xp, out.delta, static_cast<float>(scale), config.clamp, config.max_correction,
                                      out.bound, out.bound + 1, nullptr, nullptr},
              "coarse_apply");
  return scale;
}

std::size_t CoarseCorrectionGpu::bytes() const {
  return type_.bytes() + fill_.bytes() + source_.bytes() + diagonal_.bytes() + pressure_.bytes() + ghost_.bytes() +
         change_.bytes() + fit_a_.bytes() + fit_b_.bytes() + partial_.bytes() + total_.bytes();
}

}  // namespace dfpbf
