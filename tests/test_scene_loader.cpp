// Scene files (host/scene/scene_loader.h, docs/scenes.md): every bad input gives a message
// naming the file, the key and what was expected; the shipped scenes load and give the particle
// counts the docs and the paper state. --set overrides: test_scene_overrides.cpp; defaults, the
// printer and the key tables: test_scene_keys.cpp.
#include "scene/sampling.h"
#include "scene/scene.h"
#include "engine/method_registry.h"
#include "reference/reference_methods.h"
#include "scene/scene_loader.h"
#include "scene_test_support.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace {

using dfpbf::SceneError;
using dfpbf::SceneOverride;
using json = nlohmann::json;

// The file name, base scene and error checks every loader test uses (scene_test_support.h).
using namespace dfpbf::test::scene_file;

TEST(SceneEnums, NamesAndProperties) {
  EXPECT_STREQ(dfpbf::to_string(dfpbf::KernelKind::cubic), "cubic");
  EXPECT_STREQ(dfpbf::to_string(dfpbf::KernelKind::poly6_spiky), "poly6_spiky");
  EXPECT_STREQ(dfpbf::to_string(dfpbf::TimeStepMode::fixed), "fixed");
  EXPECT_STREQ(dfpbf::to_string(dfpbf::TimeStepMode::cfl), "cfl");
}

// The registry's defaults and solvers are the paper's (Table 2: the "r" methods relaxed with
// 0.1) and docs/physics.md's epsilon; the reference has a counterpart of every method with the
// same solvers.
TEST(MethodRegistry, DefaultsAndSolvers) {
  const dfpbf::MethodRegistry& m = dfpbf::builtin_methods();
  EXPECT_EQ(m.names(), (std::vector<std::string>{"pbf", "rpbf", "dfpbf", "rdfpbf", "pbf_equality", "dfsph"}));
  const auto omega = [&](const char* n) { return m.find(n)->defaults.omega; };
  const auto epsilon = [&](const char* n) { return m.find(n)->defaults.epsilon; };
  EXPECT_EQ(epsilon("pbf"), 1e-6);
  EXPECT_EQ(epsilon("rpbf"), 1e-6);
  EXPECT_EQ(epsilon("pbf_equality"), 0.5);
  EXPECT_EQ(epsilon("dfpbf"), 0.01);
  EXPECT_EQ(epsilon("rdfpbf"), 0.01);
  EXPECT_EQ(omega("pbf_equality"), 0.0);
  EXPECT_EQ(omega("pbf"), 0.0);
  EXPECT_EQ(omega("dfpbf"), 0.0);
  EXPECT_EQ(omega("rpbf"), 0.1);
  EXPECT_EQ(omega("rdfpbf"), 0.1);
  EXPECT_EQ(omega("dfsph"), 0.0);
  EXPECT_EQ(epsilon("dfsph"), 0.01);
  EXPECT_EQ(m.find("nope"), nullptr);
  for (const dfpbf::MethodEntry& e : m.entries()) {
    SCOPED_TRACE(e.name);
    const auto& r = dfpbf::reference::reference_method(e.name);
    EXPECT_EQ(e.velocity_solver, r.velocity_solver);
    EXPECT_EQ(r.equality, e.name == "pbf_equality");
    EXPECT_EQ(r.alpha_every_iteration, !e.velocity_solver);
    EXPECT_EQ(r.dfsph, e.name == "dfsph");
    EXPECT_EQ(e.rigid_bodies, e.name != "dfsph");
    EXPECT_FALSE(e.summary.empty());
  }
  EXPECT_THROW(dfpbf::reference::reference_method("nope"), std::invalid_argument);
  dfpbf::MethodRegistry copy = m;
  EXPECT_THROW(copy.add(m.entries()[0]), std::invalid_argument);
}

