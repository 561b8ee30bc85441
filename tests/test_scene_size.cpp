// The size estimate (host/scene/scene_size.h): an upper bound of, and close to, what the samplers
// and the grid give on the shipped scenes and on random ones; the refusal of scenes too large
// for uint32 indices or for the machine, naming the key and the numbers; a 9.8M scene loads.
#include "engine/counting_sort_grid_cpu.h"
#include "scene/sampling.h"
#include "scene/scene_loader.h"
#include "scene/scene_size.h"
#include "scene_test_support.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

namespace {

using dfpbf::SceneError;
using json = nlohmann::json;

const std::string kScenes = DFPBF_SOURCE_DIR "/scenes/";

std::vector<std::string> shipped_scenes() {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(kScenes))
    if (e.path().extension() == ".json") out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

double engine_grid_cells(const dfpbf::Scene& s) {
  const auto v = [](const glm::dvec3& p) {
    return dfpbf::Vec3{static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)};
  };
  return make_solver_grid(v(s.container.min), v(s.container.max), static_cast<float>(s.support_radius()))
      .cell_count();
}

// The boundary estimate is the container's count exactly, plus the bodies' roughly (their
// surface area over 0.87 b^2, a hexagonal packing at the boundary spacing b): at least the
// Poisson-disk sampler's count, and at most three times it.
TEST(SceneSize, BoundsAndIsCloseToTheShippedScenes) {
  const std::vector<std::string> scenes = shipped_scenes();
  ASSERT_GE(scenes.size(), 11u);
  int with_bodies = 0;
  for (const std::string& path : scenes) {
    const dfpbf::Scene s = dfpbf::load_scene(path);
    const dfpbf::InitialState state = dfpbf::sample_scene(s);
    const dfpbf::SceneSize z = dfpbf::estimate_scene_size(s);
    const double fluid = static_cast<double>(state.fluid_positions.size());
    EXPECT_GE(z.fluid_particles, fluid) << path;
    EXPECT_LE(z.fluid_particles, 2.0 * fluid) << path;
    std::size_t body_samples = 0;
    for (const dfpbf::BodySample& b : state.bodies) body_samples += b.count;
    dfpbf::Scene walls = s;
    walls.bodies.clear();
    const double container_estimate = dfpbf::estimate_scene_size(walls).boundary_particles;
    EXPECT_EQ(container_estimate, static_cast<double>(state.boundary_positions.size() - body_samples)) << path;
    const double body_estimate = z.boundary_particles - container_estimate;
    if (s.bodies.empty()) {
      EXPECT_EQ(body_estimate, 0.0) << path;
    } else {
      ++with_bodies;
      EXPECT_GE(body_estimate, static_cast<double>(body_samples)) << path;
      EXPECT_LE(body_estimate, 3.0 * static_cast<double>(body_samples)) << path;
    }
    // The engine counts its grid in float; a row more or less per axis at most.
    EXPECT_NEAR(z.grid_cells, engine_grid_cells(s), 0.05 * engine_grid_cells(s)) << path;
    EXPECT_GT(z.host_bytes, 100.0 * fluid) << path;
  }
  EXPECT_GE(with_bodies, 8);  // floating_cube, lighthouse_*, lifebuoy_*, boat_in_wind
}

// Random blocks (overlapping ones too, where the loader takes them) at radii whose spacings fit
// the boxes a whole number of times or not at all.
TEST(SceneSize, IsAnUpperBoundOnRandomScenes) {
  std::mt19937 rng(11);
  const auto uniform = [&rng](double lo, double hi) { return lo + (hi - lo) * (rng() / 4294967296.0); };
  const json base = json::parse(std::ifstream(kScenes + "resting_column.json"));
  int tested = 0;
  for (int n = 0; n < 200; ++n) {
    json j = base;
    const glm::dvec3 c{uniform(0.3, 1.0), uniform(0.3, 1.0), uniform(0.3, 1.0)};
    j["container"] = {{"min", {0, 0, 0}}, {"max", {c.x, c.y, c.z}}};
    j["particle_radius"] = uniform(0.01, 0.04);
    j["boundary"]["spacing"] = uniform(0.5, 2.0);
    j["fluid_blocks"] = json::array();
    const int blocks = 1 + static_cast<int>(rng() % 3);
    for (int b = 0; b < blocks; ++b) {
      json lo = json::array(), hi = json::array();
      for (int a = 0; a < 3; ++a) {
        const double x0 = rng() % 3 == 0 ? 0.0 : uniform(0.0, 0.6 * c[a]);
        const double x1 = rng() % 3 == 0 ? c[a] : uniform(x0 + 0.3 * (c[a] - x0), c[a]);
        lo.push_back(x0);
        hi.push_back(x1);
      }
      j["fluid_blocks"].push_back({{"min", lo}, {"max", hi}, {"velocity", {0, 0, 0}}});
    }
    dfpbf::Scene s;
    dfpbf::InitialState state;
    try {
      s = dfpbf::parse_scene(j.dump(), "random.json");
      state = dfpbf::sample_scene(s);
    } catch (const SceneError&) {
      continue;  // a block too small for a particle, or overlaps where they are refused
    }
    ++tested;
    const dfpbf::SceneSize z = dfpbf::estimate_scene_size(s);
    EXPECT_GE(z.fluid_particles, static_cast<double>(state.fluid_positions.size())) << j.dump();
    EXPECT_EQ(z.boundary_particles, static_cast<double>(state.boundary_positions.size())) << j.dump();
  }
  EXPECT_GT(tested, 100);
}

