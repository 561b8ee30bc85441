// The diffuse particles (spray, foam, bubbles; cuda/physics/diffuse_particles.cuh) on the CUDA
// backend: the phases of cuda/phases/diffuse_phases.cuh as kernels, the scans through CUB. The
// backend hands in its state after a finished step; two small read-backs a step (the survivors'
// and the emitted count, which size the next launches).
#pragma once

#include "cuda/core/device_buffer.cuh"
#include "cuda/launch_per_particle.cuh"
#include "cuda/physics/diffuse_particles.cuh"

#include <cuda_runtime.h>

#include <cstdint>
#include <vector>

namespace dfpbf {

struct DiffuseFluidView {
  Neighbourhood nb;  // x: the positions after the step
  GridView grid;     // over the same positions
  const Vec3* v;
  const uint32_t* id;
  uint32_t n;
};

class DiffuseDevice {
 public:
  DiffuseDevice();
  ~DiffuseDevice();
  DiffuseDevice(const DiffuseDevice&) = delete;
  DiffuseDevice& operator=(const DiffuseDevice&) = delete;

  void update(const DiffuseParams& p, const DiffuseFluidView& f, const ParticleLauncher& launch, cudaStream_t stream);
  void download(std::vector<DiffuseParticle>& out, cudaStream_t stream) const;
  // The renderer's 4 floats of each living particle (diffuse_kind_and_life) into `capacity`
  // float4 slots at `out` (CUDA-GL sharing), waiting until written; returns how many, or -1,
  // writing nothing, where they do not fit.
  long write_render_attributes(float4* out, std::size_t capacity, float lifetime, cudaStream_t stream) const;
  std::size_t bytes() const;

 private:
  // The exclusive scan of a[0..count] in place; returns the total (a[count] after the scan).
  uint32_t scan(DeviceBuffer<uint32_t>& a, uint32_t count, cudaStream_t stream);
  DeviceBuffer<DiffuseParticle> d_, scratch_;
  DeviceBuffer<Vec3> normal_;
  DeviceBuffer<uint32_t> alive_, count_;
  DeviceBuffer<unsigned char> scan_temp_;
  uint32_t* host_total_ = nullptr;  // pinned
  uint32_t living_ = 0;
};

}  // namespace dfpbf