TEST(SceneLoader, ReadsEveryKey) {
  json j = base();
  j["solver"]["method"] = "pbf";
  j["solver"]["omega"] = 0.3;
  j["solver"]["kernel"] = "poly6_spiky";
  j["solver"]["scorr_k"] = 0.1;
  j["time"]["mode"] = "cfl";
  j["time"]["steps"] = 7;
  j["output"]["vtk_every"] = 10;
  j["gravity"] = {0, -1, -2};
  j["fluid_blocks"][0]["velocity"] = {1, 2, 3};
  j["boundary"]["spacing"] = 1.5;
  j["boundary"]["volume_scale"] = 0.7;
  j["boundary"]["clamp"] = false;
  const dfpbf::Scene s = parse(j);
  EXPECT_EQ(s.name, "x");
  EXPECT_EQ(s.description, "test scene");
  EXPECT_EQ(s.source_path, kOrigin);
  EXPECT_EQ(s.particle_radius, 0.025);
  EXPECT_EQ(s.rest_density, 1000.0);
  EXPECT_EQ(s.gravity, glm::dvec3(0, -1, -2));
  EXPECT_EQ(s.container.max, glm::dvec3(1, 1, 1));
  EXPECT_EQ(s.boundary_spacing, 1.5);
  EXPECT_FALSE(s.boundary_volume_calibrated);
  EXPECT_EQ(s.boundary_volume_scale, 0.7);
  EXPECT_FALSE(s.clamp_to_container);
  ASSERT_EQ(s.fluid_blocks.size(), 1u);
  EXPECT_EQ(s.fluid_blocks[0].box.max, glm::dvec3(0.5, 0.5, 0.5));
  EXPECT_EQ(s.fluid_blocks[0].velocity, glm::dvec3(1, 2, 3));
  EXPECT_EQ(s.solver.method, "pbf");
  EXPECT_EQ(s.solver.omega, 0.3);
  EXPECT_EQ(s.solver.density_error, 1e-4);
  EXPECT_EQ(s.solver.divergence_error, 1e-3);
  EXPECT_EQ(s.solver.min_density_iterations, 1);
  EXPECT_EQ(s.solver.max_density_iterations, 100);
  EXPECT_EQ(s.solver.min_velocity_iterations, 1);
  EXPECT_EQ(s.solver.max_velocity_iterations, 100);
  EXPECT_EQ(s.solver.epsilon, 1e-6);
  EXPECT_EQ(s.solver.kernel, dfpbf::KernelKind::poly6_spiky);
  EXPECT_EQ(s.solver.viscosity, 1e-3);
  EXPECT_EQ(s.solver.scorr_k, 0.1);
  EXPECT_EQ(s.solver.scorr_n, 4.0);
  EXPECT_EQ(s.solver.scorr_dq, 0.2);
  EXPECT_EQ(s.time.mode, dfpbf::TimeStepMode::cfl);
  EXPECT_EQ(s.time.dt, 0.005);
  EXPECT_EQ(s.time.cfl_factor, 1.0);
  EXPECT_EQ(s.time.dt_min, 1e-4);
  EXPECT_EQ(s.time.duration, 3.0);
  EXPECT_EQ(s.time.steps, 7);
  EXPECT_EQ(s.output.vtk_every, 10);
}

TEST(SceneLoader, DefaultsForOptionalKeys) {
  json j = base();
  for (const char* k : {"description", "rest_density", "gravity", "boundary", "output"}) j.erase(k);
  j["fluid_blocks"][0].erase("velocity");
  for (const char* k : {"cfl_factor", "dt_min", "duration", "steps"}) j["time"].erase(k);
  const dfpbf::Scene s = parse(j);
  EXPECT_EQ(s.description, "");
  EXPECT_EQ(s.rest_density, 1000.0);
  EXPECT_EQ(s.gravity, glm::dvec3(0, 0, -9.81));
  EXPECT_EQ(s.boundary_spacing, 1.28);
  EXPECT_TRUE(s.boundary_volume_calibrated);
  EXPECT_TRUE(s.clamp_to_container);
  EXPECT_EQ(s.fluid_blocks[0].velocity, glm::dvec3(0.0));
  EXPECT_EQ(s.time.cfl_factor, 1.0);
  EXPECT_EQ(s.time.dt_min, 1e-4);
  EXPECT_EQ(s.time.duration, 1.0);
  EXPECT_EQ(s.time.steps, 0);
  EXPECT_EQ(s.output.vtk_every, 0);
  // A dt below the default lower clamp makes the default clamp dt itself.
  j["time"]["dt"] = 5e-5;
  EXPECT_EQ(parse(j).time.dt_min, 5e-5);
}

