// The wind section of scene files (docs/scenes.md, "wind"): every key read, the defaults, wind off
// without a section and with --set wind.enabled=false, clear errors for bad values, and the
// Figure 9 scenes as the paper gives them.
#include "scene/sampling.h"
#include "scene/scene_loader.h"
#include "scene_test_support.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <string>
#include <vector>

namespace {

using dfpbf::SceneError;
using dfpbf::SceneOverride;
using json = nlohmann::json;

const char* const kOrigin = "scenes/w.json";

json scene_without_wind() {
  return json::parse(R"({
    "name": "w",
    "particle_radius": 0.025,
    "container": {"min": [0, 0, -0.5], "max": [1, 1, 1]},
    "fluid_blocks": [{"min": [0, 0, -0.5], "max": [0.5, 0.5, 0]}],
    "solver": {
      "method": "rdfpbf", "omega": "default", "density_error": 1e-4, "divergence_error": 1e-3,
      "min_density_iterations": 1, "max_density_iterations": 100,
      "min_velocity_iterations": 1, "max_velocity_iterations": 100,
      "epsilon": "default", "kernel": "cubic", "viscosity": 1e-3,
      "scorr_k": 0, "scorr_n": 4, "scorr_dq": 0.2
    },
    "time": {"mode": "fixed", "dt": 0.005}
  })");
}

json scene_with_wind() {
  json j = scene_without_wind();
  j["wind"] = json::parse(R"({"velocity": [-18, 0, -0.5], "amplitude": 3.0, "beta": 1.5, "seed": 7,
                              "pulse": {"period": 6, "width": 0.75}})");
  return j;
}

dfpbf::Scene parse(const json& j, const std::vector<SceneOverride>& o = {}) {
  return dfpbf::test::parse_scene_json(j, kOrigin, o);
}

void expect_error(const json& j, const std::vector<std::string>& parts, const std::vector<SceneOverride>& o = {}) {
  dfpbf::test::expect_scene_error([&] { parse(j, o); }, parts, kOrigin);
}

TEST(WindScene, NoSectionMeansNoWind) {
  const dfpbf::Scene s = parse(scene_without_wind());
  EXPECT_FALSE(s.wind.enabled);
}

TEST(WindScene, ReadsEveryKey) {
  json j = scene_with_wind();
  j["wind"] = json::parse(R"({
    "enabled": true, "velocity": [-15, 0, -8], "amplitude": 2.5, "noise_scale": 0.5, "seed": 2147483647,
    "noise_redraw": "pulse", "beta": 1.25, "air_density": 1.2, "reference_height": 12, "roughness_length": 0.02,
    "bottom": 0.25, "pulse": {"a3_period": 8, "a3_pulse_width": 150}, "acts_on": "surface",
    "surface_density_ratio": 0.8})");
  const dfpbf::WindSettings w = parse(j).wind;
  EXPECT_TRUE(w.enabled);
  EXPECT_EQ(w.velocity, glm::dvec3(-15, 0, -8));
  EXPECT_EQ(w.amplitude, 2.5);
  EXPECT_EQ(w.noise_scale, 0.5);
  EXPECT_EQ(w.seed, 2147483647u);
  EXPECT_FALSE(w.seed_from_clock);
  EXPECT_EQ(w.noise_redraw, dfpbf::WindNoiseRedraw::pulse);
  EXPECT_EQ(w.beta, 1.25);
  EXPECT_EQ(w.air_density, 1.2);
  EXPECT_EQ(w.reference_height, 12.0);
  EXPECT_EQ(w.roughness_length, 0.02);
  EXPECT_EQ(w.bottom, 0.25);
  EXPECT_EQ(w.pulse.form, dfpbf::WindPulseForm::steps);
  EXPECT_EQ(w.pulse.a3_period, 8);
  EXPECT_EQ(w.pulse.a3_pulse_width, 150);
  EXPECT_EQ(w.acts_on, dfpbf::WindTarget::surface);
  EXPECT_EQ(w.surface_density_ratio, 0.8);
}

TEST(WindScene, DefaultsAreThePapersConstants) {
  const dfpbf::WindSettings w = parse(scene_with_wind()).wind;
  EXPECT_TRUE(w.enabled);  // a section blows unless it says otherwise
  EXPECT_EQ(w.pulse.form, dfpbf::WindPulseForm::seconds);
  EXPECT_EQ(w.pulse.period, 6.0);
  EXPECT_EQ(w.pulse.width, 0.75);
  EXPECT_EQ(w.air_density, 1.293);
  EXPECT_EQ(w.reference_height, 10.0);
  EXPECT_EQ(w.roughness_length, 0.01);
  EXPECT_EQ(w.noise_scale, 1.0);
  EXPECT_EQ(w.noise_redraw, dfpbf::WindNoiseRedraw::step);
  EXPECT_EQ(w.acts_on, dfpbf::WindTarget::all);
  EXPECT_EQ(w.surface_density_ratio, 0.9);
  EXPECT_EQ(w.bottom, -0.5);  // the container's floor
  json always = scene_with_wind();
  always["wind"].erase("pulse");
  EXPECT_EQ(parse(always).wind.pulse.form, dfpbf::WindPulseForm::always);
}

