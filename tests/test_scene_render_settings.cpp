// The scene's "render" section (host/scene/render_settings.h, docs/scenes.md): defaults, every
// key read, and each bad value named with the file, the key and what was expected, from the
// file and from --set alike.
#include "scene/scene.h"
#include "scene/scene_loader.h"
#include "scene_test_support.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <functional>
#include <string>
#include <vector>

namespace {

using dfpbf::SceneError;
using dfpbf::SceneOverride;
using json = nlohmann::json;

const char* const kOrigin = "scenes/r.json";

json base() {
  return json::parse(R"({
    "name": "r", "particle_radius": 0.025,
    "container": {"min": [0, 0, 0], "max": [1, 1, 1]},
    "fluid_blocks": [{"min": [0, 0, 0], "max": [0.5, 0.5, 0.5]}],
    "solver": {"method": "rdfpbf", "omega": "default", "density_error": 1e-4, "divergence_error": 1e-3,
      "min_density_iterations": 1, "max_density_iterations": 100, "min_velocity_iterations": 1,
      "max_velocity_iterations": 100, "epsilon": "default", "kernel": "cubic", "viscosity": 1e-3,
      "scorr_k": 0, "scorr_n": 4, "scorr_dq": 0.2},
    "time": {"mode": "fixed", "dt": 0.005}
  })");
}

dfpbf::Scene parse(const json& j, const std::vector<SceneOverride>& o = {}) {
  return dfpbf::test::parse_scene_json(j, kOrigin, o);
}

void expect_error(const json& j, const std::vector<std::string>& parts, const std::vector<SceneOverride>& o = {}) {
  dfpbf::test::expect_scene_error([&] { parse(j, o); }, parts, kOrigin);
}

json with_render(const json& render) {
  json j = base();
  j["render"] = render;
  return j;
}

}  // namespace

TEST(SceneRender, DefaultsWithoutTheSection) {
  const dfpbf::Scene s = parse(base());
  EXPECT_FALSE(s.render.camera.has_value());
  EXPECT_DOUBLE_EQ(s.render.fps, 30.0);
  EXPECT_DOUBLE_EQ(s.render.speed_min, 0.0);
  EXPECT_FALSE(s.render.speed_max.has_value());
  EXPECT_FALSE(s.render.show_boundary);
}

