#include "app/comparison.h"

#include <cmath>
#include <stdexcept>

namespace dfpbf::app {

StateDifference position_difference(const std::vector<Vec3>& engine_x, const std::vector<uint32_t>& engine_id,
                                    const std::vector<glm::dvec3>& reference_x) {
  if (engine_x.size() != reference_x.size() || engine_id.size() != engine_x.size())
    throw std::invalid_argument("engine and reference hold different particle counts");
  StateDifference d;
  double sum = 0.0;
  for (std::size_t k = 0; k < engine_x.size(); ++k) {
    const glm::dvec3& r = reference_x.at(engine_id[k]);
    const double dx = engine_x[k].x - r.x, dy = engine_x[k].y - r.y, dz = engine_x[k].z - r.z;
    const double e = std::sqrt(dx * dx + dy * dy + dz * dz);
    sum += e;
    if (e > d.max || std::isnan(e)) {
      d.max = std::isnan(e) ? INFINITY : e;
      d.worst_id = engine_id[k];
    }
  }
  d.mean = engine_x.empty() ? 0.0 : sum / static_cast<double>(engine_x.size());
  return d;
}

}  // namespace dfpbf::app
