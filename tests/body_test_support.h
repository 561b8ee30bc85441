// Scenes with rigid bodies for the tests: a box of water with one body made of a shipped mesh
// (scenes/meshes/), parsed as if it were a file in scenes/, so that "meshes/box.obj" resolves.
#pragma once

#include "scene/scene_loader.h"

#include <nlohmann/json.hpp>

#include <string>

namespace dfpbf::test {

inline std::string scenes_dir() { return std::string(DFPBF_SOURCE_DIR) + "/scenes"; }
inline std::string scene_origin_in_scenes() { return scenes_dir() + "/test_bodies.json"; }

// A pool `depth` deep in a box `size` on a side (height `height`), r, and one body.
inline nlohmann::json pool_with_body(double size, double height, double depth, double r, const nlohmann::json& body) {
  nlohmann::json j = nlohmann::json::parse(R"({
    "name": "bodies_test",
    "rest_density": 1000,
    "gravity": [0, 0, -9.81],
    "boundary": {"spacing": 1.0},
    "solver": {"method": "rdfpbf", "viscosity": 1e-3},
    "time": {"mode": "fixed", "dt": 0.005, "duration": 1.0}
  })");
  j["particle_radius"] = r;
  j["container"] = {{"min", {0, 0, 0}}, {"max", {size, size, height}}};
  j["fluid_blocks"] = nlohmann::json::array({{{"min", {0, 0, 0}}, {"max", {size, size, depth}}}});
  j["bodies"] = nlohmann::json::array({body});
  return j;
}

inline Scene parse_in_scenes(const nlohmann::json& j) { return parse_scene(j.dump(), scene_origin_in_scenes()); }

}  // namespace dfpbf::test
