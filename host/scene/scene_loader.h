// Reads and validates scene files (docs/scenes.md). Every error names the file, the key and
// what was expected, and is thrown as SceneError before anything is written anywhere.
#pragma once

#include "scene/scene.h"

#include <stdexcept>
#include <string>
#include <vector>

namespace dfpbf {

class SceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One command-line override: a dotted key ("solver.omega", "time.dt") and a value written as
// JSON ("0.2", "true", "[0,0,-9.81]") or as a bare word taken as a string ("pbf").
struct SceneOverride {
  std::string key;
  std::string value;
};

// Parses "key=value"; throws SceneError when there is no '=' or the key is empty.
SceneOverride parse_override(const std::string& text);

// Reads the file, applies the overrides to its JSON (an override of a key the schema does not
// know is an error, like a misspelled key in the file), then validates and returns the scene.
Scene load_scene(const std::string& path, const std::vector<SceneOverride>& overrides = {});

// The same from a JSON text; `origin` stands for the file name in messages.
Scene parse_scene(const std::string& json_text, const std::string& origin,
                  const std::vector<SceneOverride>& overrides = {});

}  // namespace dfpbf
