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
  // Every buffer at its size for the whole update first: a reallocation (cudaFree) while a
  // kernel that reads the old storage is still queued would be a use after free.
  const uint32_t rows = std::max(living_, f.n) + 1;
  alive_.grow(rows);
  count_.grow(rows);
  normal_.grow(std::max<uint32_t>(f.n, 1u));
  scratch_.grow(std::max<uint32_t>(p.capacity, 1u));
  d_.grow(std::max(std::max<uint32_t>(p.capacity, 1u), living_));
  // Move and classify the living, then keep the survivors in order: count_ keeps the flags,
  // alive_ becomes their scan (each survivor's slot).
  launch.each(living_ + 1, AdvanceDiffusePhase{f.grid, f.v, f.nb.kernel, p, d_.data(), alive_.data(), living_},
              "advance_diffuse");
  if (living_ > 0)
    DFPBF_CUDA_CHECK(cudaMemcpyAsync(count_.data(), alive_.data(), (living_ + 1) * sizeof(uint32_t),
                                     cudaMemcpyDeviceToDevice, stream));
  const uint32_t survivors = living_ > 0 ? scan(alive_, living_, stream) : 0u;
  launch.each(living_, CompactDiffusePhase{d_.data(), count_.data(), alive_.data(), scratch_.data()}, "compact_diffuse");
  d_.swap(scratch_);  // both hold the cap

  // Emit from the fluid, in fluid (grid) order, up to the cap.
  launch.each(f.n, SurfaceNormalPhase{f.nb, normal_.data()}, "surface_normal");
  launch.each(f.n + 1, EmissionCountPhase{f.nb, f.v, normal_.data(), f.id, p, count_.data(), f.n}, "emission_count");
  // count_ holds the counts; alive_ becomes their scan (first), so EmitPhase sees both.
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

namespace {

struct DiffuseAttributesPhase {
  const DiffuseParticle* d;
  float lifetime;
  float4* out;
  __device__ void operator()(uint32_t k) const {
    const DiffuseParticle p = d[k];
    out[k] = make_float4(p.x.x, p.x.y, p.x.z, diffuse_kind_and_life(p, lifetime));
  }
};

}  // namespace

long DiffuseDevice::write_render_attributes(float4* out, std::size_t capacity, float lifetime,
                                            cudaStream_t stream) const {
  if (living_ > capacity) return -1;
  if (living_ > 0)
    ParticleLauncher(stream, 1).each(living_, DiffuseAttributesPhase{d_.data(), lifetime, out}, "diffuse_attributes");
  DFPBF_CUDA_CHECK(cudaStreamSynchronize(stream));
  return static_cast<long>(living_);
}

std::size_t DiffuseDevice::bytes() const {
  return d_.bytes() + scratch_.bytes() + normal_.bytes() + alive_.bytes() + count_.bytes() + scan_temp_.bytes();
}

}  // namespace dfpbf
