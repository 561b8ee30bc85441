// The CPU's step-3 walk forms alpha_i and rho_i together (AlphaDensityPhase), and the first
// density iteration takes that rho_i instead of walking the rows again. Both must be the bits of
// the separate walks (density_ratio(), alpha_factor()), which DFSPH's factor phase still makes.
#include "engine_test_support.h"

#include <gtest/gtest.h>

using namespace dfpbf;
using namespace dfpbf::test;

namespace {

TEST(AlphaDensity, OneWalkGivesTheBitsOfTheSeparateWalks) {
  const Scene scene = box_scene(glm::dvec3(0.8, 0.6, 0.6), glm::dvec3(0.05), glm::dvec3(0.5, 0.4, 0.4), 0.02, "rdfpbf");
  for (unsigned seed : {3u, 17u}) {
    const InitialState st = random_compressed_state(scene, seed);
    auto fused = make_cpu_backend(scene, st);
    auto separate = make_cpu_backend(scene, st);
    for (auto* b : {fused.get(), separate.get()}) {
      b->predict(0.005f);
      ASSERT_FALSE(b->build_neighbourhoods().found);
    }
    const float epsilon = 1e-3f;
    fused->compute_alpha(epsilon);
    separate->compute_density_and_alpha(epsilon);  // density_ratio() and alpha_factor(), one after the other
    const auto& a = fused->alphas();
    const auto& b = separate->alphas();
    const auto& da = fused->densities();
    const auto& db = separate->densities();
    ASSERT_EQ(a.size(), b.size());
    int compressed = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      ASSERT_EQ(a[i], b[i]) << "alpha of particle " << i;
      ASSERT_EQ(da[i], db[i]) << "density of particle " << i;
      compressed += da[i] > 1.0f ? 1 : 0;
    }
    EXPECT_GT(compressed, 100) << "the test should have active constraints";
  }
}

}  // namespace
