// The scene loader's messages: values shown as the file wrote them, numbers as people read them,
// near misses for misspelled keys and words, unknown keys, JSON syntax errors with line and
// column, and every error of one load joined into one SceneError (docs/scenes.md, "What the
// loader checks").
#pragma once

#include "scene/scene_keys.h"
#include "scene/scene_loader.h"

#include <glm/vec3.hpp>
#include <nlohmann/json.hpp>

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace dfpbf::loader {

using json = nlohmann::json;

std::string fmt(double v);                                   // %.10g
std::string fmt(const glm::dvec3& v);                        // [x, y, z]
std::string fmt_box(const glm::dvec3& lo, const glm::dvec3& hi);  // [..]..[..]
// A value as the file wrote it (strings in quotes), cut short so that a message stays one line.
std::string shown(const json& v);
std::string shown(const nlohmann::ordered_json& v);
std::string list(const std::vector<std::string>& names);     // "a, b, c"
std::string join_key(const std::string& path, const std::string& key);  // "time" + "dt"
std::string lower(std::string s);

// Optimal-string-alignment distance: Levenshtein plus adjacent transpositions.
std::size_t edit_distance(const std::string& a, const std::string& b);
// The closest of `candidates` to `word`, if it is close enough to be a likely typo.
std::optional<std::string> nearest(const std::string& word, const std::vector<std::string>& candidates);

// " (did you mean 'solver.omega'?)" for an unknown key of `level` (at `level_path`), or "".
std::string suggestion(const keys::SchemaNode& level, const std::string& level_path, const std::string& key);

// Every key of `j` that `node` does not know, at every level, as one message each; `note` adds
// where an override put it.
void find_unknown_keys(const json& j, const keys::SchemaNode& node, const std::string& path,
                       const std::string& origin, const std::function<std::string(const std::string&)>& note,
                       std::vector<std::string>& errors);

// Every message of one load, joined into one SceneError (at most 20 shown).
[[noreturn]] void throw_all(const std::vector<std::string>& errors);

// Parses the text; a syntax error names its line and column, and a key given twice in one
// object is an error (nlohmann would keep the last of the two silently).
json parse_json(const std::string& text, const std::string& origin);

}  // namespace dfpbf::loader
