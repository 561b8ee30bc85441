// The warm start's multiplier rules (cuda/physics/density_constraint.cuh, warm_lambda and
// carried_multiplier) against their definitions in docs/physics.md, on random inputs.
#include "cuda/physics/density_constraint.cuh"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>

using namespace dfpbf;

TEST(WarmLambda, IsThePapersLambdaWhenNothingIsCarried) {
  std::mt19937 rng(std::random_device{}());
  std::uniform_real_distribution<float> c(-0.05f, 0.05f), alpha(-2.0f, -0.01f);
  for (int k = 0; k < 1000; ++k) {
    const float ck = c(rng), ak = alpha(rng);
    for (bool inequality : {true, false}) {
      float carried = 0.0f;
      EXPECT_EQ(warm_lambda(ck, ak, inequality, carried), constraint_lambda(ck, ak, inequality));
      EXPECT_EQ(carried, 0.0f);
    }
  }
}

TEST(WarmLambda, GivesBackAtMostWhatIsCarriedAndWhatTheConstraintAsks) {
  std::mt19937 rng(std::random_device{}());
  std::uniform_real_distribution<float> c(-0.05f, 0.05f), alpha(-2.0f, -0.01f), carry(-0.05f, 0.0f);
  int given_back = 0;
  for (int k = 0; k < 1000; ++k) {
    const float ck = c(rng), ak = alpha(rng), before = carry(rng);
    float carried = before;
    const float l = warm_lambda(ck, ak, true, carried);
    if (ck > 0.0f) {
      EXPECT_EQ(l, ck * ak) << "a compressed particle is corrected as in the paper";
      EXPECT_EQ(carried, before);
    } else {
      const float want = ck * ak;  // >= 0
      EXPECT_GE(l, 0.0f);
      EXPECT_EQ(l, std::min(want, -before)) << "c " << ck << ", alpha " << ak << ", carried " << before;
      EXPECT_EQ(carried, before + l) << "what is given back is no longer carried";
      EXPECT_LE(carried, 0.0f) << "never more than is carried";
      given_back += l > 0.0f;
    }
  }
  EXPECT_GT(given_back, 100);
  // The equality constraint (PBF) pulls by itself: nothing to give back.
  float carried = -0.01f;
  EXPECT_EQ(warm_lambda(-0.02f, -1.0f, false, carried), constraint_lambda(-0.02f, -1.0f, false));
  EXPECT_EQ(carried, -0.01f);
}

// The carried share (docs/physics.md step 4.0): theta times the sum, no lower than the floor of
// solver.warm_start_cap; a floor of -infinity (no cap) leaves theta times the sum.
TEST(WarmLambda, CarriedShareIsThetaTimesTheSumNoLowerThanTheFloor) {
  const unsigned seed = std::random_device{}();
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> sum(-50.0f, 5.0f), theta(0.0f, 1.0f), floor(-20.0f, -0.1f);
  const float none = -std::numeric_limits<float>::infinity();
  for (int k = 0; k < 1000; ++k) {
    const float s = sum(rng), t = theta(rng), f = floor(rng);
    const float c = carried_multiplier(t, s, f);
    EXPECT_GE(c, f);
    if (t * s >= f) EXPECT_EQ(c, t * s);
    else EXPECT_EQ(c, f);
    EXPECT_EQ(carried_multiplier(t, s, none), t * s);
  }
}
