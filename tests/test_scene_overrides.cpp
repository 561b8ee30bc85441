// --set overrides (docs/scenes.md, "Overrides"; host/scene/scene_overrides.h): the KEY=VALUE
// syntax, unknown keys with suggestions, values validated like a file's and named as coming from
// --set, and every declared key path (host/scene/scene_keys.h) taken by --set.
#include "scene/scene_keys.h"
#include "scene/scene_loader.h"
#include "scene/scene_printer.h"
#include "scene_test_support.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace {

using dfpbf::SceneError;
using dfpbf::SceneOverride;
using json = nlohmann::json;

// The file name, base scene and error checks every loader test uses (scene_test_support.h).
using namespace dfpbf::test::scene_file;

TEST(SceneOverrides, ParseOverride) {
  SceneOverride o = dfpbf::parse_override("a.b=1");
  EXPECT_EQ(o.key, "a.b");
  EXPECT_EQ(o.value, "1");
  o = dfpbf::parse_override("name=a=b");  // the first '=' splits
  EXPECT_EQ(o.key, "name");
  EXPECT_EQ(o.value, "a=b");
  o = dfpbf::parse_override("description=");
  EXPECT_EQ(o.value, "");
}

TEST(SceneOverrides, BadSyntax) {
  expect_error([] { dfpbf::parse_override("solver.omega"); }, {"--set 'solver.omega'", "expected KEY=VALUE"},
               "--set");
  expect_error([] { dfpbf::parse_override("=0.2"); }, {"--set '=0.2'", "key before '=' is empty"}, "--set");
  expect_error([] { dfpbf::parse_override(""); }, {"expected KEY=VALUE"}, "--set");
}

TEST(SceneOverrides, BadKey) {
  expect_json_error(base(), {"scenes/x.json: unknown key 'solver.omgea' given with --set solver.omgea=0.2",
                             "did you mean 'solver.omega'?"},
                    {{"solver.omgea", "0.2"}});
  expect_json_error(base(), {"unknown key 'gravity.x'", "--set", "takes one whole value"}, {{"gravity.x", "1"}});
  expect_json_error(base(), {"unknown key 'fluid_blocks.first'", "--set", "as in fluid_blocks.0.min"},
                    {{"fluid_blocks.first", "1"}});
  expect_json_error(base(), {"key 'fluid_blocks.3'", "--set", "has 1 element(s)"}, {{"fluid_blocks.3.min", "[0,0,0]"}});
  expect_json_error(base(), {"key 'time..dt'", "--set", "empty part"}, {{"time..dt", "1"}});
  expect_json_error(base(), {"key 'fluid_blocks.99999999999999999999'", "has 1 element(s)"},
                    {{"fluid_blocks.99999999999999999999.min", "[0,0,0]"}});
}

TEST(SceneOverrides, ChangeValues) {
  const dfpbf::Scene s = parse(base(), {{"time.dt", "0.002"},
                                        {"gravity", "[0, 0, -1]"},
                                        {"solver.kernel", "poly6_spiky"},  // bare word: a string
                                        {"solver.max_density_iterations", "7"},
                                        {"name", "123"},                  // string key: the text
                                        {"fluid_blocks.0.velocity", "[1, 0, 0]"},
                                        {"output.vtk_every", "5"}});
  EXPECT_EQ(s.time.dt, 0.002);
  EXPECT_EQ(s.gravity, glm::dvec3(0, 0, -1));
  EXPECT_EQ(s.solver.kernel, dfpbf::KernelKind::poly6_spiky);
  EXPECT_EQ(s.solver.max_density_iterations, 7);
  EXPECT_EQ(s.name, "123");
  EXPECT_EQ(s.fluid_blocks[0].velocity, glm::dvec3(1, 0, 0));
  EXPECT_EQ(s.output.vtk_every, 5);
  const dfpbf::Scene g = parse(base(), {{"boundary.volume_scale", "0.5"}});
  EXPECT_FALSE(g.boundary_volume_calibrated);
  EXPECT_EQ(g.boundary_volume_scale, 0.5);
  json k = base();
  k["boundary"]["volume_scale"] = 0.5;
  EXPECT_TRUE(parse(k, {{"boundary.volume_scale", "calibrated"}}).boundary_volume_calibrated);
  EXPECT_FALSE(parse(base(), {{"boundary.clamp", "false"}}).clamp_to_container);
  // Later overrides win; a section the file leaves out is created.
  json j = base();
  j.erase("output");
  const dfpbf::Scene t = parse(j, {{"time.dt", "0.002"}, {"time.dt", "0.003"}, {"output.vtk_every", "2"}});
  EXPECT_EQ(t.time.dt, 0.003);
  EXPECT_EQ(t.output.vtk_every, 2);
}