TEST(SceneLoader, MissingKey) {
  json j = base();
  j["container"].erase("min");
  expect_json_error(j, {"missing key 'container.min'", "expected an array of 3 numbers"});
  j = base();
  j.erase("particle_radius");
  expect_json_error(j, {"missing key 'particle_radius'", "expected a positive number"});
  j = base();
  j.erase("time");
  expect_json_error(j, {"missing key 'time'", "expected an object"});
  j = base();
  j["time"].erase("dt");
  expect_json_error(j, {"missing key 'time.dt'", "expected a positive number"});
  j = base();
  j.erase("fluid_blocks");
  expect_json_error(j, {"missing key 'fluid_blocks'", "non-empty array"});
  j = base();
  j.erase("name");
  expect_json_error(j, {"missing key 'name'", "expected a non-empty name"});
}

// No solver key is required (docs/scenes.md): each left out takes the struct's default, or for
// omega and epsilon the method's own (the registry's).
TEST(SceneLoader, EverySolverKeyHasADefault) {
  const dfpbf::SolverSettings d;
  const dfpbf::MethodDefaults& m = dfpbf::builtin_methods().find("rdfpbf")->defaults;
  const std::map<std::string, std::function<bool(const dfpbf::SolverSettings&)>> is_default = {
      {"method", [&](const auto& s) { return s.method == d.method; }},
      {"omega", [&](const auto& s) { return s.omega == m.omega; }},
      {"density_error", [&](const auto& s) { return s.density_error == d.density_error; }},
      {"divergence_error", [&](const auto& s) { return s.divergence_error == d.divergence_error; }},
      {"min_density_iterations", [&](const auto& s) { return s.min_density_iterations == d.min_density_iterations; }},
      {"max_density_iterations", [&](const auto& s) { return s.max_density_iterations == d.max_density_iterations; }},
      {"min_velocity_iterations", [&](const auto& s) { return s.min_velocity_iterations == d.min_velocity_iterations; }},
      {"max_velocity_iterations", [&](const auto& s) { return s.max_velocity_iterations == d.max_velocity_iterations; }},
      {"epsilon", [&](const auto& s) { return s.epsilon == m.epsilon; }},
      {"kernel", [&](const auto& s) { return s.kernel == d.kernel; }},
      {"viscosity", [&](const auto& s) { return s.viscosity == d.viscosity; }},
      {"scorr_k", [&](const auto& s) { return s.scorr_k == d.scorr_k; }},
      {"scorr_n", [&](const auto& s) { return s.scorr_n == d.scorr_n; }},
      {"scorr_dq", [&](const auto& s) { return s.scorr_dq == d.scorr_dq; }}};
  for (const auto& [k, check] : is_default) {
    json j = base();
    j["solver"].erase(k);
    EXPECT_TRUE(check(parse(j).solver)) << k;
  }
  json j = base();
  j.erase("solver");
  EXPECT_TRUE(is_default.at("epsilon")(parse(j).solver));
}

TEST(SceneLoader, MisspelledKeySuggestsTheNearest) {
  json j = base();
  j["solver"]["omgea"] = j["solver"]["omega"];
  j["solver"].erase("omega");
  expect_json_error(j, {"scenes/x.json: unknown key 'solver.omgea' (did you mean 'solver.omega'?)"});

  j = base();
  j["particle_raduis"] = 0.025;
  j.erase("particle_radius");
  expect_json_error(j, {"unknown key 'particle_raduis'", "did you mean 'particle_radius'?"});

  j = base();
  j["fluid_blocks"][0]["veloctiy"] = {0, 0, 0};
  expect_json_error(j, {"unknown key 'fluid_blocks[0].veloctiy'", "did you mean 'fluid_blocks[0].velocity'?"});

  // A key put at the wrong level points to where it belongs.
  j = base();
  j["dt"] = 0.01;
  expect_json_error(j, {"unknown key 'dt'", "did you mean 'time.dt'?"});
  j = base();
  j["viscocity"] = 0.01;  // misspelled and misplaced
  expect_json_error(j, {"unknown key 'viscocity'", "did you mean 'solver.viscosity'?"});
}

