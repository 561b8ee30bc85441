// The scene keys, each declared once (host/scene/scene_keys.h): a minimal scene takes every
// default (the struct's, and the method registry's omega and epsilon), a partial solver section
// loads, a default must meet the rules between keys, the printer writes every key and its text
// loads back as the same scene for every shipped scene, docs/scenes.md holds the key tables as
// `dfpbf keys` prints them, `dfpbf run --print-scene` prints and runs nothing, and a minimal
// scene runs.
#include "engine/method_registry.h"
#include "engine_test_support.h"
#include "process_test_support.h"
#include "scene/scene_keys.h"
#include "scene/scene_loader.h"
#include "scene/scene_printer.h"
#include "scene_test_support.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace fs = std::filesystem;

namespace {

using dfpbf::Scene;
using dfpbf::SceneOverride;
using json = nlohmann::json;

const char* const kOrigin = "scenes/m.json";

// The least a scene must say (docs/scenes.md): a name, r, the container, one block and dt.
json minimal() {
  return json::parse(R"({
    "name": "m", "particle_radius": 0.025,
    "container": {"min": [0, 0, 0], "max": [0.6, 0.3, 0.4]},
    "fluid_blocks": [{"min": [0, 0, 0], "max": [0.25, 0.3, 0.3]}],
    "time": {"dt": 0.005}
  })");
}

// A scene that names a wind with the steps pulse, a camera and a number for every word-or-number key.
json full() {
  json j = minimal();
  j["description"] = "every section";
  j["boundary"] = {{"spacing", 1.2}, {"volume_scale", 0.7}, {"clamp", false}};
  j["wind"] = json::parse(R"({"velocity": [-2, 1, 0], "amplitude": 1.5, "beta": 1.25, "seed": 3,
                              "noise_redraw": "pulse", "pulse": {"a3_period": 8, "a3_pulse_width": 150},
                              "acts_on": "surface", "surface_density_ratio": 0.8})");
  j["solver"] = {{"method", "pbf"}, {"omega", 0.25}, {"kernel", "poly6_spiky"}, {"warm_start", 0.5}};
  j["time"] = {{"mode", "cfl"}, {"dt", 0.004}, {"steps", 7}};
  j["render"] = json::parse(R"({"camera": {"position": [2, -2, 1], "look_at": [0.3, 0.15, 0.2], "fov": 50},
                                "speed_min": 0.5, "speed_max": 3, "show_boundary": true})");
  j["bodies"] = json::parse(R"([{"name": "crate", "position": [0.45, 0.15, 0.1], "rotation": [0, 0, 30],
                                 "scale": 0.1, "dynamic": true, "density": 600, "velocity": [0, 0, -0.5],
                                 "angular_velocity": [0, 0, 1], "friction": 0.25, "seed": 9}])");
  j["bodies"][0]["mesh"] = dfpbf::test::shipped_mesh("box.obj");
  return j;
}

Scene parse(const json& j, const std::vector<SceneOverride>& o = {}) {
  return dfpbf::test::parse_scene_json(j, kOrigin, o);
}

// Every member of the bodies but mesh_path, which is where the mesh was read from (the scene's
// folder and the mesh's name, as source_path is where the scene was).
void expect_same_bodies(const std::vector<dfpbf::RigidBodySettings>& a,
                        const std::vector<dfpbf::RigidBodySettings>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].name, b[i].name) << i;
    EXPECT_EQ(a[i].mesh, b[i].mesh) << i;
    EXPECT_EQ(a[i].position, b[i].position) << i;
    EXPECT_EQ(a[i].rotation, b[i].rotation) << i;
    EXPECT_EQ(a[i].scale, b[i].scale) << i;
    EXPECT_EQ(a[i].dynamic, b[i].dynamic) << i;
    EXPECT_EQ(a[i].density, b[i].density) << i;
    EXPECT_EQ(a[i].velocity, b[i].velocity) << i;
    EXPECT_EQ(a[i].angular_velocity, b[i].angular_velocity) << i;
    EXPECT_EQ(a[i].friction, b[i].friction) << i;
    EXPECT_EQ(a[i].seed, b[i].seed) << i;
  }
}

