#include "engine/cpu_diffuse.h"
#include "engine/parallel_for.h"

#include "cuda/phases/diffuse_phases.cuh"

#include <algorithm>

namespace dfpbf {

namespace {

// out[k] = sum of in[0..k) over k = 0..size; returns the total.
uint32_t exclusive_scan(const std::vector<uint32_t>& in, std::vector<uint32_t>& out) {
  out.resize(in.size());
  uint32_t total = 0;
  for (std::size_t k = 0; k < in.size(); ++k) {
    out[k] = total;
    total += in[k];
  }
  return total;
}

}  // namespace

void CpuDiffuse::update(const DiffuseParams& p, const Neighbourhood& nb, GridView grid, const Vec3* v,
                        const uint32_t* id, uint32_t n) {
  // Move and classify the living, then keep the survivors in order.
  const uint32_t living = static_cast<uint32_t>(d_.size());
  alive_.assign(living + 1, 0u);
  parallel_for(living, AdvanceDiffusePhase{grid, v, nb.kernel, p, d_.data(), alive_.data(), living});
  const uint32_t survivors = exclusive_scan(alive_, slot_);
  scratch_.resize(survivors);
  parallel_for(living, CompactDiffusePhase{d_.data(), alive_.data(), slot_.data(), scratch_.data()});
  d_.swap(scratch_);

  // Emit from the fluid, in fluid (grid) order, up to the cap.
  normal_.resize(n);
  parallel_for(n, SurfaceNormalPhase{nb, normal_.data()});
  count_.assign(n + 1, 0u);
  parallel_for(n + 1, EmissionCountPhase{nb, v, normal_.data(), id, p, count_.data(), n});
  const uint32_t emitted = exclusive_scan(count_, first_);
  const uint32_t room = p.capacity > survivors ? p.capacity - survivors : 0u;
  d_.resize(survivors + std::min(emitted, room));
  parallel_for(n, EmitPhase{nb.x, v, id, count_.data(), first_.data(), survivors, p, d_.data()});
}

}  // namespace dfpbf
