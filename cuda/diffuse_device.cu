#include "cuda/diffuse_device.cuh"
#include "cuda/core/cuda_check.cuh"
#include "cuda/phases/diffuse_phases.cuh"

#include <cub/device/device_scan.cuh>

#include <algorithm>

namespace dfpbf {

DiffuseDevice::DiffuseDevice() {
  DFPBF_CUDA_CHECK(cudaMallocHost(reinterpret_cast<void**>(&host_total_), sizeof(uint32_t)));
}

DiffuseDevice::~DiffuseDevice() {
  if (host_total_) cudaFreeHost(host_total_);
}

uint32_t DiffuseDevice::scan(DeviceBuffer<uint32_t>& a, uint32_t count, cudaStream_t stream) {
  std::size_t temp = 0;
  const int items = static_cast<int>(count + 1);
  DFPBF_CUDA_CHECK(cub::DeviceScan::ExclusiveSum(nullptr, temp, a.data(), a.data(), items, stream));
  scan_temp_.grow(temp);
  DFPBF_CUDA_CHECK(cub::DeviceScan::ExclusiveSum(scan_temp_.data(), temp, a.data(), a.data(), items, stream));
  DFPBF_CUDA_CHECK(cudaMemcpyAsync(host_total_, a.data() + count, sizeof(uint32_t), cudaMemcpyDeviceToHost, stream));
  DFPBF_CUDA_CHECK(cudaStreamSynchronize(stream));  // the total sizes the next launch
  return *host_total_;
}

void DiffuseDevice::update(const DiffuseParams& p, const DiffuseFluidView& f, const ParticleLauncher& launch,
                           cudaStream_t stream) {
  // Move and classify the living, then keep the survivors in order (alive is scanned in place:
  // the compaction reads the flags from the scan's differences).
  alive_.grow(living_ + 1);
  launch.each(living_ + 1, AdvanceDiffusePhase{f.grid, f.v, f.nb.kernel, p, d_.data(), alive_.data(), living_},
              "advance_diffuse");
  count_.grow(living_ + 1);
  if (living_ > 0)
    DFPBF_CUDA_CHECK(cudaMemcpyAsync(count_.data(), alive_.data(), (living_ + 1) * sizeof(uint32_t),
                                     cudaMemcpyDeviceToDevice, stream));
  const uint32_t survivors = living_ > 0 ? scan(alive_, living_, stream) : 0u;
  scratch_.grow(std::max<uint32_t>(p.capacity, 1u));
  launch.each(living_, CompactDiffusePhase{d_.data(), count_.data(), alive_.data(), scratch_.data()}, "compact_diffuse");
  d_.swap(scratch_);
  d_.grow(std::max<uint32_t>(p.capacity, 1u));

  // Emit from the fluid, in fluid (grid) order, up to the cap.
  normal_.grow(f.n);
  launch.each(f.n, SurfaceNormalPhase{f.nb, normal_.data()}, "surface_normal");
  count_.grow(f.n + 1);
  launch.each(f.n + 1, EmissionCountPhase{f.nb, f.v, normal_.data(), f.id, p, count_.data(), f.n}, "emission_count");
  // count_ holds the counts; alive_ becomes their scan (first), so EmitPhase sees both.
  alive_.grow(f.n + 1);
  DFPBF_CUDA_CHECK(cudaMemcpyAsync(alive_.data(), count_.data(), (f.n + 1) * sizeof(uint32_t), cudaMemcpyDeviceToDevice,
                                   stream));
  const uint32_t emitted = scan(alive_, f.n, stream);
  const uint32_t room = p.capacity > survivors ? p.capacity - survivors : 0u;
  launch.each(f.n, EmitPhase{f.nb.x, f.v, f.id, count_.data(), alive_.data(), survivors, p, d_.data()}, "emit_diffuse");
  living_ = survivors + std::min(emitted, room);
}

void DiffuseDevice::download(std::vector<DiffuseParticle>& out, cudaStream_t stream) const {
  out.resize(living_);
  if (living_ > 0)
    DFPBF_CUDA_CHECK(cudaMemcpyAsync(out.data(), d_.data(), living_ * sizeof(DiffuseParticle), cudaMemcpyDeviceToHost,
                                     stream));
  DFPBF_CUDA_CHECK(cudaStreamSynchronize(stream));
}

std::size_t DiffuseDevice::bytes() const {
  return d_.bytes() + scratch_.bytes() + normal_.bytes() + alive_.bytes() + count_.bytes() + scan_temp_.bytes();
}

}  // namespace dfpbf