// Every member of the scene but source_path, which is where it was read from.
void expect_same_scene(const Scene& a, const Scene& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.description, b.description);
  EXPECT_EQ(a.particle_radius, b.particle_radius);
  EXPECT_EQ(a.rest_density, b.rest_density);
  EXPECT_EQ(a.gravity, b.gravity);
  EXPECT_EQ(a.container.min, b.container.min);
  EXPECT_EQ(a.container.max, b.container.max);
  EXPECT_EQ(a.boundary_spacing, b.boundary_spacing);
  EXPECT_EQ(a.boundary_volume_calibrated, b.boundary_volume_calibrated);
  EXPECT_EQ(a.boundary_volume_scale, b.boundary_volume_scale);
  EXPECT_EQ(a.clamp_to_container, b.clamp_to_container);
  ASSERT_EQ(a.fluid_blocks.size(), b.fluid_blocks.size());
  for (std::size_t i = 0; i < a.fluid_blocks.size(); ++i) {
    EXPECT_EQ(a.fluid_blocks[i].box.min, b.fluid_blocks[i].box.min) << i;
    EXPECT_EQ(a.fluid_blocks[i].box.max, b.fluid_blocks[i].box.max) << i;
    EXPECT_EQ(a.fluid_blocks[i].velocity, b.fluid_blocks[i].velocity) << i;
  }
  expect_same_bodies(a.bodies, b.bodies);
  const dfpbf::WindSettings &w = a.wind, &v = b.wind;
  EXPECT_EQ(w.enabled, v.enabled);
  EXPECT_EQ(w.velocity, v.velocity);
  EXPECT_EQ(w.amplitude, v.amplitude);
  EXPECT_EQ(w.noise_scale, v.noise_scale);
  EXPECT_EQ(w.seed, v.seed);
  EXPECT_EQ(w.seed_from_clock, v.seed_from_clock);
  EXPECT_EQ(w.noise_redraw, v.noise_redraw);
  EXPECT_EQ(w.beta, v.beta);
  EXPECT_EQ(w.air_density, v.air_density);
  EXPECT_EQ(w.reference_height, v.reference_height);
  EXPECT_EQ(w.roughness_length, v.roughness_length);
  EXPECT_EQ(w.bottom, v.bottom);
  EXPECT_EQ(w.pulse.form, v.pulse.form);
  EXPECT_EQ(w.pulse.period, v.pulse.period);
  EXPECT_EQ(w.pulse.width, v.pulse.width);
  EXPECT_EQ(w.pulse.a3_period, v.pulse.a3_period);
  EXPECT_EQ(w.pulse.a3_pulse_width, v.pulse.a3_pulse_width);
  EXPECT_EQ(w.acts_on, v.acts_on);
  EXPECT_EQ(w.surface_density_ratio, v.surface_density_ratio);
  const dfpbf::SolverSettings &s = a.solver, &t = b.solver;
  EXPECT_EQ(s.method, t.method);
  EXPECT_EQ(s.omega, t.omega);
  EXPECT_EQ(s.density_error, t.density_error);
  EXPECT_EQ(s.divergence_error, t.divergence_error);
  EXPECT_EQ(s.min_density_iterations, t.min_density_iterations);
  EXPECT_EQ(s.max_density_iterations, t.max_density_iterations);
  EXPECT_EQ(s.min_velocity_iterations, t.min_velocity_iterations);
  EXPECT_EQ(s.max_velocity_iterations, t.max_velocity_iterations);
  EXPECT_EQ(s.epsilon, t.epsilon);
  EXPECT_EQ(s.kernel, t.kernel);
  EXPECT_EQ(s.viscosity, t.viscosity);
  EXPECT_EQ(s.scorr_k, t.scorr_k);
  EXPECT_EQ(s.scorr_n, t.scorr_n);
  EXPECT_EQ(s.scorr_dq, t.scorr_dq);
  EXPECT_EQ(s.warm_start, t.warm_start);
  EXPECT_EQ(s.max_correction, t.max_correction);
  EXPECT_EQ(s.max_density_error, t.max_density_error);
  EXPECT_EQ(a.time.mode, b.time.mode);
  EXPECT_EQ(a.time.dt, b.time.dt);
  EXPECT_EQ(a.time.cfl_factor, b.time.cfl_factor);
  EXPECT_EQ(a.time.dt_min, b.time.dt_min);
  EXPECT_EQ(a.time.duration, b.time.duration);
  EXPECT_EQ(a.time.steps, b.time.steps);
  EXPECT_EQ(a.time.max_courant, b.time.max_courant);
  EXPECT_EQ(a.time.max_substeps, b.time.max_substeps);
  EXPECT_EQ(a.output.vtk_every, b.output.vtk_every);
  ASSERT_EQ(a.render.camera.has_value(), b.render.camera.has_value());
  if (a.render.camera) {
    EXPECT_EQ(a.render.camera->position, b.render.camera->position);
    EXPECT_EQ(a.render.camera->look_at, b.render.camera->look_at);
    EXPECT_EQ(a.render.camera->up, b.render.camera->up);
    EXPECT_EQ(a.render.camera->fov_deg, b.render.camera->fov_deg);
  }
  EXPECT_EQ(a.render.fps, b.render.fps);
  EXPECT_EQ(a.render.speed_min, b.render.speed_min);
  EXPECT_EQ(a.render.speed_max, b.render.speed_max);
  EXPECT_EQ(a.render.show_boundary, b.render.show_boundary);
}