TEST(SceneLoader, UnknownKeyWithoutCloseNameHasNoSuggestion) {
  json j = base();
  j["time"]["zzzzzzzz"] = 1;
  try {
    parse(j);
    FAIL() << "no error";
  } catch (const SceneError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("scenes/x.json: unknown key 'time.zzzzzzzz'"), std::string::npos) << msg;
    EXPECT_EQ(msg.find("did you mean"), std::string::npos) << msg;
  }
}

TEST(SceneLoader, WrongType) {
  json j = base();
  j["time"]["dt"] = "abc";
  expect_json_error(j, {"scenes/x.json: key 'time.dt': expected a positive number, got \"abc\""});
  j = base();
  j["gravity"] = {0, 0};
  expect_json_error(j, {"key 'gravity'", "expected an array of 3 numbers", "got [0,0]"});
  j = base();
  j["solver"] = 3;
  expect_json_error(j, {"key 'solver'", "expected an object", "got 3"});
  j = base();
  j["solver"]["omega"] = "fast";
  expect_json_error(j, {"key 'solver.omega'", "expected a number >= 0 or \"default\"", "got \"fast\""});
  j = base();
  j["solver"]["max_density_iterations"] = 1.5;
  expect_json_error(j, {"key 'solver.max_density_iterations'", "expected an integer", "got 1.5"});
  j = base();
  j["solver"]["min_velocity_iterations"] = true;
  expect_json_error(j, {"key 'solver.min_velocity_iterations'", "expected an integer >= 0", "got true"});
  for (const json& bad : {json("calib"), json(0), json(-1)}) {
    j = base();
    j["boundary"]["volume_scale"] = bad;
    expect_json_error(j, {"key 'boundary.volume_scale'", "expected a positive number or \"calibrated\"",
                          "got " + bad.dump()});
  }
  j = base();
  j["boundary"]["clamp"] = 1;
  expect_json_error(j, {"key 'boundary.clamp'", "expected true or false", "got 1"});
  // A whole number written as a float is that integer.
  j = base();
  j["solver"]["max_density_iterations"] = 50.0;
  EXPECT_EQ(parse(j).solver.max_density_iterations, 50);
}

TEST(SceneLoader, NonPositiveRadius) {
  for (double r : {0.0, -0.01}) {
    json j = base();
    j["particle_radius"] = r;
    expect_json_error(j, {"key 'particle_radius'", "expected a positive number", "got " + json(r).dump()});
  }
}

TEST(SceneLoader, NonPositiveDt) {
  for (double dt : {0.0, -0.005}) {
    json j = base();
    j["time"]["dt"] = dt;
    expect_json_error(j, {"key 'time.dt'", "expected a positive number", "got " + json(dt).dump()});
  }
  json j = base();
  j["time"]["dt_min"] = 0.01;  // above dt
  expect_json_error(j, {"key 'time.dt_min'", "<= time.dt (0.005)", "got 0.01"});
}

