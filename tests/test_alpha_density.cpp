// The step-3 walk forms alpha_i and rho_i together (AlphaDensityPhase, also DFSPH's factor
// phase), and the CPU's first density iteration takes that rho_i instead of walking the rows
// again. Both values must be the bits of the separate functions (density_ratio(),
// alpha_factor()), evaluated here on the backend's own rows.
#include "engine_test_support.h"

#include <gtest/gtest.h>

using namespace dfpbf;
using namespace dfpbf::test;

namespace {

TEST(AlphaDensity, OneWalkGivesTheBitsOfTheSeparateFunctions) {
  const Scene scene = box_scene(glm::dvec3(0.8, 0.6, 0.6), glm::dvec3(0.05), glm::dvec3(0.5, 0.4, 0.4), 0.02, "rdfpbf");
  const EngineConfig config = make_engine_config(scene);
  for (unsigned seed : {3u, 17u}) {
    const InitialState st = random_compressed_state(scene, seed);
    auto b = make_cpu_backend(scene, st);
    b->predict(0.005f);
    ASSERT_FALSE(b->build_neighbourhoods().found);
    const float epsilon = 1e-3f;
    b->compute_alpha(epsilon);
    const Neighbourhood nb{b->predicted_positions().data(),
                           NeighbourList{b->fluid_neighbour_offsets().data(), b->fluid_neighbour_indices().data()},
                           b->boundary_positions().data(),
                           b->boundary_volumes().data(),
                           nullptr,
                           NeighbourList{b->boundary_neighbour_offsets().data(), b->boundary_neighbour_indices().data()},
                           config.fluid_volume,
                           config.kernel};
    const auto& alpha = b->alphas();
    const auto& density = b->densities();
    int compressed = 0, near_boundary = 0;
    for (uint32_t i = 0; i < alpha.size(); ++i) {
      ASSERT_EQ(alpha[i], alpha_factor(i, nb, epsilon)) << "alpha of particle " << i;
      ASSERT_EQ(density[i], density_ratio(i, nb)) << "density of particle " << i;
      compressed += density[i] > 1.0f ? 1 : 0;
      near_boundary += nb.boundary.offsets[i + 1] > nb.boundary.offsets[i] ? 1 : 0;
    }
    EXPECT_GT(compressed, 100) << "the test should have active constraints";
    EXPECT_GT(near_boundary, 100) << "the test should have boundary neighbours";
  }
}

}  // namespace