// Prints the scene, loads the text and expects the same scene, and the same text again.
void expect_round_trip(const Scene& s) {
  const std::string text = dfpbf::scene_to_json_text(s);
  const Scene back = dfpbf::parse_scene(text, s.source_path);
  expect_same_scene(s, back);
  EXPECT_EQ(dfpbf::scene_to_json_text(back), text);
}

// "fluid_blocks[i].min" -> "/fluid_blocks/0/min"
json::json_pointer pointer_of(std::string path) {
  for (std::size_t at; (at = path.find("[i]")) != std::string::npos;) path.replace(at, 3, ".0");
  std::replace(path.begin(), path.end(), '.', '/');
  return json::json_pointer("/" + path);
}

TEST(SceneKeys, MinimalSceneTakesEveryDefault) {
  const Scene s = parse(minimal());
  // What the minimal scene says, on the struct's defaults; omega and epsilon are the method's.
  Scene want;
  want.name = "m";
  want.particle_radius = 0.025;
  want.container = dfpbf::Box{glm::dvec3(0.0), glm::dvec3(0.6, 0.3, 0.4)};
  want.fluid_blocks.push_back(
      dfpbf::FluidBlock{dfpbf::Box{glm::dvec3(0.0), glm::dvec3(0.25, 0.3, 0.3)}, glm::dvec3(0.0)});
  want.time.dt = 0.005;
  const dfpbf::MethodEntry* method = dfpbf::builtin_methods().find(want.solver.method);
  ASSERT_NE(method, nullptr);
  want.solver.omega = method->defaults.omega;
  want.solver.epsilon = method->defaults.epsilon;
  expect_same_scene(s, want);
  EXPECT_EQ(s.solver.method, "rdfpbf");
  EXPECT_EQ(s.solver.omega, 0.1);
  EXPECT_EQ(s.solver.epsilon, 0.01);
  EXPECT_EQ(s.time.mode, dfpbf::TimeStepMode::fixed);
  EXPECT_FALSE(s.wind.enabled);
  EXPECT_FALSE(s.render.camera.has_value());
}

TEST(SceneKeys, TheRequiredKeysAreTheGeometryAndTheStep) {
  std::vector<std::string> required;
  for (const dfpbf::keys::KeyInfo* k : dfpbf::keys::all_keys()) {
    if (k->need == dfpbf::keys::Need::required) required.push_back(k->path);
  }
  // Inside optional sections: a body needs its mesh, a camera its eye and target, a pulse its two values.
  EXPECT_EQ(required, (std::vector<std::string>{
                          "name", "particle_radius", "container", "container.min", "container.max", "fluid_blocks",
                          "fluid_blocks[i].min", "fluid_blocks[i].max", "bodies[i].mesh", "wind.pulse.period",
                          "wind.pulse.width",
                          "wind.pulse.a3_period", "wind.pulse.a3_pulse_width", "time", "time.dt",
                          "render.camera.position", "render.camera.look_at"}));
  const std::pair<const char*, const char*> left_out[] = {
      {"/name", "name"}, {"/particle_radius", "particle_radius"}, {"/container", "container"},
      {"/container/min", "container.min"}, {"/fluid_blocks", "fluid_blocks"},
      {"/fluid_blocks/0/max", "fluid_blocks[0].max"}, {"/time", "time"}, {"/time/dt", "time.dt"}};
  for (const auto& [pointer, key] : left_out) {
    json j = minimal();
    const json::json_pointer p(pointer);
    j[p.parent_pointer()].erase(p.back());
    dfpbf::test::expect_scene_error([&] { parse(j); }, {"scenes/m.json: missing key '" + std::string(key) + "'"},
                                    kOrigin);
  }
  json body = minimal();
  body["bodies"] = json::parse(R"([{"position": [0.3, 0.15, 0.1], "scale": 0.1}])");
  dfpbf::test::expect_scene_error([&] { parse(body); }, {"scenes/m.json: missing key 'bodies[0].mesh'"}, kOrigin);
  body["bodies"][0]["mesh"] = dfpbf::test::shipped_mesh("box.obj");
  EXPECT_EQ(parse(body).bodies.size(), 1u);
}

