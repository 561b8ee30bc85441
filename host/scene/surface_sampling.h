// Poisson-disk sampling of a mesh surface (paper section 4.2: every rigid body is sampled into
// one layer of boundary particles, Akinci et al. 2012): no two samples closer than the spacing,
// the surface covered up to gaps of about the spacing, and the same points for the same mesh,
// spacing and seed on every machine (a standard generator, std::mt19937, whose output the C++
// standard fixes, turned into numbers by our own arithmetic, not by the library's distributions).
#pragma once

#include "scene/mesh.h"

#include <cstdint>
#include <vector>

namespace dfpbf {

// Dart throwing over dense candidates: `candidates_per_sample` candidates a sample of a hexagonal
// packing at this spacing are drawn uniformly by area, then taken in draw order when no sample
// taken before lies within `spacing`. Throws MeshError for a spacing that is not positive or that
// would give more than 50 million candidates. Where `triangle_of` is given, it receives the index
// of the triangle each sample lies on (for its normal).
std::vector<glm::dvec3> poisson_disk_surface_samples(const TriangleMesh& mesh, double spacing, uint32_t seed,
                                                     double candidates_per_sample = 30.0,
                                                     std::vector<std::size_t>* triangle_of = nullptr);

}  // namespace dfpbf
