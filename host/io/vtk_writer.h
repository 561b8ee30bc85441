// Particle snapshots as legacy VTK (version 3.0) binary POLYDATA, which ParaView opens as is.
#pragma once

#include "cuda/core/vec3.cuh"

#include <string>
#include <vector>

namespace dfpbf {

// Writes POINTS, one VERTICES cell per point (so ParaView draws them), and POINT_DATA for
// each optional array that is non-empty: VECTORS velocity, SCALARS speed (|velocity|),
// SCALARS density_ratio, SCALARS id. A non-empty array whose size differs from positions
// throws std::invalid_argument naming it. The file is written to path + ".partial" and
// renamed to path on success; I/O failure throws std::runtime_error naming the path.
void write_vtk_particles(const std::string& path, const std::vector<Vec3>& positions,
                         const std::vector<Vec3>& velocities,
                         const std::vector<float>& density_ratio, const std::vector<int>& ids);

}  // namespace dfpbf
