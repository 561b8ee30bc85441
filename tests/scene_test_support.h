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

}  // namespace dfpbf::test
