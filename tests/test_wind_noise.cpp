// The wind's Perlin noise (docs/physics.md, "Perlin noise"): the engine's float version
// (cuda/physics/perlin_noise.cuh) and the reference's double version (host/reference/) against a
// table computed independently by tools/perlin_reference_values.py, and the properties the wind
// relies on: values in [-1, 1], zero at lattice points, continuity, seeds that matter.
// CPU equals GPU is tested in tests/test_cuda_backend.cpp.
#include "cuda/physics/perlin_noise.cuh"
#include "cuda/physics/wind_field.cuh"
#include "reference/reference_wind.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace dfpbf;

namespace {

struct NoiseCase {
  Vec3 p;
  uint32_t seed;
  double value;
};

// Printed by tools/perlin_reference_values.py (Python, double precision, its own hash).
const NoiseCase kPythonTable[] = {
    // tools/perlin_reference_values.py: {x, y, z}, seed, noise
    {{0.5f, 0.5f, 0.5f}, 0u, 0.0},
    {{0.5f, 0.5f, 0.5f}, 1u, -0.120615},
    {{0.25f, 0.75f, 0.125f}, 42u, 0.5262212522543559},
    {{1.375f, -2.625f, 0.8125f}, 42u, 0.2407928618576434},
    {{-0.3125f, -0.6875f, -0.9375f}, 7u, -0.14726005968970046},
    {{3.5f, 1.25f, 2.0625f}, 123456789u, -0.4268885755027458},
    {{10.0625f, 0.4375f, 5.75f}, 2147483647u, -0.1203484600116984},
    {{-17.25f, 3.875f, 0.0625f}, 4294967295u, 0.1606818147603562},
    {{0.10000000149011612f, 0.20000000298023224f, 0.30000001192092896f}, 5u, -0.024301598141216928},
    {{2.71875f, 1.4140625f, 0.5703125f}, 98u, -0.03812731434107468},
    {{2.71875f, 1.4140625f, 0.5703125f}, 99u, 0.04632257821734697},
    {{2.71875f, 1.4140625f, 0.5703125f}, 100u, -0.36531490078996365},
    {{-4.0f, 0.5f, 0.5f}, 3u, 0.0},
    {{0.9921875f, 0.0078125f, 0.5f}, 11u, -1.1546049704314775e-06},
    {{123.456787109375f, -45.6875f, 7.8125f}, 2024u, 0.4305337158008812},
    {{0.35546875f, 0.51953125f, 0.5f}, 8u, -0.012479603137137415},
};

glm::dvec3 to_d(Vec3 p) { return glm::dvec3(p.x, p.y, p.z); }

std::vector<Vec3> random_points(unsigned seed, int n, float extent) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-extent, extent);
  std::vector<Vec3> p(static_cast<std::size_t>(n));
  for (Vec3& q : p) q = Vec3{u(rng), u(rng), u(rng)};
  return p;
}

TEST(PerlinNoise, FixedValuesForFixedInputs) {
  for (const NoiseCase& c : kPythonTable) {
    SCOPED_TRACE("point (" + std::to_string(c.p.x) + ", " + std::to_string(c.p.y) + ", " + std::to_string(c.p.z) +
                 "), seed " + std::to_string(c.seed));
    // float arithmetic against the double table: a few float roundings of values of order 1.
    EXPECT_NEAR(perlin_noise(c.p, c.seed), c.value, 2e-6) << "engine";
    EXPECT_NEAR(reference::perlin_noise(to_d(c.p), c.seed), c.value, 1e-12) << "reference";
  }
}

TEST(PerlinNoise, EngineEqualsReferenceOnRandomPoints) {
  const unsigned seed = static_cast<unsigned>(std::random_device{}());
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937 rng(seed);
  double worst = 0.0;
  for (const Vec3& p : random_points(seed, 20000, 50.0f)) {
    const uint32_t s = static_cast<uint32_t>(rng());
    worst = std::max(worst, std::abs(perlin_noise(p, s) - reference::perlin_noise(to_d(p), s)));
  }
  // Points up to 50 cells out keep ~6 bits fewer of their fraction in float: 1e-5 covers that.
  EXPECT_LT(worst, 1e-5);
}

TEST(PerlinNoise, ValuesLieInMinusOneToOneAndUseTheRange) {
  const unsigned seed = static_cast<unsigned>(std::random_device{}());
  SCOPED_TRACE("seed " + std::to_string(seed));
  float lo = 0.0f, hi = 0.0f;
  uint32_t s = 0;
  for (const Vec3& p : random_points(seed, 200000, 20.0f)) {
    const float n = perlin_noise(p, s++);
    ASSERT_TRUE(n >= -1.0f && n <= 1.0f) << n;
    lo = std::min(lo, n);
    hi = std::max(hi, n);
  }
  // The normalisation is not overly cautious: random points come near both ends.
  EXPECT_LT(lo, -0.8f);
  EXPECT_GT(hi, 0.8f);
}