TEST(SceneKeys, PartialSolverSectionTakesTheRestFromTheDefaults) {
  const dfpbf::SolverSettings d;
  json j = minimal();
  j["solver"] = {{"method", "pbf"}, {"viscosity", 1e-3}};
  const Scene s = parse(j);
  EXPECT_EQ(s.solver.method, "pbf");
  EXPECT_EQ(s.solver.omega, dfpbf::builtin_methods().find("pbf")->defaults.omega);
  EXPECT_EQ(s.solver.epsilon, dfpbf::builtin_methods().find("pbf")->defaults.epsilon);
  EXPECT_EQ(s.solver.epsilon, 1e-6);
  EXPECT_EQ(s.solver.viscosity, 1e-3);
  EXPECT_EQ(s.solver.density_error, d.density_error);
  EXPECT_EQ(s.solver.max_density_iterations, d.max_density_iterations);
  EXPECT_EQ(s.solver.kernel, d.kernel);
  EXPECT_EQ(s.solver.max_correction, d.max_correction);
  j["solver"] = {{"omega", 0.3}};
  EXPECT_EQ(parse(j).solver.omega, 0.3);
  EXPECT_EQ(parse(j).solver.epsilon, 0.01);
  j["solver"] = json::object();
  expect_same_scene(parse(j), parse(minimal()));
  // A scene without a solver section takes the method's omega of the method --set names.
  EXPECT_EQ(parse(minimal(), {{"solver.method", "dfpbf"}}).solver.omega, 0.0);
  EXPECT_EQ(parse(minimal(), {{"solver.method", "pbf_equality"}}).solver.epsilon, 0.5);
  EXPECT_EQ(parse(minimal(), {{"solver.omega", "default"}}).solver.omega, 0.1);
}

// A default is held to the rules between keys like a value the file gives.
TEST(SceneKeys, ADefaultMeetsTheRulesBetweenKeys) {
  json j = minimal();
  j["solver"] = {{"min_density_iterations", 200}};
  dfpbf::test::expect_scene_error(
      [&] { parse(j); },
      {"scenes/m.json: key 'solver.max_density_iterations': expected an integer >= solver.min_density_iterations "
       "(200), got its default 100"},
      kOrigin);
  j["solver"] = {{"max_velocity_iterations", 0}};  // the default minimum is 1
  dfpbf::test::expect_scene_error([&] { parse(j); },
                                  {"key 'solver.max_velocity_iterations'", "solver.min_velocity_iterations (1)"},
                                  kOrigin);
  j["solver"] = {{"min_velocity_iterations", 0}, {"max_velocity_iterations", 0}};
  EXPECT_EQ(parse(j).solver.max_velocity_iterations, 0);
  j = minimal();
  j["time"]["dt"] = 5e-5;  // below the default lower clamp, which becomes dt
  EXPECT_EQ(parse(j).time.dt_min, 5e-5);
}