TEST(WindScene, SetEnabledFalseTurnsAnyWindOff) {
  EXPECT_FALSE(parse(scene_with_wind(), {{"wind.enabled", "false"}}).wind.enabled);
  EXPECT_FALSE(parse(scene_without_wind(), {{"wind.enabled", "false"}}).wind.enabled);
  // With the wind off, the keys a blowing wind needs may be missing; the ones present are checked.
  json broken = scene_with_wind();
  broken["wind"]["amplitude"] = -1;
  expect_error(broken, {"key 'wind.amplitude': expected a number >= 0, got -1"}, {{"wind.enabled", "false"}});
  // Turning it on in a scene without one names what is missing.
  expect_error(scene_without_wind(), {"missing key 'wind.velocity'", "missing key 'wind.seed'"},
               {{"wind.enabled", "true"}});
}

TEST(WindScene, SetOverridesWindKeys) {
  const dfpbf::Scene s = parse(scene_with_wind(), {{"wind.velocity", "[-15, 0, -8]"},
                                                   {"wind.pulse", R"({"a3_period": 8, "a3_pulse_width": 150})"},
                                                   {"wind.acts_on", "surface"},
                                                   {"wind.seed", "12"}});
  EXPECT_EQ(s.wind.velocity, glm::dvec3(-15, 0, -8));
  EXPECT_EQ(s.wind.pulse.form, dfpbf::WindPulseForm::steps);
  EXPECT_EQ(s.wind.acts_on, dfpbf::WindTarget::surface);
  EXPECT_EQ(s.wind.seed, 12u);
}

TEST(WindScene, TimeSeedComesFromTheMillisecondClock) {
  json j = scene_with_wind();
  j["wind"]["seed"] = "time";
  const auto before = std::chrono::duration_cast<std::chrono::milliseconds>(
                          std::chrono::system_clock::now().time_since_epoch()).count() % 2147483648ll;
  const dfpbf::WindSettings w = parse(j).wind;
  const auto after = std::chrono::duration_cast<std::chrono::milliseconds>(
                         std::chrono::system_clock::now().time_since_epoch()).count() % 2147483648ll;
  EXPECT_TRUE(w.seed_from_clock);
  if (after >= before) {  // not across the 31-bit wrap (every 24.8 days)
    EXPECT_GE(static_cast<long long>(w.seed), before);
    EXPECT_LE(static_cast<long long>(w.seed), after);
  }
  EXPECT_NE(dfpbf::describe_wind(w).find("seed " + std::to_string(w.seed)), std::string::npos);
}