TEST(SceneOverrides, BadValueSaysItCameFromSet) {
  expect_json_error(base(), {"key 'time.dt': expected a positive number, got \"abc\"", "--set time.dt=abc"},
                    {{"time.dt", "abc"}});
  expect_json_error(base(), {"unknown key 'time.dtt'", "did you mean 'time.dt'?", "--set time="},
                    {{"time", R"({"mode": "fixed", "dtt": 1})"}});
  // A value that does not read as JSON is a string, even one that nearly does.
  expect_json_error(base(), {"key 'time.dt'", "got \"1e999\"", "--set time.dt=1e999"}, {{"time.dt", "1e999"}});
}

TEST(SceneOverrides, DefaultOmegaFollowsTheMethod) {
  EXPECT_EQ(parse(base()).solver.omega, 0.1);  // rdfpbf
  EXPECT_EQ(parse(base(), {{"solver.method", "dfpbf"}}).solver.omega, 0.0);
  EXPECT_EQ(parse(base(), {{"solver.method", "pbf"}}).solver.omega, 0.0);
  EXPECT_EQ(parse(base(), {{"solver.method", "rpbf"}}).solver.omega, 0.1);
  EXPECT_EQ(parse(base(), {{"solver.method", "dfpbf"}, {"solver.omega", "0.3"}}).solver.omega, 0.3);
  json j = base();
  j["solver"]["omega"] = 0.25;
  EXPECT_EQ(parse(j, {{"solver.omega", "default"}, {"solver.method", "pbf"}}).solver.omega, 0.0);
}

// Two scenes that name every key, each value of the second different from the first's and valid
// in it: --set of any key of b on a must take.
json scene_a() {
  json j = base();
  j["name"] = "a";
  j["wind"] = json::parse(R"({
    "enabled": true, "velocity": [-2, 0, 0], "amplitude": 1.0, "noise_scale": 1.0, "seed": 1,
    "noise_redraw": "step", "beta": 1.5, "air_density": 1.293, "reference_height": 10,
    "roughness_length": 0.01, "bottom": 0, "pulse": {"period": 1, "width": 0.5},
    "acts_on": "all", "surface_density_ratio": 0.9})");
  j["render"] = json::parse(R"({
    "camera": {"position": [2, -2, 1], "look_at": [0.5, 0.5, 0.3], "up": [0, 0, 1], "fov": 40},
    "fps": 30, "speed_min": 0, "speed_max": "auto", "show_boundary": false})");
  // A body of every key, so that each bodies[i] key has an element 0 to set.
  j["bodies"] = json::parse(R"([{"name": "crate", "position": [0.5, 0.5, 0.3], "rotation": [0, 0, 15],
    "scale": 0.2, "dynamic": true, "density": 500, "velocity": [0, 0, 0], "angular_velocity": [0, 0, 0],
    "friction": 0.5, "seed": 1}])");
  j["bodies"][0]["mesh"] = dfpbf::test::shipped_mesh("box.obj");
  return j;
}

