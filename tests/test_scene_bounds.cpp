// The loader's whole-scene bounds other than size: the time step and the step count
// (host/scene/time_bounds.h) and the lengths single precision can hold
// (host/scene/precision_bounds.h). Each bound is tried just inside and just outside.
#include "scene/precision_bounds.h"
#include "scene/scene_loader.h"
#include "scene/time_bounds.h"
#include "scene_test_support.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace {

using dfpbf::SceneOverride;
using dfpbf::test::expect_scene_error;

const std::string kColumn = DFPBF_SOURCE_DIR "/scenes/resting_column.json";

dfpbf::Scene column(const std::vector<SceneOverride>& o = {}) { return dfpbf::load_scene(kColumn, o); }

TEST(TimeBounds, AnAbsurdStepIsRefusedNamingTimeDt) {
  expect_scene_error([] { column({{"time.dt", "1e308"}}); },
                     {"key 'time.dt': expected a step of at most 10 s", "got 1e+308",
                      "(the value came from --set time.dt=1e308)"},
                     kColumn);
  // The bound holds in cfl mode too, where dt is the upper clamp.
  expect_scene_error([] { column({{"time.mode", "cfl"}, {"time.dt", "11"}}); }, {"key 'time.dt'", "at most 10 s"},
                     kColumn);
}

TEST(TimeBounds, AStepThatFallsThroughTheWholeBoxIsRefused) {
  // The column's box is 0.6 m tall: sqrt(2 * 0.6 / 9.81) = 0.35 s of free fall.
  EXPECT_NO_THROW(column({{"time.dt", "0.34"}}));
  expect_scene_error([] { column({{"time.dt", "0.36"}}); },
                     {"key 'time.dt': a first step of 0.36 s would let a particle fall 0.636 m",
                      "largest extent 0.6 m", "at most 0.35 s"},
                     kColumn);
  // A gravity of 1e30 m/s^2 at the usual step.
  expect_scene_error([] { column({{"gravity", "[0, 0, -1e30]"}}); }, {"key 'time.dt'", "gravity 1e+30 m/s^2"},
                     kColumn);
  // Without gravity nothing falls, and only the fixed maximum applies.
  EXPECT_NO_THROW(column({{"gravity", "[0, 0, 0]"}, {"time.dt", "10"}, {"time.duration", "100"}}));
}

TEST(TimeBounds, TheStepCountIsAtMostABillion) {
  EXPECT_NO_THROW(column({{"time.steps", "1000000000"}}));
  expect_scene_error([] { column({{"time.steps", "1000000001"}}); },
                     {"key 'time.steps': expected at most 1000000000 steps, got 1000000001"}, kColumn);
  // From time.duration / time.dt: 1e300 s would never end.
  expect_scene_error([] { column({{"time.duration", "1e300"}}); },
                     {"key 'time.duration': 1e+300 s at time.dt = 0.005 s would take 2e+302 steps",
                      "at most 1000000000 steps"},
                     kColumn);
  // time.steps decides where it is set: the duration is then not used.
  EXPECT_NO_THROW(column({{"time.duration", "1e300"}, {"time.steps", "3"}}));
  // In cfl mode a run may take duration / dt_min steps.
  expect_scene_error([] { column({{"time.mode", "cfl"}, {"time.dt_min", "1e-10"}}); },
                     {"key 'time.dt_min': a CFL run of time.duration = 1 s may take up to", "1e+10 steps"}, kColumn);
  EXPECT_NO_THROW(column({{"time.mode", "cfl"}, {"time.dt_min", "2e-9"}}));
}

TEST(PrecisionBounds, TheRadiusMustSuitTheKernelInSinglePrecision) {
  dfpbf::Scene s = column();
  s.particle_radius = 2e-5;
  EXPECT_TRUE(dfpbf::precision_problems(s).empty());  // cubic: down to 1e-6 m
  s.solver.kernel = dfpbf::KernelKind::poly6_spiky;
  const auto p = dfpbf::precision_problems(s);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].key, "particle_radius");
  EXPECT_NE(p[0].text.find("from 0.0001 m to 1000 m with the poly6_spiky kernel"), std::string::npos) << p[0].text;
  s.particle_radius = 2e3;
  EXPECT_EQ(dfpbf::precision_problems(s).size(), 1u);
  s.particle_radius = 1e3;
  EXPECT_TRUE(dfpbf::precision_problems(s).empty());
}

TEST(PrecisionBounds, AContainerFarFromTheOriginIsRefused) {
  // 131072 r = 3276.8 m at r = 0.025 m.
  EXPECT_NO_THROW(column({{"container", R"({"min": [3000, 0, 0], "max": [3000.4, 0.4, 0.6]})"},
                          {"fluid_blocks.0.min", "[3000, 0, 0]"}, {"fluid_blocks.0.max", "[3000.4, 0.4, 0.3]"}}));
  expect_scene_error(
      [] {
        column({{"container", R"({"min": [1e7, 0, 0], "max": [10000000.4, 0.4, 0.6]})"},
                {"fluid_blocks.0.min", "[1e7, 0, 0]"}, {"fluid_blocks.0.max", "[10000000.4, 0.4, 0.3]"}});
      },
      {"key 'container.min': a corner 1e+07 m from the origin is more than 131072 particle radii (3277 m)",
       "positions there are 1 m (40 r) apart"},
      kColumn);
}

}  // namespace