// The bound behind kPerlinNormalisation, by brute force over the gradients: the interpolation
// weights are >= 0, so the largest raw value at a point takes, at each corner, the gradient of
// the 12 that gives the largest g . d. Over a fine grid of the cell (and the maximum point that
// tools/perlin_noise_range.py found) that largest value, normalised, stays <= 1 and comes close.
TEST(PerlinNoise, NormalisationBoundsTheLargestPossibleValue) {
  const auto largest = [](float x, float y, float z) {
    float best[8];
    for (int c = 0; c < 8; ++c) {
      const float dx = (c & 1) ? x - 1.0f : x, dy = (c & 2) ? y - 1.0f : y, dz = (c & 4) ? z - 1.0f : z;
      best[c] = -10.0f;
      for (uint32_t g = 0; g < 12; ++g) best[c] = std::max(best[c], gradient_dot(g, dx, dy, dz));
    }
    const float u = perlin_fade(x), v = perlin_fade(y), w = perlin_fade(z);
    const float y0 = perlin_lerp(v, perlin_lerp(u, best[0], best[1]), perlin_lerp(u, best[2], best[3]));
    const float y1 = perlin_lerp(v, perlin_lerp(u, best[4], best[5]), perlin_lerp(u, best[6], best[7]));
    return perlin_lerp(w, y0, y1);
  };
  float top = largest(0.35525670f, 0.51850779f, 0.5f);
  const int n = 48;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j)
      for (int k = 0; k <= n; ++k)
        top = std::max(top, largest(static_cast<float>(i) / n, static_cast<float>(j) / n, static_cast<float>(k) / n));
  EXPECT_LE(top * kPerlinNormalisation, 1.0f);
  EXPECT_GT(top * kPerlinNormalisation, 0.999f);
}

TEST(PerlinNoise, ZeroAtLatticePoints) {
  for (int i = -5; i <= 5; ++i)
    for (int j = -5; j <= 5; ++j)
      for (int k = -3; k <= 3; ++k)
        for (uint32_t s : {0u, 1u, 77u, 4294967295u}) {
          const Vec3 p{static_cast<float>(i), static_cast<float>(j), static_cast<float>(k)};
          ASSERT_EQ(perlin_noise(p, s), 0.0f) << i << " " << j << " " << k << " seed " << s;
          ASSERT_EQ(reference::perlin_noise(to_d(p), s), 0.0) << i << " " << j << " " << k << " seed " << s;
        }
}

TEST(PerlinNoise, ContinuousAcrossCellFaces) {
  // Its gradient is bounded (each corner term has slope <= 2 and the fade's slope is <= 15/8), so
  // a step of 1e-4 changes the noise by well under 1e-2, also where the step crosses a cell face.
  const unsigned seed = static_cast<unsigned>(std::random_device{}());
  SCOPED_TRACE("seed " + std::to_string(seed));
  const float d = 1e-4f;
  double worst = 0.0;
  for (const Vec3& p : random_points(seed, 50000, 8.0f)) {
    for (const Vec3& q : {Vec3{p.x + d, p.y, p.z}, Vec3{p.x, p.y + d, p.z}, Vec3{p.x, p.y, p.z + d}})
      worst = std::max(worst, static_cast<double>(std::abs(perlin_noise(q, 9u) - perlin_noise(p, 9u))));
  }
  EXPECT_LT(worst, 1e-2);
  // Just below and just above an integer: the two sides of the face agree.
  for (float face : {-3.0f, 0.0f, 1.0f, 4.0f}) {
    const float below = std::nextafter(face, -100.0f), above = std::nextafter(face, 100.0f);
    EXPECT_NEAR(perlin_noise(Vec3{below, 0.3f, 0.6f}, 5u), perlin_noise(Vec3{above, 0.3f, 0.6f}, 5u), 1e-5);
    EXPECT_NEAR(perlin_noise(Vec3{0.3f, 0.6f, below}, 5u), perlin_noise(Vec3{0.3f, 0.6f, above}, 5u), 1e-5);
  }
}

TEST(PerlinNoise, GradientsAreTheDocumentedEdgeVectorsInOrder) {
  // docs/physics.md's table G; g . d is one addition, so it must be exact.
  const int g[12][3] = {{1, 1, 0}, {-1, 1, 0}, {1, -1, 0}, {-1, -1, 0}, {1, 0, 1},  {-1, 0, 1},
                        {1, 0, -1}, {-1, 0, -1}, {0, 1, 1}, {0, -1, 1}, {0, 1, -1}, {0, -1, -1}};
  for (const Vec3& d : random_points(11, 200, 1.0f)) {
    for (uint32_t k = 0; k < 12; ++k) {
      const float want = static_cast<float>(g[k][0] * static_cast<double>(d.x) + g[k][1] * static_cast<double>(d.y) +
                                            g[k][2] * static_cast<double>(d.z));
      ASSERT_EQ(gradient_dot(k, d.x, d.y, d.z), want) << "gradient " << k;
    }
  }
}

TEST(PerlinNoise, DifferentSeedsGiveDifferentFields) {
  const std::vector<Vec3> pts = random_points(3, 1000, 5.0f);
  int differ = 0;
  for (const Vec3& p : pts) differ += perlin_noise(p, 10u) != perlin_noise(p, 11u);
  EXPECT_GT(differ, 990);
}

TEST(PerlinNoise, WindComponentsUseSeedsSPlusOneAndMinusOne) {
  // eq. (22): v_rand = A (noise(x, s), noise(x, s + 1), noise(x, s - 1)), x in noise cells.
  WindStep w{};
  w.amplitude = 3.0f;
  w.inverse_noise_scale = 0.5f;  // a noise scale of 2 m
  w.seed = 0u;                   // s - 1 wraps to 2^32 - 1
  const Vec3 x{2.75f, -1.25f, 0.625f};
  const Vec3 p{1.375f, -0.625f, 0.3125f};
  const Vec3 v = wind_random_velocity(x, w);
  EXPECT_EQ(v.x, 3.0f * perlin_noise(p, 0u));
  EXPECT_EQ(v.y, 3.0f * perlin_noise(p, 1u));
  EXPECT_EQ(v.z, 3.0f * perlin_noise(p, 4294967295u));
  EXPECT_NE(v.x, v.y);
  EXPECT_NE(v.y, v.z);
}

}  // namespace