json scene_b() {
  json j = json::parse(R"({
    "name": "b", "description": "scene b", "particle_radius": 0.02, "rest_density": 998,
    "gravity": [0, 0, -9.8],
    "container": {"min": [-0.1, -0.1, -0.1], "max": [1.2, 1.1, 1.3]},
    "boundary": {"spacing": 1.2, "volume_scale": 0.7, "clamp": false},
    "fluid_blocks": [{"min": [0.1, 0.1, 0.1], "max": [0.6, 0.4, 0.5], "velocity": [1, 0, 0]}],
    "wind": {"enabled": false, "velocity": [-3, 1, 0], "amplitude": 2.0, "noise_scale": 0.5, "seed": 7,
             "noise_redraw": "pulse", "beta": 1.25, "air_density": 1.2, "reference_height": 12,
             "roughness_length": 0.02, "bottom": 0.05, "pulse": {"period": 2, "width": 0.25},
             "acts_on": "surface", "surface_density_ratio": 0.8},
    "solver": {"method": "pbf", "omega": 0.3, "density_error": 2e-4, "divergence_error": 2e-3,
               "min_density_iterations": 2, "max_density_iterations": 50, "min_velocity_iterations": 0,
               "max_velocity_iterations": 20, "epsilon": 1e-5, "kernel": "poly6_spiky", "viscosity": 2e-3,
               "scorr_k": 0.1, "scorr_n": 3, "scorr_dq": 0.3, "warm_start": 0.5, "max_correction": 0.25,
               "max_density_error": 0.05},
    "time": {"mode": "cfl", "dt": 0.004, "cfl_factor": 0.8, "dt_min": 5e-5, "duration": 0.5, "steps": 3,
             "max_courant": 0.5, "max_substeps": 8},
    "output": {"vtk_every": 5},
    "render": {"camera": {"position": [3, -1, 2], "look_at": [0.4, 0.4, 0.2], "up": [0, 1, 1], "fov": 50},
               "fps": 24, "speed_min": 0.5, "speed_max": 4, "show_boundary": true}
  })");
  // Any of its values fits scene a's body too: inside a's container, whatever a's other keys.
  j["bodies"] = json::parse(R"([{"name": "ring", "position": [0.55, 0.5, 0.6], "rotation": [10, 20, 30],
    "scale": 0.5, "dynamic": false, "density": 800, "velocity": [0.1, 0, 0], "angular_velocity": [0, 0, 1],
    "friction": 0.3, "seed": 7}])");
  j["bodies"][0]["mesh"] = dfpbf::test::shipped_mesh("lifebuoy.obj");
  return j;
}

// The --set form of a declared path: "fluid_blocks[i].min" -> "fluid_blocks.0.min".
std::string set_form(std::string path) {
  for (std::size_t at; (at = path.find("[i]")) != std::string::npos;) path.replace(at, 3, ".0");
  return path;
}

json::json_pointer pointer_of(const std::string& path) {
  std::string p = set_form(path);
  std::replace(p.begin(), p.end(), '.', '/');
  return json::json_pointer("/" + p);
}

json printed(const dfpbf::Scene& s) { return json::parse(dfpbf::scene_to_json_text(s)); }

// Driven from the declarations: every key and section, set to scene b's value on scene a.
TEST(SceneOverrides, EveryDeclaredKeyTakesASet) {
  const json b = printed(parse(scene_b()));
  const json b_steps = {{"a3_period", 4}, {"a3_pulse_width", 20}};  // the other pulse form
  json a_steps = scene_a();
  a_steps["wind"]["pulse"] = {{"a3_period", 8}, {"a3_pulse_width", 150}};
  std::size_t tried = 0;
  for (const dfpbf::keys::KeyInfo* k : dfpbf::keys::all_keys()) {
    SCOPED_TRACE(k->path);
    const bool steps = k->group == "steps";
    const json value = steps ? b_steps.at(k->name()) : b.at(pointer_of(k->path));
    const std::string text = k->text ? value.get<std::string>() : value.dump();
    try {
      const json after = printed(parse(steps ? a_steps : scene_a(), {{set_form(k->path), text}}));
      EXPECT_EQ(after.at(pointer_of(k->path)), value);
    } catch (const SceneError& e) {
      ADD_FAILURE() << "--set " << set_form(k->path) << "=" << text << ": " << e.what();
    }
    ++tried;
  }
  EXPECT_GT(tried, 70u);
}

// Every key misspelled (its first two letters swapped) in --set is refused with the key meant.
TEST(SceneOverrides, EveryMisspelledKeySuggestsTheDeclaredOne) {
  for (const dfpbf::keys::KeyInfo* k : dfpbf::keys::all_keys()) {
    std::string name = k->name();
    if (name.size() < 2 || name[0] == name[1] || name.find('[') != std::string::npos) continue;
    std::swap(name[0], name[1]);
    std::string parent = set_form(k->path);
    parent = parent.substr(0, parent.size() - k->name().size());
    std::string meant = k->path;
    for (std::size_t at; (at = meant.find("[i]")) != std::string::npos;) meant.replace(at, 3, "[0]");
    expect_json_error(scene_a(), {"unknown key '" + parent + name + "' given with --set",
                                  "(did you mean '" + meant + "'?)"},
                      {{parent + name, "1"}});
  }
}

}  // namespace
