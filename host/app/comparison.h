// Engine against reference: the difference of the two particle sets, matched by initial index.
#pragma once

#include "cuda/core/vec3.cuh"

#include <glm/vec3.hpp>

#include <cstdint>
#include <vector>

namespace dfpbf::app {

struct StateDifference {
  double max = 0.0;   // largest |x_engine - x_reference| over particles, m
  double mean = 0.0;
  uint32_t worst_id = 0;
};

// engine_x[k] is particle engine_id[k] of the initial state, reference_x[i] is particle i.
StateDifference position_difference(const std::vector<Vec3>& engine_x, const std::vector<uint32_t>& engine_id,
                                    const std::vector<glm::dvec3>& reference_x);

}  // namespace dfpbf::app