std::vector<std::string> shipped_scenes() {
  std::vector<std::string> out;
  for (const char* dir : {DFPBF_SOURCE_DIR "/scenes", DFPBF_SOURCE_DIR "/scenes/stress"}) {
    for (const auto& e : fs::directory_iterator(dir)) {
      if (e.path().extension() == ".json") out.push_back(e.path().string());
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(ScenePrinter, EveryShippedSceneLoadsBackAsTheSameScene) {
  const std::vector<std::string> paths = shipped_scenes();
  EXPECT_GE(paths.size(), 18u);
  for (const std::string& path : paths) {
    SCOPED_TRACE(path);
    expect_round_trip(dfpbf::load_scene(path));
  }
}

TEST(ScenePrinter, MinimalAndFullScenesLoadBackAsTheSame) {
  expect_round_trip(parse(minimal()));
  expect_round_trip(parse(full()));
  json seconds = full();
  seconds["wind"]["pulse"] = {{"period", 6}, {"width", 0.75}};
  expect_round_trip(parse(seconds));
  seconds["wind"].erase("pulse");  // blows every step
  expect_round_trip(parse(seconds));
  // A seed from the clock is written as the seed drawn, which repeats the run.
  seconds["wind"]["seed"] = "time";
  const Scene clock = parse(seconds);
  EXPECT_EQ(json::parse(dfpbf::scene_to_json_text(clock))["wind"]["seed"], clock.wind.seed);
}

TEST(ScenePrinter, WritesEveryDeclaredKey) {
  json seconds = full();
  seconds["wind"]["pulse"] = {{"period", 6}, {"width", 0.75}};
  const json a = json::parse(dfpbf::scene_to_json_text(parse(full())));
  const json b = json::parse(dfpbf::scene_to_json_text(parse(seconds)));
  for (const dfpbf::keys::KeyInfo* k : dfpbf::keys::all_keys()) {
    const json::json_pointer p = pointer_of(k->path);
    EXPECT_TRUE(a.contains(p) || b.contains(p)) << k->path;
  }
  // Only what the scene holds: no key outside the schema.
  std::vector<std::string> leaves;
  const std::function<void(const json&, const std::string&)> walk = [&](const json& j, const std::string& path) {
    if (j.is_object()) {
      for (auto it = j.begin(); it != j.end(); ++it) walk(it.value(), path + (path.empty() ? "" : ".") + it.key());
    } else if (j.is_array() && !j.empty() && j[0].is_object()) {
      walk(j[0], path + "[i]");
    } else {
      leaves.push_back(path);
    }
  };
  walk(a, "");
  std::set<std::string> declared;
  for (const dfpbf::keys::KeyInfo* k : dfpbf::keys::all_keys()) declared.insert(k->path);
  for (const std::string& leaf : leaves) EXPECT_TRUE(declared.count(leaf)) << leaf;
}

// docs/scenes.md's key tables are the ones `dfpbf keys` prints from the declarations.
TEST(SceneKeys, DocsListEveryKeyAsDeclared) {
  const std::string docs = dfpbf::test::read_file(DFPBF_SOURCE_DIR "/docs/scenes.md");
  const std::vector<std::string> sections = dfpbf::key_table_sections();
  EXPECT_EQ(sections.size(), 12u);
  for (const std::string& s : sections) {
    EXPECT_NE(docs.find(dfpbf::key_table_block(s)), std::string::npos)
        << "docs/scenes.md does not hold the table of '" << s << "' as declared: replace it with the output of "
        << "`dfpbf keys " << (s.empty() ? "top" : s) << "`";
  }
  EXPECT_THROW(dfpbf::key_table_markdown("nope"), std::invalid_argument);
}

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

TEST(CliPrintScene, PrintsTheFilledInSceneAndRunsNothing) {
  dfpbf::test::TempDir t;
  write(t / "m.json", minimal().dump(2));
  const dfpbf::test::ChildResult r = dfpbf::test::run_child(
      {DFPBF_BINARY, "run", t / "m.json", "--print-scene", "--set", "solver.method=dfpbf", "--steps", "7", "--out",
       t / "out"},
      60);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json printed = json::parse(r.out);
  // Every section filled in, but an optional array the scene leaves out ("bodies": none), which
  // the print leaves out too.
  for (const dfpbf::keys::SchemaNode& section : dfpbf::keys::schema().children) {
    const bool none = section.kind == dfpbf::keys::SchemaNode::array && section.info &&
                      section.info->need == dfpbf::keys::Need::optional;
    EXPECT_EQ(printed.contains(section.name), !none) << section.name;
  }
  EXPECT_EQ(printed["solver"]["method"], "dfpbf");
  EXPECT_EQ(printed["solver"]["omega"], 0.0);  // dfpbf's own, resolved after the override
  EXPECT_EQ(printed["time"]["steps"], 7);
  EXPECT_FALSE(fs::exists(t / "out")) << "--print-scene must not write anything";
  expect_same_scene(dfpbf::parse_scene(r.out, "printed"), parse(minimal(), {{"solver.method", "dfpbf"},
                                                                            {"time.steps", "7"}}));
  // A bad scene is refused as a run would refuse it.
  const dfpbf::test::ChildResult bad =
      dfpbf::test::run_child({DFPBF_BINARY, "run", t / "m.json", "--print-scene", "--set", "time.dt=-1"}, 60);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("key 'time.dt'"), std::string::npos) << bad.err;
  EXPECT_TRUE(bad.out.empty()) << bad.out;
}

// A body is printed with every key of bodies[i] filled in, its mesh as the scene names it: a
// relative name, read from the scene file's folder (not the working directory).
TEST(CliPrintScene, PrintsEveryKeyOfABody) {
  dfpbf::test::TempDir t;
  fs::create_directories(t / "meshes");
  fs::copy_file(dfpbf::test::shipped_mesh("box.obj"), t / "meshes/box.obj");
  json j = minimal();
  j["bodies"] = json::parse(R"([{"mesh": "meshes/box.obj", "position": [0.45, 0.15, 0.1], "scale": 0.1}])");
  write(t / "m.json", j.dump(2));
  const dfpbf::test::ChildResult r =
      dfpbf::test::run_child({DFPBF_BINARY, "run", t / "m.json", "--print-scene", "--set", "bodies.0.density=2000"}, 60);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json printed = json::parse(r.out);
  ASSERT_TRUE(printed.contains("bodies")) << r.out;
  ASSERT_EQ(printed["bodies"].size(), 1u);
  const json& body = printed["bodies"][0];
  const dfpbf::keys::SchemaNode* bodies = dfpbf::keys::find_child(dfpbf::keys::schema(), "bodies");
  ASSERT_NE(bodies, nullptr);
  ASSERT_EQ(bodies->children.size(), 1u);  // the element node
  for (const dfpbf::keys::SchemaNode& key : bodies->children[0].children) {
    EXPECT_TRUE(body.contains(key.name)) << key.name;
  }
  EXPECT_EQ(body.size(), bodies->children[0].children.size());
  EXPECT_EQ(body["mesh"], "meshes/box.obj");
  EXPECT_EQ(body["name"], "body1");  // the default: its 1-based place
  EXPECT_EQ(body["density"], 2000.0);
  const Scene back = dfpbf::parse_scene(r.out, t / "printed.json");
  EXPECT_EQ(back.bodies.at(0).mesh_path, t / "meshes/box.obj");
  expect_same_bodies(back.bodies, dfpbf::test::parse_scene_json(j, t / "m.json", {{"bodies.0.density", "2000"}}).bodies);
  // A mesh that is not beside the scene is refused, naming the body's key.
  fs::remove(t / "meshes/box.obj");
  const dfpbf::test::ChildResult gone = dfpbf::test::run_child({DFPBF_BINARY, "run", t / "m.json", "--print-scene"}, 60);
  EXPECT_EQ(gone.exit_code, 2);
  EXPECT_NE(gone.err.find("key 'bodies[0].mesh'"), std::string::npos) << gone.err;
  EXPECT_TRUE(gone.out.empty()) << gone.out;
}

TEST(CliPrintScene, KeysPrintsTheDocsTables) {
  const dfpbf::test::ChildResult all = dfpbf::test::run_child({DFPBF_BINARY, "keys"}, 60);
  ASSERT_EQ(all.exit_code, 0) << all.err;
  for (const std::string& s : dfpbf::key_table_sections()) {
    EXPECT_NE(all.out.find(dfpbf::key_table_block(s)), std::string::npos) << s;
  }
  const dfpbf::test::ChildResult one = dfpbf::test::run_child({DFPBF_BINARY, "keys", "solver"}, 60);
  EXPECT_EQ(one.out, dfpbf::key_table_block("solver"));
  EXPECT_EQ(dfpbf::test::run_child({DFPBF_BINARY, "keys", "nope"}, 60).exit_code, 2);
}

// The minimal scene is a scene to run, in the program and in the engine.
TEST(SceneKeys, MinimalSceneRunsAFewSteps) {
  dfpbf::test::TempDir t;
  write(t / "m.json", minimal().dump(2));
  const dfpbf::test::ChildResult r = dfpbf::test::run_child(
      {DFPBF_BINARY, "run", t / "m.json", "--steps", "3", "--no-frames", "--quiet", "--backend", "cpu", "--out",
       t / "out"},
      120, {"OMP_NUM_THREADS=2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream csv(dfpbf::test::read_file(t / "out/metrics.csv"));
  std::string line;
  int rows = -1;  // the header
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, 3);
  EXPECT_TRUE(fs::exists(t / "out/run.json"));

  dfpbf::Simulation sim = dfpbf::test::make_simulation(parse(minimal()));
  for (int i = 0; i < 3; ++i) {
    const dfpbf::StepReport step = sim.step();
    EXPECT_GE(step.density_iterations, 1);
    EXPECT_TRUE(std::isfinite(step.velocity_max));
    EXPECT_LT(step.density_max, 1.05);
  }
  EXPECT_EQ(sim.steps_done(), 3);
}

}  // namespace
