#include "cuda/body_surfaces_device.cuh"

#include "cuda/core/device_transfer.cuh"
#include "engine/body_surfaces.h"

#include <vector>

namespace dfpbf {

void DeviceBodySurfaces::upload(const BodySurfaces* s, uint32_t bodies, cudaStream_t stream) {
  count_ = 0;
  if (!s || s->empty()) return;
  dfpbf::upload(triangles_, s->triangles, stream);
  dfpbf::upload(grids_, s->grids, stream);
  dfpbf::upload(cell_start_, s->cell_start, stream);
  dfpbf::upload(cell_triangles_, s->cell_triangles, stream);
  dfpbf::upload(rest_poses_, std::vector<BodyPose>(bodies), stream);
  count_ = static_cast<uint32_t>(s->grids.size());
  band_ = s->band;
}

}  // namespace dfpbf