TEST(SceneLoader, RangesOfSolverValues) {
  json j = base();
  j["solver"]["scorr_dq"] = 1.0;
  expect_json_error(j, {"key 'solver.scorr_dq'", "expected a number in (0, 1)", "got 1.0"});
  j = base();
  j["solver"]["min_density_iterations"] = 5;
  j["solver"]["max_density_iterations"] = 3;
  expect_json_error(j, {"key 'solver.max_density_iterations'",
                        "expected an integer >= solver.min_density_iterations (5)", "got 3"});
  j = base();
  j["solver"]["min_density_iterations"] = 0;
  expect_json_error(j, {"key 'solver.min_density_iterations'", "expected an integer >= 1", "got 0"});
  j = base();
  j["solver"]["warm_start"] = 1.5;
  expect_json_error(j, {"key 'solver.warm_start'", "expected a number in [0, 1]", "got 1.5"});
  j = base();
  j["solver"]["warm_start"] = 0.5;
  EXPECT_EQ(parse(j).solver.warm_start, 0.5);
  EXPECT_EQ(parse(base()).solver.warm_start, 0.0) << "absent: the paper's solver";
  j = base();
  j["solver"]["warm_start_cap"] = -0.01;
  expect_json_error(j, {"key 'solver.warm_start_cap'", "expected a number >= 0", "got -0.01"});
  EXPECT_EQ(parse(base()).solver.warm_start_cap, 0.02) << "absent: a 2 % cap";
  j = base();
  j["solver"]["chebyshev_restart"] = "yes";
  expect_json_error(j, {"key 'solver.chebyshev_restart'", "expected true or false"});
  EXPECT_TRUE(parse(base()).solver.chebyshev_restart) << "absent: the restart on";
  j = base();
  j["solver"]["viscosity"] = -1;
  expect_json_error(j, {"key 'solver.viscosity'", "expected a number >= 0", "got -1"});
  j = base();
  j["solver"]["density_error"] = 0;
  expect_json_error(j, {"key 'solver.density_error'", "expected a positive number", "got 0"});
  j = base();
  j["solver"]["min_velocity_iterations"] = 0;
  j["solver"]["max_velocity_iterations"] = 0;  // no velocity iterations at all is allowed
  EXPECT_EQ(parse(j).solver.max_velocity_iterations, 0);
}

TEST(SceneLoader, UnknownMethod) {
  json j = base();
  j["solver"]["method"] = "rdfbpf";
  expect_json_error(j, {"key 'solver.method'", "expected one of pbf, rpbf, dfpbf, rdfpbf",
                        "got \"rdfbpf\"", "did you mean 'rdfpbf'?"});
  j = base();
  j["solver"]["kernel"] = "gauss";
  expect_json_error(j, {"key 'solver.kernel'", "expected one of cubic, poly6_spiky", "got \"gauss\""});
  j = base();
  j["time"]["mode"] = "adaptive";
  expect_json_error(j, {"key 'time.mode'", "expected one of fixed, cfl", "got \"adaptive\""});
}

TEST(SceneLoader, BlockOutsideContainer) {
  json j = base();
  j["fluid_blocks"][0]["max"] = {1.5, 0.5, 0.5};
  expect_json_error(j, {"key 'fluid_blocks[0]'", "expected a block inside the container [0, 0, 0]..[1, 1, 1]",
                        "got [0, 0, 0]..[1.5, 0.5, 0.5]"});
  j = base();
  j["fluid_blocks"][0]["min"] = {-0.1, 0, 0};
  expect_json_error(j, {"key 'fluid_blocks[0]'", "inside the container"});
  // Touching the walls, even filling the container, is allowed.
  j = base();
  j["fluid_blocks"][0]["max"] = {1, 1, 1};
  EXPECT_NO_THROW(parse(j));
}

TEST(SceneLoader, BadBoxes) {
  json j = base();
  j["container"]["max"] = {1, 0, 1};
  expect_json_error(j, {"key 'container.max'", "greater than container.min [0, 0, 0] on every axis"});
  j = base();
  j["fluid_blocks"][0]["max"] = {0.5, 0, 0.5};
  expect_json_error(j, {"key 'fluid_blocks[0].max'", "greater than fluid_blocks[0].min"});
  j = base();
  j["fluid_blocks"][0]["max"] = {0.5, 0.05, 0.5};  // one lattice spacing: no particle
  expect_json_error(j, {"key 'fluid_blocks[0]'", "at least one particle", "2r = 0.05"});
  j = base();
  j["fluid_blocks"] = json::array();
  expect_json_error(j, {"key 'fluid_blocks'", "expected a non-empty array", "got []"});
  j = base();
  j["fluid_blocks"].push_back({{"min", {0.4, 0.4, 0.4}}, {"max", {0.9, 0.9, 0.9}}});  // overlapping is fine
  EXPECT_EQ(parse(j).fluid_blocks.size(), 2u);
  j = base();
  j["fluid_blocks"].push_back({{"min", {0.5, 0, 0}}, {"max", {1, 1, 1}}});  // touching is fine
  EXPECT_EQ(parse(j).fluid_blocks.size(), 2u);
}

