// --set overrides (scene_overrides.h): "solver.omega=0.2" parsed, and walked through the schema
// into the parsed scene file.
#include "scene/scene_overrides.h"

#include "scene/scene_diagnostics.h"
#include "scene/scene_keys.h"

#include <algorithm>
#include <cstdint>
#include <sstream>
#include <vector>

namespace dfpbf {

SceneOverride parse_override(const std::string& text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos) {
    throw SceneError("--set '" + text + "': expected KEY=VALUE, as in --set solver.omega=0.2");
  }
  SceneOverride o{text.substr(0, eq), text.substr(eq + 1)};
  if (o.key.empty()) {
    throw SceneError("--set '" + text + "': the key before '=' is empty (expected KEY=VALUE, as in "
                     "--set solver.omega=0.2)");
  }
  return o;
}

namespace loader {

namespace {

using keys::SchemaNode;

bool is_index(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// "fluid_blocks.0.velocity" -> "fluid_blocks[0].velocity", the form messages use for the file.
std::string file_form(const std::vector<std::string>& parts) {
  std::string p;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    p = is_index(parts[i]) && i > 0 ? p + "[" + parts[i] + "]" : join_key(p, parts[i]);
  }
  return p;
}

json override_value(const SceneOverride& o, bool text) {
  try {
    json v = json::parse(o.value);
    // For a string key (name, description) a value that happens to read as JSON, such as
    // --set name=123, is still meant as the text the user typed.
    if (text && !v.is_string()) return json(o.value);
    return v;
  } catch (const json::exception&) {
    return json(o.value);  // a bare word: pbf, cubic, default
  }
}

// The key's parts; an empty one ("time..dt", "time.") is an error.
std::vector<std::string> split_key(const SceneOverride& o, const std::string& origin, const std::string& where) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(o.key);
  while (std::getline(in, part, '.')) parts.push_back(part);
  if (!o.key.empty() && o.key.back() == '.') parts.push_back("");
  for (const std::string& p : parts) {
    if (p.empty()) throw SceneError(origin + ": key '" + o.key + "'" + where + " has an empty part");
  }
  return parts;
}

// Where the walk is: the JSON value and schema node reached, and the file form of the path.
struct Walk {
  json* cur;
  const SchemaNode* node;
  std::string path;
};

// One step into an object: the key must be one of the node's; a section the file leaves out is
// created.
const SchemaNode* into_object(Walk& w, const std::string& part, const std::string& dotted,
                              const std::string& origin, const std::string& where) {
  const SchemaNode* child = keys::find_child(*w.node, part);
  if (!child) {
    throw SceneError(origin + ": unknown key '" + dotted + "'" + where + suggestion(*w.node, w.path, part));
  }
  if (w.cur->is_null()) *w.cur = json::object();
  if (!w.cur->is_object()) {
    throw SceneError(origin + ": key '" + w.path + "'" + where + ": the scene's '" + w.path + "' is " +
                     shown(*w.cur) + ", not an object");
  }
  w.path = join_key(w.path, part);
  w.cur = &(*w.cur)[part];
  return child;
}

// One step into an array: the part must be the index of an element the file has.
const SchemaNode* into_array(Walk& w, const std::string& part, const std::string& dotted,
                             const std::string& origin, const std::string& where) {
  if (!is_index(part)) {
    throw SceneError(origin + ": unknown key '" + dotted + "'" + where + " ('" + w.path +
                     "' is an array: name an element by its index, as in " + w.path + ".0." +
                     w.node->children[0].children[0].name + ")");
  }
  // Nine digits at most: more could not name an element and would overflow stoul.
  const std::size_t k = part.size() > 9 ? SIZE_MAX : std::stoul(part);
  const std::size_t size = w.cur->is_array() ? w.cur->size() : 0;
  if (k >= size) {
    throw SceneError(origin + ": key '" + dotted + "'" + where + ": the scene's '" + w.path + "' has " +
                     std::to_string(size) + " element(s), so there is no element " + part);
  }
  w.path += "[" + part + "]";
  w.cur = &(*w.cur)[k];
  return &w.node->children[0];
}

}  // namespace

std::string apply_override(json& root, const SceneOverride& o, const std::string& origin) {
  const std::string where = " given with --set " + o.key + "=" + o.value;
  const std::vector<std::string> parts = split_key(o, origin, where);
  Walk w{&root, &keys::schema(), ""};
  std::string dotted;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    dotted += (i ? "." : "") + parts[i];
    const SchemaNode* child = nullptr;
    if (w.node->kind == SchemaNode::object) {
      child = into_object(w, parts[i], dotted, origin, where);
    } else if (w.node->kind == SchemaNode::array) {
      child = into_array(w, parts[i], dotted, origin, where);
    } else {
      throw SceneError(origin + ": unknown key '" + dotted + "'" + where + " ('" + w.path +
                       "' takes one whole value: --set " + w.path + "=VALUE)");
    }
    if (i + 1 == parts.size()) *w.cur = override_value(o, child->info && child->info->text);
    w.node = child;
  }
  return file_form(parts);
}

}  // namespace loader
}  // namespace dfpbf
