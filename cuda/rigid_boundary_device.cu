#include "cuda/rigid_boundary_device.cuh"

#include "cuda/core/cuda_check.cuh"
#include "cuda/phases/grid_phases.cuh"
#include "cuda/phases/particle_update_phases.cuh"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace dfpbf {

namespace {
constexpr uint32_t kNone = 0xffffffffu;

template <class T>
void copy_device(DeviceBuffer<T>& dst, const DeviceBuffer<T>& src, cudaStream_t stream) {
  dst.resize(src.size());
  if (src.size() > 0)
    DFPBF_CUDA_CHECK(cudaMemcpyAsync(dst.data(), src.data(), src.size() * sizeof(T), cudaMemcpyDeviceToDevice, stream));
}
}  // namespace

RigidBoundaryDevice::~RigidBoundaryDevice() {
  if (host_poses_) cudaFreeHost(host_poses_);
  if (host_fault_) cudaFreeHost(host_fault_);
}

void RigidBoundaryDevice::keep_rest(const DeviceBoundaryArrays& a, uint32_t bodies, cudaStream_t stream) {
  bodies_ = bodies;
  copy_device(rest_x_, *a.x, stream);
  copy_device(rest_volume_, *a.volume, stream);
  copy_device(rest_body_, *a.body, stream);
  placed_x_.resize(rest_x_.size());
  placed_v_.resize(rest_x_.size());
  poses_.resize(bodies);
  fault_.resize(1);
  if (host_capacity_ < bodies) {
    if (host_poses_) DFPBF_CUDA_CHECK(cudaFreeHost(host_poses_));
    DFPBF_CUDA_CHECK(cudaMallocHost(reinterpret_cast<void**>(&host_poses_), bodies * sizeof(BodyPose)));
    host_capacity_ = bodies;
  }
  if (!host_fault_) DFPBF_CUDA_CHECK(cudaMallocHost(reinterpret_cast<void**>(&host_fault_), sizeof(uint32_t)));
}

bool RigidBoundaryDevice::move(const GridGeometry& grid, const std::vector<BodyPose>& poses,
                               const ParticleLauncher& launch, const DeviceBoundaryArrays& a, cudaStream_t stream,
                               uint32_t* outside, uint32_t* outside_body) {
  const uint32_t n = static_cast<uint32_t>(rest_x_.size());
  // The pinned copy is reused next step; the stream waits for this step's upload before then
  // (move() synchronises below), so it is never overwritten in flight.
  std::copy(poses.begin(), poses.end(), host_poses_);
  DFPBF_CUDA_CHECK(cudaMemcpyAsync(poses_.data(), host_poses_, poses.size() * sizeof(BodyPose), cudaMemcpyHostToDevice,
                                   stream));
  launch.each(n, RigidBoundaryPhase{rest_x_.data(), rest_body_.data(), poses_.data(), placed_x_.data(), placed_v_.data()},
              "rigid_boundary");
  grid_.sort(grid, placed_x_.data(), n, fault_.data(), stream);
  DFPBF_CUDA_CHECK(cudaMemcpyAsync(host_fault_, fault_.data(), sizeof(uint32_t), cudaMemcpyDeviceToHost, stream));
  DFPBF_CUDA_CHECK(cudaStreamSynchronize(stream));
  if (*host_fault_ != kNone) {
    *outside = *host_fault_;
    DFPBF_CUDA_CHECK(cudaMemcpy(outside_body, rest_body_.data() + *outside, sizeof(uint32_t), cudaMemcpyDeviceToHost));
    return false;
  }
  const uint32_t* perm = grid_.permutation();
  launch.each(n, GatherPhase<Vec3>{perm, placed_x_.data(), a.x->data()}, "gather_boundary_x");
  launch.each(n, GatherPhase<Vec3>{perm, placed_v_.data(), a.v->data()}, "gather_boundary_v");
  launch.each(n, GatherPhase<float>{perm, rest_volume_.data(), a.volume->data()}, "gather_boundary_volume");
  launch.each(n, GatherPhase<uint32_t>{perm, rest_body_.data(), a.body->data()}, "gather_boundary_body");
  a.cell_start->resize(grid.cell_count() + 1);
  DFPBF_CUDA_CHECK(cudaMemcpyAsync(a.cell_start->data(), grid_.cell_start(), (grid.cell_count() + 1) * sizeof(uint32_t),
                                   cudaMemcpyDeviceToDevice, stream));
  return true;
}

std::size_t RigidBoundaryDevice::bytes() const {
  return rest_x_.bytes() + placed_x_.bytes() + placed_v_.bytes() + rest_volume_.bytes() + rest_body_.bytes() +
         poses_.bytes() + fault_.bytes() + grid_.bytes();
}

}  // namespace dfpbf
