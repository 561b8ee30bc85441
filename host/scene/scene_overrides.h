// --set overrides (docs/scenes.md, "Overrides"): a dotted key walked through the schema of the
// key declarations (scene_keys.h) into the parsed file, before anything is checked, so that the
// result is validated exactly like a file.
#pragma once

#include "scene/scene_loader.h"

#include <nlohmann/json.hpp>

#include <string>

namespace dfpbf::loader {

// An applied override: its key in file form ("fluid_blocks[0].min") and as the user wrote it
// ("fluid_blocks.0.min=[0,0,0]"), so that a message about that key can say where it came from.
struct AppliedOverride {
  std::string path;
  std::string text;
};

// Applies one override to the parsed file and returns the key in file form. A key the schema
// does not know, or one that walks into a value that is not an object or an array, is an error.
std::string apply_override(nlohmann::json& root, const SceneOverride& o, const std::string& origin);

}  // namespace dfpbf::loader