TEST(SceneLoader, NameMustBeAPlainFolderName) {
  for (const char* bad : {"", "../up", "a/b", ".hidden"}) {
    json j = base();
    j["name"] = bad;
    expect_json_error(j, {"key 'name'", "expected a non-empty name"});
  }
  json j = base();
  j["name"] = 7;
  expect_json_error(j, {"key 'name'", "got 7"});
}

TEST(SceneLoader, NotJsonGivesLineAndColumn) {
  const std::string text = "{\n  \"name\": \"x\",\n  \"particle_radius\": 0.025,,\n}\n";
  expect_error([&] { dfpbf::parse_scene(text, kOrigin); },
               {"scenes/x.json: not valid JSON at line 3, column 28", "syntax error"});
  expect_error([&] { dfpbf::parse_scene("", kOrigin); }, {"not valid JSON at line 1"});
  expect_error([&] { dfpbf::parse_scene("{\n\"a\": 1", kOrigin); }, {"not valid JSON at line 2"});
}

// Our line and column (computed from the error's byte offset) agree with nlohmann's own count.
TEST(SceneLoader, NotJsonPositionAgreesWithTheParser) {
  for (const std::string text : {"{\n  \"a\": [1, 2,\n\n   }", "{\"a\":\n", "\n\n  x", "{\"a\": 1}\n,"}) {
    std::string theirs;
    try {
      const json parsed = json::parse(text);
      (void)parsed;
    } catch (const json::parse_error& e) {
      theirs = e.what();
    }
    ASSERT_FALSE(theirs.empty()) << text;
    const std::size_t at = theirs.find("line ");
    const std::string position = theirs.substr(at, theirs.find(':', at) - at);  // "line L, column C"
    expect_error([&] { dfpbf::parse_scene(text, kOrigin); }, {"not valid JSON at " + position + ":"});
  }
  // A number too large for a double is not a syntax error, but still named as unreadable.
  expect_error([] { dfpbf::parse_scene("{\"particle_radius\": 1e999}", kOrigin); },
               {"scenes/x.json: not valid JSON", "1e999"});
}

TEST(SceneLoader, TopLevelMustBeAnObject) {
  expect_error([] { dfpbf::parse_scene("[1, 2]", kOrigin); },
               {"expected a JSON object at the top level", "got [1,2]"});
}

TEST(SceneLoader, DuplicateKey) {
  std::string text = base().dump(2);
  text.insert(text.find("\"time\""), "\"time\": {\"mode\": \"cfl\"},\n");
  expect_error([&] { dfpbf::parse_scene(text, kOrigin); }, {"key 'time' appears twice"});
  json j = base();
  std::string t2 = j.dump();
  t2.insert(t2.find("\"min\""), "\"min\": [0, 0, 0], ");  // the container's first key
  expect_error([&] { dfpbf::parse_scene(t2, kOrigin); }, {"key 'container.min' appears twice"});
}