TEST(WindScene, BadValuesGiveClearErrors) {
  auto with = [](const char* key, json value) {
    json j = scene_with_wind();
    j["wind"][key] = std::move(value);
    return j;
  };
  auto with_pulse = [](json pulse) {
    json j = scene_with_wind();
    j["wind"]["pulse"] = std::move(pulse);
    return j;
  };
  expect_error(with_pulse({{"period", -6}, {"width", 0.75}}),
               {"key 'wind.pulse.period': expected a positive number, got -6"});
  expect_error(with_pulse({{"period", 6}, {"width", 7}}),
               {"key 'wind.pulse.width': expected a positive number <= wind.pulse.period (6)",
                "cannot be longer than its period", "got 7"});
  expect_error(with_pulse({{"period", 6}}), {"missing key 'wind.pulse.width'"});
  expect_error(with_pulse({{"period", 6}, {"width", 1}, {"a3_period", 8}}), {"key 'wind.pulse'", "got both forms"});
  expect_error(with_pulse({{"a3_period", 0}, {"a3_pulse_width", 150}}), {"key 'wind.pulse.a3_period'", "integer >= 1"});
  expect_error(with_pulse({{"a3_period", 8}, {"a3_pulse_width", 1.5}}), {"key 'wind.pulse.a3_pulse_width'"});
  expect_error(with_pulse(json::object()), {"key 'wind.pulse': expected {\"period\": s"});
  expect_error(with("air_density", 0), {"key 'wind.air_density': expected a positive number, got 0"});
  expect_error(with("air_density", -1.293), {"key 'wind.air_density': expected a positive number"});
  expect_error(with("reference_height", 0), {"key 'wind.reference_height': expected a positive number"});
  expect_error(with("roughness_length", -0.01), {"key 'wind.roughness_length': expected a positive number"});
  expect_error(with("noise_scale", 0), {"key 'wind.noise_scale': expected a positive number"});
  expect_error(with("seed", -1), {"key 'wind.seed': expected an integer from 0 to 2147483647, or \"time\""});
  expect_error(with("seed", "clock"), {"key 'wind.seed'", "\"time\""});
  expect_error(with("velocity", json::array({1, 2})), {"key 'wind.velocity': expected an array of 3 numbers"});
  expect_error(with("noise_redraw", "steps"), {"key 'wind.noise_redraw'", "did you mean 'step'?"});
  expect_error(with("acts_on", "top"), {"key 'wind.acts_on': expected one of all, surface"});
  expect_error(with("surface_density_ratio", 1.5), {"key 'wind.surface_density_ratio': expected a number in (0, 1]"});
  expect_error(with("enabled", "yes"), {"key 'wind.enabled': expected true or false"});
  expect_error(with("amplitud", 3), {"unknown key 'wind.amplitud'", "did you mean 'wind.amplitude'?"});
  expect_error(with_pulse({{"period", 6}, {"widht", 1}}), {"unknown key 'wind.pulse.widht'",
                                                           "did you mean 'wind.pulse.width'?"});
  expect_error(scene_with_wind(), {"unknown key 'wind.gust'"}, {{"wind.gust", "1"}});
  json missing = scene_with_wind();
  missing["wind"].erase("amplitude");
  missing["wind"].erase("beta");
  expect_error(missing, {"missing key 'wind.amplitude'", "missing key 'wind.beta'"});
}

// The Figure 9 scenes: the paper's block and box, Delta t, pulses, A, beta and winds.
TEST(WindScene, Figure9ScenesAreThePapers) {
  const struct {
    const char* name;
    bool wind;
    glm::dvec3 velocity;
  } scenes[] = {{"wind_block_none", false, {}},
                {"wind_block_x18_z05", true, {-18, 0, -0.5}},
                {"wind_block_x15_z8", true, {-15, 0, -8}},
                {"wind_block_x10", true, {-10, 0, 0}}};
  // The paper writes x, y, z with y up; our z is up: a paper vector (a, b, c) is our (a, c, b).
  const auto ours = [](glm::dvec3 p) { return glm::dvec3(p.x, p.z, p.y); };
  for (const auto& c : scenes) {
    SCOPED_TRACE(c.name);
    const dfpbf::Scene s = dfpbf::load_scene(std::string(DFPBF_SOURCE_DIR "/scenes/") + c.name + ".json");
    EXPECT_EQ(s.container.max - s.container.min, ours({6, 5, 3}));  // 6L x 5L x 3L, L = 1 m: 5 m tall
    ASSERT_EQ(s.fluid_blocks.size(), 1u);
    const dfpbf::Box& b = s.fluid_blocks[0].box;
    EXPECT_EQ(b.max - b.min, ours({5, 1, 2}));  // 5L x L x 2L: a pool 1 m deep
    EXPECT_EQ(b.min.z, s.container.min.z);      // on the floor, away from the walls
    EXPECT_NEAR(b.min.x + b.max.x, s.container.min.x + s.container.max.x, 1e-12);
    EXPECT_NEAR(b.min.y + b.max.y, s.container.min.y + s.container.max.y, 1e-12);
    const std::size_t fluid = dfpbf::sample_scene(s).fluid_positions.size();
    EXPECT_EQ(fluid, 59616u);
    EXPECT_NEAR(static_cast<double>(fluid), 57900.0, 0.05 * 57900.0) << "the paper's 57.9k";
    EXPECT_EQ(s.time.dt, 0.005);
    EXPECT_EQ(s.wind.enabled, c.wind);
    if (!c.wind) continue;
    EXPECT_EQ(s.wind.velocity, ours(c.velocity));
    EXPECT_EQ(s.wind.velocity.z, 0.0) << "both of the paper's winds are horizontal";
    EXPECT_EQ(s.wind.pulse.form, dfpbf::WindPulseForm::seconds);
    EXPECT_EQ(s.wind.pulse.period, 6.0);
    EXPECT_EQ(s.wind.pulse.width, 0.75);
    EXPECT_EQ(s.wind.amplitude, 3.0);
    EXPECT_EQ(s.wind.beta, 1.5);
    EXPECT_EQ(s.wind.acts_on, dfpbf::WindTarget::all);
    EXPECT_FALSE(s.wind.seed_from_clock) << "a shipped scene repeats exactly";
  }
}

}  // namespace