// The loader refuses, with the key, the counts and the limits, before anything is sampled.
TEST(SceneSize, ATinyRadiusIsRefusedWithTheCountsAndTheLimits) {
  dfpbf::test::expect_scene_error(
      [] { dfpbf::load_scene(kScenes + "resting_column.json", {{"particle_radius", "1e-9"}}); },
      {"key 'particle_radius': r = 1e-09 m would need about", "fluid particles (fluid_blocks)",
       "boundary particles (container, boundary.spacing)", "grid cells", "of memory", "at most 4294967295",
       "this machine has", "(the value came from --set particle_radius=1e-9)"},
      kScenes + "resting_column.json");
}

TEST(SceneSize, AHugeContainerIsRefusedNamingTheContainer) {
  dfpbf::test::expect_scene_error(
      [] { dfpbf::load_scene(kScenes + "resting_column.json", {{"container.max", "[1e30, 1e30, 1e30]"}}); },
      {"key 'container': a container of 1e+30 x 1e+30 x 1e+30 m at r = 0.025 m would need about",
       "boundary particles", "too much: boundary particles, grid cells, memory"},
      kScenes + "resting_column.json");
}

TEST(SceneSize, AFineBoundaryIsRefusedNamingTheSpacing) {
  dfpbf::test::expect_scene_error(
      [] { dfpbf::load_scene(kScenes + "resting_column.json", {{"boundary.spacing", "1e-5"}}); },
      {"key 'boundary.spacing': a boundary spacing of 1e-05 r", "too much: boundary particles"},
      kScenes + "resting_column.json");
}

TEST(SceneSize, MemoryAloneIsCheckedAgainstTheMachine) {
  const dfpbf::Scene s = dfpbf::load_scene(kScenes + "dam_break_35k.json");
  const dfpbf::SceneSize z = dfpbf::estimate_scene_size(s);
  dfpbf::SizeLimits small;
  small.memory_bytes = 16.0 * 1024 * 1024;  // a machine of 16 MiB; the scene needs about 30
  const auto p = dfpbf::size_problem(s, z, small);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->key, "particle_radius");
  EXPECT_NE(p->text.find("too much: memory"), std::string::npos) << p->text;
  EXPECT_NE(p->text.find("this machine has 16 MiB"), std::string::npos) << p->text;
  EXPECT_FALSE(dfpbf::size_problem(s, z, dfpbf::SizeLimits{}));  // memory unknown: not checked
}

TEST(SceneSize, TheUint32LimitsAreThoseOfTheEngine) {
  const dfpbf::SizeLimits l = dfpbf::machine_size_limits();
  EXPECT_EQ(l.max_particles, 4294967295.0);
  EXPECT_EQ(l.max_grid_cells, 4294967295.0);
  EXPECT_GT(l.memory_bytes, 0.0);  // sysconf answers on Linux
  // One particle over the limit is refused, the limit itself is not.
  const dfpbf::Scene s = dfpbf::load_scene(kScenes + "resting_column.json");
  dfpbf::SceneSize z = dfpbf::estimate_scene_size(s);
  dfpbf::SizeLimits no_memory;
  z.boundary_particles = 4294967295.0;
  EXPECT_FALSE(dfpbf::size_problem(s, z, no_memory));
  z.boundary_particles = 4294967296.0;
  EXPECT_TRUE(dfpbf::size_problem(s, z, no_memory));
}

// r = 0.005 m on the 73.4k dam break: 9.8M fluid particles, the largest run in bench/RESULTS.md.
TEST(SceneSize, ANineMillionParticleSceneIsNotRefused) {
  const std::vector<dfpbf::SceneOverride> finer = {{"particle_radius", "0.005"}};
  const dfpbf::Scene s = dfpbf::load_scene(kScenes + "dam_break_73k.json", finer);  // on this machine
  const dfpbf::SceneSize z = dfpbf::estimate_scene_size(s);
  EXPECT_GE(z.fluid_particles, 9.8e6);
  EXPECT_LE(z.fluid_particles, 2 * 9.8e6);
  // About 6 GiB by the estimate (the CPU run measured 3.1 GB resident): fits a 16 GiB machine.
  EXPECT_LT(z.host_bytes, 8.0 * 1073741824.0);
  dfpbf::SizeLimits normal;
  normal.memory_bytes = 16.0 * 1073741824.0;
  EXPECT_FALSE(dfpbf::size_problem(s, z, normal));
}

}  // namespace
