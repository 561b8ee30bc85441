// For the scene-file tests: parse a JSON scene as if read from a file, and expect a SceneError
// whose message starts with that file's name and holds every given part.
#pragma once

#include "scene/scene.h"
#include "scene/scene_loader.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <functional>
#include <string>
#include <vector>

namespace dfpbf::test {

// A valid scene with every solver key spelled out: the loader tests change one key at a time.
inline nlohmann::json full_scene_json() {
  return nlohmann::json::parse(R"({
    "name": "x",
    "description": "test scene",
    "particle_radius": 0.025,
    "rest_density": 1000,
    "gravity": [0, 0, -9.81],
    "container": {"min": [0, 0, 0], "max": [1, 1, 1]},
    "boundary": {"spacing": 1.0, "volume_scale": "calibrated", "clamp": true},
    "fluid_blocks": [{"min": [0, 0, 0], "max": [0.5, 0.5, 0.5], "velocity": [0, 0, 0]}],
    "solver": {
      "method": "rdfpbf", "omega": "default", "density_error": 1e-4, "divergence_error": 1e-3,
      "min_density_iterations": 1, "max_density_iterations": 100,
      "min_velocity_iterations": 1, "max_velocity_iterations": 100,
      "epsilon": 1e-6, "kernel": "cubic", "viscosity": 1e-3,
      "scorr_k": 0, "scorr_n": 4, "scorr_dq": 0.2
    },
    "time": {"mode": "fixed", "dt": 0.005, "cfl_factor": 1.0, "dt_min": 1e-4, "duration": 3.0, "steps": 0},
    "output": {"vtk_every": 0}
  })");
}

// A shipped mesh (scenes/meshes/, made by tools/make-meshes.py) by its absolute path, so that a
// body's "mesh" resolves whatever file name the scene is parsed as.
inline std::string shipped_mesh(const std::string& name) {
  return std::string(DFPBF_SOURCE_DIR) + "/scenes/meshes/" + name;
}

inline Scene parse_scene_json(const nlohmann::json& j, const std::string& origin,
                              const std::vector<SceneOverride>& overrides = {}) {
  return parse_scene(j.dump(2), origin, overrides);
}

// Runs `f`, expects a SceneError whose message starts with `origin` and holds every part.
inline void expect_scene_error(const std::function<void()>& f, const std::vector<std::string>& parts,
                               const std::string& origin) {
  try {
    f();
    ADD_FAILURE() << "no SceneError; expected one containing '" << parts.front() << "'";
  } catch (const SceneError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind(origin, 0), 0u) << "message does not start with " << origin << ": " << msg;
    for (const std::string& p : parts) {
      EXPECT_NE(msg.find(p), std::string::npos) << "missing '" << p << "' in: " << msg;
    }
  }
}

// The loader tests' shorthands: one file name, the full scene, and their errors.
namespace scene_file {

inline const char* const kOrigin = "scenes/x.json";

inline nlohmann::json base() { return full_scene_json(); }

inline Scene parse(const nlohmann::json& j, const std::vector<SceneOverride>& o = {}) {
  return parse_scene_json(j, kOrigin, o);
}

inline void expect_error(const std::function<void()>& f, const std::vector<std::string>& parts,
                         const std::string& origin = kOrigin) {
  expect_scene_error(f, parts, origin);
}

inline void expect_json_error(const nlohmann::json& j, const std::vector<std::string>& parts,
                              const std::vector<SceneOverride>& o = {}) {
  expect_error([&] { parse(j, o); }, parts);
}

}  // namespace scene_file

}  // namespace dfpbf::test