TEST(SceneLoader, SeveralErrorsAtOnce) {
  json j = base();
  j["time"]["dt"] = -1;
  j["solver"]["kernel"] = "x";
  try {
    parse(j);
    FAIL() << "no error";
  } catch (const SceneError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("scenes/x.json: key 'time.dt'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("scenes/x.json: key 'solver.kernel'"), std::string::npos) << msg;
  }
}

TEST(SceneLoader, MissingFile) {
  const std::string path = "/nonexistent-dfpbf-dir/scene.json";
  expect_error([&] { dfpbf::load_scene(path); }, {path, "cannot open"}, path);
  expect_error([] { dfpbf::load_scene(DFPBF_SOURCE_DIR "/scenes"); }, {"is a directory"},
               DFPBF_SOURCE_DIR "/scenes");
}

TEST(SceneLoader, SourcePathIsThePathGiven) {
  const std::string path = DFPBF_SOURCE_DIR "/scenes/default.json";
  EXPECT_EQ(dfpbf::load_scene(path).source_path, path);
}

// The shipped scenes: each loads, and its particle counts are those docs/scenes.md lists.
TEST(SceneFiles, AllLoadWithTheirParticleCounts) {
  const std::map<std::string, std::size_t> fluid = {
      {"dam_break_19k", 19305}, {"dam_break_35k", 34749}, {"dam_break_58k", 57915},
      {"dam_break_73k", 73359}, {"dam_break_67k", 67081}, {"default", 5605}, {"small_dam_break", 8664},
      {"resting_column", 245},
      {"wind_block_none", 59616}, {"wind_block_x18_z05", 59616}, {"wind_block_x15_z8", 59616}, {"wind_block_x10", 59616},
      {"tall_dam_break_19k", 19305}, {"tall_dam_break_35k", 34749}, {"tall_dam_break_58k", 57915},
      {"tall_dam_break_73k", 73359}, {"tall_wind_block_x18_z05", 59616},
      // With rigid bodies: the fluid their meshes displace is removed (body_sampling.h).
      {"floating_cube", 4667}, {"lighthouse_no_wind", 44625}, {"lighthouse_wind_t5_pw1", 44625},
      {"lighthouse_wind_t6_pw075", 44625}, {"lifebuoy_no_wind", 45696}, {"lifebuoy_wind_x15_z8", 45696},
      {"lifebuoy_wind_x18_z05", 45696}, {"boat_in_wind", 27657}};
  const std::map<std::string, std::size_t> boundary = {
      {"dam_break_19k", 105846}, {"dam_break_35k", 105846}, {"dam_break_58k", 105846},
      {"dam_break_73k", 105846}, {"dam_break_67k", 138770}, {"default", 15090}, {"small_dam_break", 15492},
      {"resting_column", 1328},
      {"wind_block_none", 105968}, {"wind_block_x18_z05", 105968}, {"wind_block_x15_z8", 105968}, {"wind_block_x10", 105968},
      {"tall_dam_break_19k", 105846}, {"tall_dam_break_35k", 105846}, {"tall_dam_break_58k", 105846},
      {"tall_dam_break_73k", 105846}, {"tall_wind_block_x18_z05", 105968},
      // The container's, then the bodies' Poisson-disk samples.
      {"floating_cube", 8174}, {"lighthouse_no_wind", 70597}, {"lighthouse_wind_t5_pw1", 70597},
      {"lighthouse_wind_t6_pw075", 70597}, {"lifebuoy_no_wind", 41147}, {"lifebuoy_wind_x15_z8", 41147},
      {"lifebuoy_wind_x18_z05", 41147}, {"boat_in_wind", 28888}};
  // Of the boundary particles, each body's own.
  const std::map<std::string, std::size_t> body = {
      {"floating_cube", 420}, {"lighthouse_no_wind", 2037}, {"lighthouse_wind_t5_pw1", 2037},
      {"lighthouse_wind_t6_pw075", 2037}, {"lifebuoy_no_wind", 983}, {"lifebuoy_wind_x15_z8", 983},
      {"lifebuoy_wind_x18_z05", 983}, {"boat_in_wind", 1104}};
  std::size_t seen = 0;
  for (const auto& entry : std::filesystem::directory_iterator(DFPBF_SOURCE_DIR "/scenes")) {
    if (entry.path().extension() != ".json") continue;
    const std::string stem = entry.path().stem().string();
    SCOPED_TRACE(stem);
    ASSERT_TRUE(fluid.count(stem)) << "a new scene file: add its particle counts here and in docs/scenes.md";
    const dfpbf::Scene s = dfpbf::load_scene(entry.path().string());
    EXPECT_EQ(s.name, stem);
    const dfpbf::InitialState st = dfpbf::sample_scene(s);
    EXPECT_EQ(st.fluid_positions.size(), fluid.at(stem));
    EXPECT_EQ(st.fluid_velocities.size(), fluid.at(stem));
    EXPECT_EQ(st.boundary_positions.size(), boundary.at(stem));
    ASSERT_EQ(st.bodies.size(), body.count(stem));
    if (body.count(stem)) {
      EXPECT_EQ(st.bodies[0].count, body.at(stem));
    }
    // The settings every shipped scene shares (docs/scenes.md).
    EXPECT_EQ(s.solver.method, "rdfpbf");
    EXPECT_EQ(s.solver.omega, 0.1);
    EXPECT_EQ(s.time.mode, dfpbf::TimeStepMode::fixed);
    EXPECT_EQ(s.time.dt, 0.005);
    EXPECT_TRUE(s.boundary_volume_calibrated);
    EXPECT_TRUE(s.clamp_to_container);
    ++seen;
  }
  EXPECT_EQ(seen, fluid.size());
}

// docs/scenes.md: a boundary spacing of 1.28 r comes near the paper's 106.2k boundary particles.
TEST(SceneFiles, CoarserBoundaryNearThePapersCount) {
  const dfpbf::Scene s = dfpbf::load_scene(DFPBF_SOURCE_DIR "/scenes/dam_break_35k.json",
                                           {{"boundary.spacing", "1.28"}});
  EXPECT_EQ(dfpbf::sample_scene(s).boundary_positions.size(), 105846u);
}

// The paper writes sizes as x, y, z with y up; our z is up (docs/scenes.md). A paper size
// a x b x c is our a x c x b.
glm::dvec3 paper_size(double a, double b, double c) { return glm::dvec3(a, c, b); }

// Section 4.1: a 5L x W x 2L block "at the centre of the bottom" of a 6L x 3L x 4L box, L = 1 m.
TEST(SceneFiles, DamBreakBlocksSitAtTheCentreOfTheFloor) {
  const struct {
    const char* name;
    double w;
  } cases[] = {{"dam_break_19k", 0.3}, {"dam_break_35k", 0.5}, {"dam_break_58k", 0.8}, {"dam_break_73k", 1.0}};
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const dfpbf::Scene s = dfpbf::load_scene(std::string(DFPBF_SOURCE_DIR "/scenes/") + c.name + ".json");
    ASSERT_EQ(s.fluid_blocks.size(), 1u);
    const dfpbf::Box& b = s.fluid_blocks[0].box;
    EXPECT_NEAR(b.min.x + b.max.x, s.container.min.x + s.container.max.x, 1e-12);
    EXPECT_NEAR(b.min.y + b.max.y, s.container.min.y + s.container.max.y, 1e-12);
    EXPECT_EQ(b.min.z, s.container.min.z);
    const glm::dvec3 size = b.max - b.min, want = paper_size(5, c.w, 2);
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(size[a], want[a], 1e-12) << a;
    EXPECT_EQ(s.container.max - s.container.min, paper_size(6, 3, 4));
    EXPECT_EQ(s.particle_radius, 0.025);
  }
  // Figure 8: a 1.5L x 1.5L x 2L block in a 5L x 5L x 2L box, in its corner: a 1.5 m column.
  const dfpbf::Scene f8 = dfpbf::load_scene(DFPBF_SOURCE_DIR "/scenes/dam_break_67k.json");
  EXPECT_EQ(f8.container.max - f8.container.min, paper_size(5, 5, 2));
  EXPECT_EQ(f8.fluid_blocks[0].box.max - f8.fluid_blocks[0].box.min, paper_size(1.5, 1.5, 2));
  EXPECT_EQ(f8.fluid_blocks[0].box.min, f8.container.min);
  EXPECT_EQ(f8.particle_radius, 0.02);
}

}  // namespace
