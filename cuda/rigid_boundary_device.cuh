// The boundary of the CUDA backend as rigid bodies move it (Backend::set_body_poses): the set as
// it was given (positions, volumes, body ids) stays on the device; each step every particle is
// placed by its body's pose (rigid_pose.cuh), sorted into the grid by a second counting-sort grid
// and gathered into the backend's boundary arrays, all on the device: the host sends the poses
// (a few hundred bytes) and reads back one word, whether a particle left the grid.
#pragma once

#include "cuda/core/device_buffer.cuh"
#include "cuda/counting_sort_grid.cuh"
#include "cuda/launch_per_particle.cuh"
#include "cuda/physics/rigid_pose.cuh"

#include <cstdint>
#include <vector>

namespace dfpbf {

// The backend's boundary arrays, in grid order.
struct DeviceBoundaryArrays {
  DeviceBuffer<Vec3>* x;
  DeviceBuffer<Vec3>* v;
  DeviceBuffer<float>* volume;
  DeviceBuffer<uint32_t>* body;
  DeviceBuffer<uint32_t>* cell_start;
};

class RigidBoundaryDevice {
 public:
  RigidBoundaryDevice() = default;
  RigidBoundaryDevice(const RigidBoundaryDevice&) = delete;
  RigidBoundaryDevice& operator=(const RigidBoundaryDevice&) = delete;
  ~RigidBoundaryDevice();

  // Takes the arrays as they are now (after set_boundary's upload) as the set to move.
  void keep_rest(const DeviceBoundaryArrays& a, uint32_t bodies, cudaStream_t stream);
  // Places, sorts and gathers into `a`. Returns false, leaving `a` in an unknown state, when a
  // particle left the grid; *outside then holds its index in the rest set and *outside_body its
  // body.
  bool move(const GridGeometry& grid, const std::vector<BodyPose>& poses, const ParticleLauncher& launch,
            const DeviceBoundaryArrays& a, cudaStream_t stream, uint32_t* outside, uint32_t* outside_body);
  std::size_t bytes() const;
  // The poses of the last move(), on the device, indexed by body id (the body clamp reads them).
  const BodyPose* poses() const { return poses_.data(); }

 private:
  uint32_t bodies_ = 0;
  DeviceBuffer<Vec3> rest_x_, placed_x_, placed_v_;
  DeviceBuffer<float> rest_volume_;
  DeviceBuffer<uint32_t> rest_body_, fault_;
  DeviceBuffer<BodyPose> poses_;
  CountingSortGridGpu grid_;
  BodyPose* host_poses_ = nullptr;  // pinned, for the asynchronous upload
  std::size_t host_capacity_ = 0;
  uint32_t* host_fault_ = nullptr;  // pinned
};

}  // namespace dfpbf
