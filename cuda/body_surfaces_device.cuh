// The bodies' meshes for the body clamp on the device (host/engine/body_surfaces.h): uploaded once
// with the boundary set, and the identity poses the clamp reads while no body has moved.
#pragma once

#include "cuda/core/device_buffer.cuh"
#include "cuda/physics/rigid_pose.cuh"
#include "cuda/physics/surface_distance.cuh"

#include <cuda_runtime.h>

#include <cstdint>

namespace dfpbf {

struct BodySurfaces;

class DeviceBodySurfaces {
 public:
  // Null or empty: none. `bodies` poses of the identity are kept for the bodies at rest.
  void upload(const BodySurfaces* surfaces, uint32_t bodies, cudaStream_t stream);
  bool empty() const { return count_ == 0; }
  BodySurfacesView view() const {
    return BodySurfacesView{triangles_.data(), grids_.data(), cell_start_.data(), cell_triangles_.data(), count_, band_};
  }
  const BodyPose* rest_poses() const { return rest_poses_.data(); }
  std::size_t bytes() const {
    return triangles_.bytes() + grids_.bytes() + cell_start_.bytes() + cell_triangles_.bytes() + rest_poses_.bytes();
  }

 private:
  DeviceBuffer<SurfaceTriangle> triangles_;
  DeviceBuffer<SurfaceGrid> grids_;
  DeviceBuffer<uint32_t> cell_start_, cell_triangles_;
  DeviceBuffer<BodyPose> rest_poses_;
  uint32_t count_ = 0;
  float band_ = 0.0f;
};

}  // namespace dfpbf