TEST(SceneRender, ReadsEveryKey) {
  const dfpbf::Scene s = parse(with_render(json::parse(R"({
    "camera": {"position": [2, -3, 1.5], "look_at": [0.5, 0.5, 0.2], "up": [0, 0, 2], "fov": 55},
    "fps": 24, "speed_min": 0.1, "speed_max": 2.5, "show_boundary": true})")));
  ASSERT_TRUE(s.render.camera.has_value());
  EXPECT_EQ(s.render.camera->position, glm::dvec3(2, -3, 1.5));
  EXPECT_EQ(s.render.camera->look_at, glm::dvec3(0.5, 0.5, 0.2));
  EXPECT_EQ(s.render.camera->up, glm::dvec3(0, 0, 2));
  EXPECT_DOUBLE_EQ(s.render.camera->fov_deg, 55.0);
  EXPECT_DOUBLE_EQ(s.render.fps, 24.0);
  EXPECT_DOUBLE_EQ(s.render.speed_min, 0.1);
  ASSERT_TRUE(s.render.speed_max.has_value());
  EXPECT_DOUBLE_EQ(*s.render.speed_max, 2.5);
  EXPECT_TRUE(s.render.show_boundary);
  // "auto" and the camera's defaults.
  const dfpbf::Scene a = parse(with_render(json::parse(R"({"camera": {"position": [2, -3, 1], "look_at": [0, 0, 0]},
                                                          "speed_max": "auto"})")));
  EXPECT_FALSE(a.render.speed_max.has_value());
  EXPECT_EQ(a.render.camera->up, glm::dvec3(0, 0, 1));
  EXPECT_DOUBLE_EQ(a.render.camera->fov_deg, 40.0);
}

TEST(SceneRender, UnknownKeysSuggestTheNearest) {
  expect_error(with_render(json::parse(R"({"camra": {}})")), {"unknown key 'render.camra'", "did you mean 'render.camera'"});
  expect_error(with_render(json::parse(R"({"camera": {"position": [1, 1, 1], "look_at": [0, 0, 0], "lookat": [0, 0, 0]}})")),
               {"unknown key 'render.camera.lookat'", "did you mean 'render.camera.look_at'"});
  expect_error(with_render(json::parse(R"({"speed_mx": 2})")), {"unknown key 'render.speed_mx'", "did you mean 'render.speed_max'"});
  // A camera key at the render level points to where it belongs.
  expect_error(with_render(json::parse(R"({"fov": 30})")), {"unknown key 'render.fov'", "did you mean 'render.camera.fov'"});
}

TEST(SceneRender, WrongTypesAndRanges) {
  expect_error(with_render(json(3)), {"key 'render'", "expected an object"});
  expect_error(with_render(json::parse(R"({"camera": [1, 2, 3]})")), {"key 'render.camera'", "expected an object"});
  expect_error(with_render(json::parse(R"({"camera": {"position": [1, 2], "look_at": [0, 0, 0]}})")),
               {"key 'render.camera.position'", "expected an array of 3 numbers"});
  expect_error(with_render(json::parse(R"({"camera": {"look_at": [0, 0, 0]}})")),
               {"missing key 'render.camera.position'"});
  expect_error(with_render(json::parse(R"({"camera": {"position": [1, 1, 1], "look_at": [0, 0, 0], "fov": 180}})")),
               {"key 'render.camera.fov'", "in (0, 180)", "got 180"});
  expect_error(with_render(json::parse(R"({"camera": {"position": [1, 1, 1], "look_at": [1, 1, 1]}})")),
               {"key 'render.camera.look_at'", "a point other than render.camera.position"});
  expect_error(with_render(json::parse(R"({"camera": {"position": [0, 0, 2], "look_at": [0, 0, 0]}})")),
               {"key 'render.camera.up'", "not parallel to the view direction"});
  expect_error(with_render(json::parse(R"({"fps": 0})")), {"key 'render.fps'", "expected a positive number", "got 0"});
  expect_error(with_render(json::parse(R"({"speed_min": -1})")), {"key 'render.speed_min'", "a number >= 0"});
  expect_error(with_render(json::parse(R"({"speed_min": 1, "speed_max": 0.5})")),
               {"key 'render.speed_max'", "\"auto\" or a number > render.speed_min (1)", "got 0.5"});
  expect_error(with_render(json::parse(R"({"speed_max": "automatic"})")), {"key 'render.speed_max'", "\"auto\""});
  expect_error(with_render(json::parse(R"({"show_boundary": "yes"})")),
               {"key 'render.show_boundary'", "expected true or false"});
}

TEST(SceneRender, OverridesAreValidatedTheSameWay) {
  const dfpbf::Scene s = parse(base(), {{"render.speed_max", "3"}, {"render.camera.position", "[1,-2,1]"},
                                        {"render.camera.look_at", "[0.5,0.5,0.2]"}, {"render.fps", "60"}});
  EXPECT_DOUBLE_EQ(*s.render.speed_max, 3.0);
  EXPECT_EQ(s.render.camera->position, glm::dvec3(1, -2, 1));
  EXPECT_DOUBLE_EQ(s.render.fps, 60.0);
  EXPECT_FALSE(parse(with_render(json::parse(R"({"speed_max": 2})")), {{"render.speed_max", "auto"}})
                   .render.speed_max.has_value());
  expect_error(base(), {"key 'render.fps'", "expected a positive number", "the value came from --set render.fps=-2"},
               {{"render.fps", "-2"}});
  expect_error(base(), {"unknown key 'render.camera.fvo'", "given with --set", "did you mean 'render.camera.fov'"},
               {{"render.camera.fvo", "30"}});
  // A camera made by --set alone still needs its position and target.
  expect_error(base(), {"missing key 'render.camera.position'", "missing key 'render.camera.look_at'"},
               {{"render.camera.fov", "30"}});
}
