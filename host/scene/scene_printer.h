// A scene written back as a scene file, and the key tables of docs/scenes.md, both from the key
// declarations (scene_keys.h).
#pragma once

#include "scene/scene.h"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace dfpbf {

// The whole scene as a scene file (docs/scenes.md), every default filled in, in file order, so
// that loading the text gives the same scene back (`dfpbf run SCENE --print-scene`). omega and
// epsilon are written as the numbers they resolved to, and a wind seeded from the clock with the
// seed it drew, which repeats the run. Two things have no value to write and are left out: the
// default camera (render.camera absent) and the pulse of a wind that blows every step.
nlohmann::ordered_json scene_to_json(const Scene& scene);
std::string scene_to_json_text(const Scene& scene);  // indented by 2, ending in a newline

// The sections with a key table in docs/scenes.md, in file order: "" (the top level),
// "container", "boundary", "fluid_blocks[i]", "wind", "wind.pulse", "solver", ...
std::vector<std::string> key_table_sections();
// A section's keys as a markdown table: key, type, default, allowed, meaning. Throws
// std::invalid_argument for a section that is not one of key_table_sections().
std::string key_table_markdown(const std::string& section);
// The table between the comment lines docs/scenes.md holds it in (`dfpbf keys` prints these),
// so that a test can check that the docs list every key as declared.
std::string key_table_block(const std::string& section);

}  // namespace dfpbf
