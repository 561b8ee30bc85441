// Scene files: parse, apply --set overrides, check every key against the schema, then read
// and validate the values (docs/scenes.md is the schema's prose). A scene either loads whole or
// fails with messages that each start with the file name and say which key and what was
// expected, so a user fixes a scene in one pass instead of finding out mid-run.
#include "scene/scene_loader.h"

#include "engine/method_registry.h"

#include "scene/sampling.h"
#include "scene/precision_bounds.h"
#include "scene/scene_size.h"
#include "scene/time_bounds.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cerrno>
#include <climits>
#include <cstdint>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <set>
#include <sstream>

namespace dfpbf {

namespace {

using json = nlohmann::json;

// ---------------------------------------------------------------------------------------------
// The schema's shape: which keys exist where. Values are checked by Reader below; this tree
// serves the unknown-key check and the walk of --set keys, which must agree with each other.

struct SchemaNode {
  enum Kind { leaf, object, array };
  std::string name;
  Kind kind = leaf;
  bool text = false;                 // a string-valued leaf: --set takes the raw text as is
  std::vector<SchemaNode> children;  // object: its keys; array: one element node named "[]"
};

SchemaNode leaf(const char* name) { return {name, SchemaNode::leaf, false, {}}; }
SchemaNode text_leaf(const char* name) { return {name, SchemaNode::leaf, true, {}}; }
SchemaNode object(const char* name, std::vector<SchemaNode> keys) {
  return {name, SchemaNode::object, false, std::move(keys)};
}
SchemaNode array_of(const char* name, std::vector<SchemaNode> element_keys) {
  return {name, SchemaNode::array, false, {object("[]", std::move(element_keys))}};
}

// Every one of these is required (docs/scenes.md), so that a scene names all its parameters.
const char* const kSolverKeys[] = {
    "method", "omega", "density_error", "divergence_error",
    "min_density_iterations", "max_density_iterations",
    "min_velocity_iterations", "max_velocity_iterations",
    "epsilon", "kernel", "viscosity", "scorr_k", "scorr_n", "scorr_dq"};

const SchemaNode& schema() {
  static const SchemaNode root = [] {
    std::vector<SchemaNode> solver;
    for (const char* k : kSolverKeys) solver.push_back(leaf(k));
    solver.push_back(leaf("warm_start"));  // optional: 0, the paper's solver, when absent
    solver.push_back(leaf("max_correction"));  // optional: 0.5 radii when absent
    solver.push_back(leaf("max_density_error"));  // optional: 0.03 when absent
    return object("", {
        text_leaf("name"),
        text_leaf("description"),
        leaf("particle_radius"),
        leaf("rest_density"),
        leaf("gravity"),
        object("container", {leaf("min"), leaf("max")}),
        object("boundary", {leaf("spacing"), leaf("volume_scale"), leaf("clamp")}),
        array_of("fluid_blocks", {leaf("min"), leaf("max"), leaf("velocity")}),
        object("wind", {leaf("enabled"), leaf("velocity"), leaf("amplitude"), leaf("noise_scale"), leaf("seed"),
                        leaf("noise_redraw"), leaf("beta"), leaf("air_density"), leaf("reference_height"),
                        leaf("roughness_length"), leaf("bottom"),
                        object("pulse", {leaf("period"), leaf("width"), leaf("a3_period"), leaf("a3_pulse_width")}),
                        leaf("acts_on"), leaf("surface_density_ratio")}),
        object("solver", std::move(solver)),
        object("time", {leaf("mode"), leaf("dt"), leaf("cfl_factor"), leaf("dt_min"),
                        leaf("duration"), leaf("steps"), leaf("max_courant"), leaf("max_substeps")}),
        object("output", {leaf("vtk_every")}),
        object("render", {object("camera", {leaf("position"), leaf("look_at"), leaf("up"), leaf("fov")}),
                          leaf("fps"), leaf("speed_min"), leaf("speed_max"), leaf("show_boundary")}),
    });
  }();
  return root;
}

const SchemaNode* find_child(const SchemaNode& node, const std::string& key) {
  for (const SchemaNode& c : node.children) {
    if (c.name == key) return &c;
  }
  return nullptr;
}

std::string join_key(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// Optimal-string-alignment distance: Levenshtein plus adjacent transpositions, so that
// "omgea" is one edit from "omega", as a person would count it.
std::size_t edit_distance(const std::string& a, const std::string& b) {
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    }
  }
  return d[n][m];
}

// The closest of `candidates` to `word`, if it is close enough to be a likely typo: within a
// third of the word's length (at least one edit, at most three), case ignored.
std::optional<std::string> nearest(const std::string& word, const std::vector<std::string>& candidates) {
  const std::size_t limit = std::max<std::size_t>(1, std::min<std::size_t>(3, word.size() / 3));
  std::optional<std::string> best;
  std::size_t best_d = limit + 1;
  for (const std::string& c : candidates) {
    const std::size_t d = edit_distance(lower(word), lower(c));
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best;
}

// Every key of the schema with its full path ("time.dt", "fluid_blocks[i].velocity").
void all_keys(const SchemaNode& node, const std::string& path,
              std::vector<std::pair<std::string, std::string>>& out) {
  for (const SchemaNode& c : node.children) {
    const std::string p = c.name == "[]" ? path + "[i]" : join_key(path, c.name);
    if (c.name != "[]") out.emplace_back(c.name, p);
    all_keys(c, p, out);
  }
}

// " (did you mean 'solver.omega'?)" for an unknown key of `level`, or "". A near miss among
// the level's own keys comes first; then the same name, or a near miss, elsewhere, for a key
// put at the wrong level ("dt" at the top level is "time.dt").
std::string suggestion(const SchemaNode& level, const std::string& level_path, const std::string& key) {
  std::vector<std::string> names;
  for (const SchemaNode& c : level.children) names.push_back(c.name);
  if (auto n = nearest(key, names)) return " (did you mean '" + join_key(level_path, *n) + "'?)";
  std::vector<std::pair<std::string, std::string>> keys;
  all_keys(schema(), "", keys);
  for (const auto& [name, path] : keys) {
    if (lower(name) == lower(key)) return " (did you mean '" + path + "'?)";
  }
  names.clear();
  for (const auto& k : keys) names.push_back(k.first);
  if (auto n = nearest(key, names)) {
    for (const auto& [name, path] : keys) {
      if (name == *n) return " (did you mean '" + path + "'?)";
    }
  }
  return "";
}

// ---------------------------------------------------------------------------------------------
// Formatting for messages.

std::string fmt(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

std::string fmt(const glm::dvec3& v) {
  return "[" + fmt(v.x) + ", " + fmt(v.y) + ", " + fmt(v.z) + "]";
}

std::string fmt_box(const glm::dvec3& lo, const glm::dvec3& hi) { return fmt(lo) + ".." + fmt(hi); }

// A value as the file wrote it (strings in quotes), cut short so a message stays one line.
std::string shown(const json& v) {
  std::string s = v.dump();
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

std::string list(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i) s += (i ? ", " : "") + names[i];
  return s;
}

// Every message of one load, joined into one SceneError. A cap keeps a badly broken file
// from printing hundreds of lines; the first ones are what a user fixes first anyway.
[[noreturn]] void throw_all(const std::vector<std::string>& errors) {
  constexpr std::size_t kShown = 20;
  std::string all;
  for (std::size_t i = 0; i < errors.size() && i < kShown; ++i) all += (i ? "\n" : "") + errors[i];
  if (errors.size() > kShown) {
    all += "\n(" + std::to_string(errors.size() - kShown) + " more errors not shown)";
  }
  throw SceneError(all);
}

// ---------------------------------------------------------------------------------------------
// Parsing, with duplicate keys found on the way: nlohmann keeps the last of two equal keys
// silently, which would let a scene say one thing and run another.

struct Frame {
  bool is_array = false;
  long index = -1;  // array: the element being read
  std::string key;  // object: the key being read
  std::set<std::string> keys;
};

std::string frame_path(const std::vector<Frame>& frames) {
  std::string p;
  for (const Frame& f : frames) {
    if (f.is_array) {
      p += "[" + std::to_string(f.index) + "]";
    } else {
      p = join_key(p, f.key);
    }
  }
  return p;
}

json parse_json(const std::string& text, const std::string& origin) {
  std::vector<Frame> frames;
  std::vector<std::string> errors;
  auto element = [&frames] {
    if (!frames.empty() && frames.back().is_array) ++frames.back().index;
  };
  json::parser_callback_t cb = [&](int, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
        element();
        frames.push_back(Frame{});
        break;
      case json::parse_event_t::array_start:
        element();
        frames.push_back(Frame{true, -1, {}, {}});
        break;
      case json::parse_event_t::key:
        frames.back().key = parsed.get<std::string>();
        if (!frames.back().keys.insert(frames.back().key).second) {
          errors.push_back(origin + ": key '" + frame_path(frames) +
                           "' appears twice (only one of the two would take effect)");
        }
        break;
      case json::parse_event_t::value:
        element();
        break;
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        frames.pop_back();
        break;
    }
    return true;
  };
  json j;
  try {
    j = json::parse(text, cb);
  } catch (const json::parse_error& e) {
    // Line and column from the byte count, the way nlohmann counts them: e.byte characters
    // were read, the last being the offending one (or the end of the text).
    const std::size_t read = e.byte;
    const std::size_t seen = std::min(read, text.size());
    std::size_t line = 1, line_start = 0;
    for (std::size_t i = 0; i < seen; ++i) {
      if (text[i] == '\n') {
        ++line;
        line_start = i + 1;
      }
    }
    const std::size_t column = read >= line_start ? read - line_start : 0;
    std::string detail = e.what();
    const std::size_t pe = detail.find("parse error");
    const std::size_t colon = detail.find(": ", pe == std::string::npos ? 0 : pe);
    if (colon != std::string::npos) detail = detail.substr(colon + 2);
    throw SceneError(origin + ": not valid JSON at line " + std::to_string(line) + ", column " +
                     std::to_string(column) + ": " + detail);
  } catch (const json::exception& e) {
    // Not a syntax error but still unreadable, as a number too large for a double (1e999).
    std::string detail = e.what();
    const std::size_t bracket = detail.find("] ");
    if (bracket != std::string::npos) detail = detail.substr(bracket + 2);
    throw SceneError(origin + ": not valid JSON: " + detail);
  }
  if (!errors.empty()) throw_all(errors);
  return j;
}

// ---------------------------------------------------------------------------------------------
// Overrides.

// An applied override: its key in file form ("fluid_blocks[0].min") and as the user wrote it.
struct Applied {
  std::string path;
  std::string text;
};

bool is_index(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// "fluid_blocks.0.velocity" -> "fluid_blocks[0].velocity", the form messages use for the file.
std::string file_form(const std::vector<std::string>& parts, std::size_t count) {
  std::string p;
  for (std::size_t i = 0; i < count; ++i) {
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

// Applies one override to the parsed file and returns the key in file form, for notes.
std::string apply_override(json& root, const SceneOverride& o, const std::string& origin) {
  const std::string where = " given with --set " + o.key + "=" + o.value;
  std::vector<std::string> parts;
  {
    std::string part;
    std::istringstream in(o.key);
    while (std::getline(in, part, '.')) parts.push_back(part);
    if (!o.key.empty() && o.key.back() == '.') parts.push_back("");
  }
  for (const std::string& p : parts) {
    if (p.empty()) throw SceneError(origin + ": key '" + o.key + "'" + where + " has an empty part");
  }
  json* cur = &root;
  const SchemaNode* node = &schema();
  std::string node_path;  // file form of the path walked so far
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::string& part = parts[i];
    const bool last = i + 1 == parts.size();
    const std::string dotted = [&] {
      std::string s;
      for (std::size_t k = 0; k <= i; ++k) s += (k ? "." : "") + parts[k];
      return s;
    }();
    const SchemaNode* child = nullptr;
    if (node->kind == SchemaNode::object) {
      child = find_child(*node, part);
      if (!child) {
        throw SceneError(origin + ": unknown key '" + dotted + "'" + where +
                         suggestion(*node, node_path, part));
      }
      if (cur->is_null()) *cur = json::object();  // a section the file leaves out
      if (!cur->is_object()) {
        throw SceneError(origin + ": key '" + node_path + "'" + where + ": the scene's '" +
                         node_path + "' is " + shown(*cur) + ", not an object");
      }
      node_path = join_key(node_path, part);
      cur = &(*cur)[part];
    } else if (node->kind == SchemaNode::array) {
      if (!is_index(part)) {
        throw SceneError(origin + ": unknown key '" + dotted + "'" + where + " ('" + node_path +
                         "' is an array: name an element by its index, as in " + node_path +
                         ".0." + node->children[0].children[0].name + ")");
      }
      // Nine digits at most: more could not name an element and would overflow stoul.
      const std::size_t k = part.size() > 9 ? SIZE_MAX : std::stoul(part);
      const std::size_t size = cur->is_array() ? cur->size() : 0;
      if (k >= size) {
        throw SceneError(origin + ": key '" + dotted + "'" + where + ": the scene's '" + node_path +
                         "' has " + std::to_string(size) + " element(s), so there is no element " +
                         part);
      }
      child = &node->children[0];
      node_path += "[" + part + "]";
      cur = &(*cur)[k];
    } else {
      throw SceneError(origin + ": unknown key '" + dotted + "'" + where + " ('" + node_path +
                       "' takes one whole value: --set " + node_path + "=VALUE)");
    }
    if (last) *cur = override_value(o, child->text);
    node = child;
  }
  return file_form(parts, parts.size());
}

// ---------------------------------------------------------------------------------------------
// Unknown keys, everywhere in the tree. Values of the wrong kind (a number where an object
// belongs) are left to Reader, which reports them with the expectation.

void check_keys(const json& j, const SchemaNode& node, const std::string& path,
                const std::string& origin, const std::function<std::string(const std::string&)>& note,
                std::vector<std::string>& errors) {
  if (node.kind == SchemaNode::object && j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      const SchemaNode* child = find_child(node, it.key());
      const std::string p = join_key(path, it.key());
      if (!child) {
        errors.push_back(origin + ": unknown key '" + p + "'" + suggestion(node, path, it.key()) + note(p));
      } else {
        check_keys(it.value(), *child, p, origin, note, errors);
      }
    }
  } else if (node.kind == SchemaNode::array && j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) {
      check_keys(j[i], node.children[0], path + "[" + std::to_string(i) + "]", origin, note, errors);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Values.

struct Rule {
  std::string expect;  // "a positive number": what the message says was expected
  std::function<bool(double)> ok;
};

Rule positive() { return {"a positive number", [](double x) { return x > 0.0; }}; }
Rule non_negative() { return {"a number >= 0", [](double x) { return x >= 0.0; }}; }

class Reader {
 public:
  Reader(std::string origin, std::vector<Applied> overridden)
      : origin_(std::move(origin)), overridden_(std::move(overridden)) {}

  std::vector<std::string>& errors() { return errors_; }

  // " (the value came from --set ...)" when an override touched this key or one around it.
  std::string note(const std::string& path) const {
    for (const Applied& o : overridden_) {
      if (related(path, o.path) || related(o.path, path)) return " (the value came from --set " + o.text + ")";
    }
    return "";
  }

  void fail(const std::string& path, const std::string& expect, const json& got) {
    errors_.push_back(origin_ + ": key '" + path + "': expected " + expect + ", got " + shown(got) +
                      note(path));
  }
  void fail_text(const std::string& path, const std::string& text) {
    errors_.push_back(origin_ + ": key '" + path + "': " + text + note(path));
  }
  void missing(const std::string& path, const std::string& expect) {
    errors_.push_back(origin_ + ": missing key '" + path + "' (expected " + expect + ")");
  }
  void fail_top(const std::string& text) { errors_.push_back(origin_ + ": " + text); }

  static const json* member(const json& obj, const char* key) {
    auto it = obj.find(key);
    return it == obj.end() ? nullptr : &*it;
  }

  // A section: nullptr when absent (after reporting it if required) or not an object.
  const json* section(const json& obj, const std::string& path, const char* key, bool required,
                      const std::string& expect) {
    const json* v = member(obj, key);
    const std::string p = join_key(path, key);
    if (!v) {
      if (required) missing(p, expect);
      return nullptr;
    }
    if (!v->is_object()) {
      fail(p, expect, *v);
      return nullptr;
    }
    return v;
  }

  // A number meeting `rule`; `def` when absent (nullopt means the key is required).
  std::optional<double> number(const json& obj, const std::string& path, const char* key,
                               const Rule& rule, std::optional<double> def = std::nullopt) {
    const json* v = member(obj, key);
    const std::string p = join_key(path, key);
    if (!v) {
      if (!def) missing(p, rule.expect);
      return def;
    }
    // JSON has no infinity, but an overflowing literal (1e999) reads as one.
    if (!v->is_number() || !std::isfinite(v->get<double>()) || !rule.ok(v->get<double>())) {
      fail(p, rule.expect, *v);
      return std::nullopt;
    }
    return v->get<double>();
  }

  // An integer >= lo. A float with an integral value (100.0) counts: it is the same number.
  std::optional<int> integer(const json& obj, const std::string& path, const char* key, int lo,
                             std::optional<int> def = std::nullopt, std::string expect = "") {
    if (expect.empty()) expect = "an integer >= " + std::to_string(lo);
    const json* v = member(obj, key);
    const std::string p = join_key(path, key);
    if (!v) {
      if (!def) missing(p, expect);
      return def;
    }
    std::optional<long long> n;
    if (v->is_number_unsigned()) {
      if (v->get<unsigned long long>() <= static_cast<unsigned long long>(INT_MAX)) {
        n = static_cast<long long>(v->get<unsigned long long>());
      }
    } else if (v->is_number_integer()) {
      n = v->get<long long>();
    } else if (v->is_number_float()) {
      const double d = v->get<double>();
      if (std::isfinite(d) && d == std::floor(d) && std::fabs(d) <= INT_MAX) n = static_cast<long long>(d);
    }
    if (!n || *n < lo || *n > INT_MAX) {
      fail(p, expect, *v);
      return std::nullopt;
    }
    return static_cast<int>(*n);
  }

  std::optional<glm::dvec3> vec3(const json& obj, const std::string& path, const char* key,
                                 std::optional<glm::dvec3> def = std::nullopt) {
    static const std::string expect = "an array of 3 numbers [x, y, z]";
    const json* v = member(obj, key);
    const std::string p = join_key(path, key);
    if (!v) {
      if (!def) missing(p, expect);
      return def;
    }
    bool ok = v->is_array() && v->size() == 3;
    glm::dvec3 out(0.0);
    for (std::size_t i = 0; ok && i < 3; ++i) {
      ok = (*v)[i].is_number() && std::isfinite((*v)[i].get<double>());
      if (ok) out[static_cast<int>(i)] = (*v)[i].get<double>();
    }
    if (!ok) {
      fail(p, expect, *v);
      return std::nullopt;
    }
    return out;
  }

  // One of `names`, returned as its index; a near miss gets a suggestion.
  std::optional<int> choice(const json& obj, const std::string& path, const char* key,
                            const std::vector<std::string>& names) {
    const std::string expect = "one of " + list(names);
    const json* v = member(obj, key);
    const std::string p = join_key(path, key);
    if (!v) {
      missing(p, expect);
      return std::nullopt;
    }
    if (v->is_string()) {
      const std::string s = v->get<std::string>();
      for (std::size_t i = 0; i < names.size(); ++i) {
        if (names[i] == s) return static_cast<int>(i);
      }
      if (auto n = nearest(s, names)) {
        fail(p, expect, *v);
        errors_.back() += " (did you mean '" + *n + "'?)";
        return std::nullopt;
      }
    }
    fail(p, expect, *v);
    return std::nullopt;
  }

  std::optional<bool> boolean(const json& obj, const std::string& path, const char* key,
                              std::optional<bool> def = std::nullopt) {
    const json* v = member(obj, key);
    const std::string p = join_key(path, key);
    if (!v) {
      if (!def) missing(p, "true or false");
      return def;
    }
    if (!v->is_boolean()) {
      fail(p, "true or false", *v);
      return std::nullopt;
    }
    return v->get<bool>();
  }

  std::optional<std::string> string(const json& obj, const std::string& path, const char* key,
                                    std::optional<std::string> def = std::nullopt) {
    const json* v = member(obj, key);
    const std::string p = join_key(path, key);
    if (!v) {
      if (!def) missing(p, "a string");
      return def;
    }
    if (!v->is_string()) {
      fail(p, "a string", *v);
      return std::nullopt;
    }
    return v->get<std::string>();
  }

 private:
  // Whether `inner` is `outer` or lies inside it ("time.dt" in "time", "fluid_blocks[0].min"
  // in "fluid_blocks").
  static bool related(const std::string& inner, const std::string& outer) {
    if (inner.compare(0, outer.size(), outer) != 0) return false;
    return inner.size() == outer.size() || inner[outer.size()] == '.' || inner[outer.size()] == '[';
  }

  std::string origin_;
  std::vector<Applied> overridden_;
  std::vector<std::string> errors_;
};

std::vector<std::string> names_of(std::initializer_list<const char*> v) {
  return std::vector<std::string>(v.begin(), v.end());
}

// The scene name names the output folder (out/<name>/), so it must be one plain path part.
bool plain_name(const std::string& s) {
  if (s.empty() || s[0] == '.') return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
  });
}

void read_solver(Reader& rd, const json& s, SolverSettings& out) {
  const std::string p = "solver";
  const std::vector<std::string> method_names = builtin_methods().names();
  const auto method = rd.choice(s, p, "method", method_names);
  if (method) out.method = method_names[static_cast<std::size_t>(*method)];
  const auto default_omega = [](const std::string& m) { return builtin_methods().find(m)->defaults.omega; };
  const auto default_epsilon = [](const std::string& m) { return builtin_methods().find(m)->defaults.epsilon; };

  // omega and epsilon: a number, or "default" for the method's own value, resolved here, after
  // the overrides, so that --set solver.method=dfpbf on a scene with "default" gives omega 0.
  const auto number_or_default = [&](const char* key, const std::string& expect, const auto& fallback,
                                     double& target) {
    const std::string path = p + "." + key;
    const json* w = Reader::member(s, key);
    if (!w) {
      rd.missing(path, expect);
    } else if (w->is_string() && w->get<std::string>() == "default") {
      if (method) target = fallback(out.method);
    } else if (w->is_number() && std::isfinite(w->get<double>()) && w->get<double>() >= 0.0) {
      target = w->get<double>();
    } else {
      rd.fail(path, expect, *w);
    }
  };
  number_or_default("omega", "a number >= 0 or \"default\"", default_omega, out.omega);

  if (auto v = rd.number(s, p, "density_error", positive())) out.density_error = *v;
  if (auto v = rd.number(s, p, "divergence_error", positive())) out.divergence_error = *v;

  const auto min_d = rd.integer(s, p, "min_density_iterations", 1);
  if (min_d) out.min_density_iterations = *min_d;
  const int lo_d = min_d.value_or(1);
  const std::string max_d_expect =
      min_d ? "an integer >= solver.min_density_iterations (" + std::to_string(*min_d) + ")"
            : "an integer >= solver.min_density_iterations";
  if (auto v = rd.integer(s, p, "max_density_iterations", lo_d, std::nullopt, max_d_expect)) {
    out.max_density_iterations = *v;
  }

  const auto min_v = rd.integer(s, p, "min_velocity_iterations", 0);
  if (min_v) out.min_velocity_iterations = *min_v;
  const int lo_v = min_v.value_or(0);
  const std::string max_v_expect =
      min_v ? "an integer >= solver.min_velocity_iterations (" + std::to_string(*min_v) + ")"
            : "an integer >= solver.min_velocity_iterations";
  if (auto v = rd.integer(s, p, "max_velocity_iterations", lo_v, std::nullopt, max_v_expect)) {
    out.max_velocity_iterations = *v;
  }

  number_or_default("epsilon", "a number >= 0 (in units of D0) or \"default\"", default_epsilon, out.epsilon);
  if (auto v = rd.choice(s, p, "kernel", names_of({"cubic", "poly6_spiky"}))) {
    out.kernel = static_cast<KernelKind>(*v);
  }
  if (auto v = rd.number(s, p, "viscosity", non_negative())) out.viscosity = *v;
  if (auto v = rd.number(s, p, "scorr_k", non_negative())) out.scorr_k = *v;
  if (auto v = rd.number(s, p, "scorr_n", positive())) out.scorr_n = *v;
  const Rule unit{"a number in (0, 1)", [](double x) { return x > 0.0 && x < 1.0; }};
  if (auto v = rd.number(s, p, "scorr_dq", unit)) out.scorr_dq = *v;
  const Rule share{"a number in [0, 1]", [](double x) { return x >= 0.0 && x <= 1.0; }};
  if (auto v = rd.number(s, p, "warm_start", share, 0.0)) out.warm_start = *v;
  if (auto v = rd.number(s, p, "max_correction", non_negative(), 0.5)) out.max_correction = *v;
  if (auto v = rd.number(s, p, "max_density_error", non_negative(), 0.03)) out.max_density_error = *v;
}

// ---------------------------------------------------------------------------------------------
// The wind section (docs/scenes.md, "wind"). With the wind off only the keys present are
// checked, so that --set wind.enabled=false turns the wind off in any scene, and creates a valid
// section where there was none.

// Milliseconds of the system clock, as the paper seeds its noise, kept to 31 bits so that the
// seed reads back as a scene number (--set wind.seed=N repeats the run).
uint32_t millisecond_clock_seed() {
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(
      std::chrono::system_clock::now().time_since_epoch()).count();
  return static_cast<uint32_t>(static_cast<unsigned long long>(ms) % 2147483648ull);
}

void read_wind_pulse(Reader& rd, const json& pj, WindPulse& out) {
  const std::string p = "wind.pulse";
  const bool seconds = Reader::member(pj, "period") || Reader::member(pj, "width");
  const bool steps = Reader::member(pj, "a3_period") || Reader::member(pj, "a3_pulse_width");
  if (seconds && steps) {
    rd.fail_text(p, "expected either period and width (seconds) or a3_period and a3_pulse_width (Algorithm A3's "
                    "steps), got both forms");
  } else if (steps) {
    const auto period = rd.integer(pj, p, "a3_period", 1, std::nullopt,
                                   "an integer >= 1 (pulse widths in one period, Algorithm A3's period)");
    const auto width = rd.integer(pj, p, "a3_pulse_width", 1, std::nullopt,
                                  "an integer >= 1 (steps of wind in each period, Algorithm A3's pulse_width)");
    if (period && width) out = WindPulse{WindPulseForm::steps, 0.0, 0.0, *period, *width};
  } else if (seconds) {
    const auto period = rd.number(pj, p, "period", positive());
    const auto width = rd.number(pj, p, "width", positive());
    if (period && width) {
      if (*width > *period) {
        rd.fail(p + ".width", "a positive number <= wind.pulse.period (" + fmt(*period) +
                                  "): a pulse cannot be longer than its period",
                pj.at("width"));
      } else {
        out = WindPulse{WindPulseForm::seconds, *period, *width, 0, 0};
      }
    }
  } else {
    rd.fail(p, "{\"period\": s, \"width\": s} or {\"a3_period\": n, \"a3_pulse_width\": steps}", pj);
  }
}

// floor_z: the container's floor, the default bottom (nullopt when the container is broken).
void read_wind(Reader& rd, const json& w, std::optional<double> floor_z, WindSettings& out) {
  const std::string p = "wind";
  if (auto v = rd.boolean(w, p, "enabled", true)) out.enabled = *v;
  const bool on = out.enabled;
  // Keys a blowing wind must name; with the wind off they may be left out.
  const auto needed = [on](double off_value) { return on ? std::nullopt : std::optional<double>(off_value); };
  if (auto v = rd.vec3(w, p, "velocity", on ? std::nullopt : std::optional<glm::dvec3>(glm::dvec3(0.0)))) {
    out.velocity = *v;
  }
  if (auto v = rd.number(w, p, "amplitude", non_negative(), needed(0.0))) out.amplitude = *v;
  if (auto v = rd.number(w, p, "beta", non_negative(), needed(1.0))) out.beta = *v;
  if (auto v = rd.number(w, p, "noise_scale", positive(), 1.0)) out.noise_scale = *v;

  const std::string seed_expect = "an integer from 0 to 2147483647, or \"time\" (the millisecond clock)";
  if (const json* s = Reader::member(w, "seed")) {
    if (s->is_string() && s->get<std::string>() == "time") {
      out.seed = millisecond_clock_seed();
      out.seed_from_clock = true;
    } else if (auto v = rd.integer(w, p, "seed", 0, std::nullopt, seed_expect)) {
      out.seed = static_cast<uint32_t>(*v);
    }
  } else if (on) {
    rd.missing("wind.seed", seed_expect);
  }

  if (Reader::member(w, "noise_redraw")) {
    if (auto v = rd.choice(w, p, "noise_redraw", names_of({"step", "pulse", "never"}))) {
      out.noise_redraw = static_cast<WindNoiseRedraw>(*v);
    }
  }
  if (auto v = rd.number(w, p, "air_density", positive(), 1.293)) out.air_density = *v;
  if (auto v = rd.number(w, p, "reference_height", positive(), 10.0)) out.reference_height = *v;
  if (auto v = rd.number(w, p, "roughness_length", positive(), 0.01)) out.roughness_length = *v;
  const Rule any{"a number", [](double) { return true; }};
  if (auto v = rd.number(w, p, "bottom", any, floor_z.value_or(0.0))) out.bottom = *v;
  if (const json* pj = rd.section(w, p, "pulse", false,
                                  "an object {\"period\": s, \"width\": s} or {\"a3_period\": n, "
                                  "\"a3_pulse_width\": steps}")) {
    read_wind_pulse(rd, *pj, out.pulse);
  }
  if (Reader::member(w, "acts_on")) {
    if (auto v = rd.choice(w, p, "acts_on", names_of({"all", "surface"}))) out.acts_on = static_cast<WindTarget>(*v);
  }
  const Rule ratio{"a number in (0, 1]", [](double x) { return x > 0.0 && x <= 1.0; }};
  if (auto v = rd.number(w, p, "surface_density_ratio", ratio, 0.9)) out.surface_density_ratio = *v;
}

void read_time(Reader& rd, const json& t, TimeSettings& out) {
  const std::string p = "time";
  if (auto v = rd.choice(t, p, "mode", names_of({"fixed", "cfl"}))) out.mode = static_cast<TimeStepMode>(*v);
  const auto dt = rd.number(t, p, "dt", positive());
  if (dt) out.dt = *dt;
  if (auto v = rd.number(t, p, "cfl_factor", positive(), 1.0)) out.cfl_factor = *v;
  // The default lower clamp is 1e-4 s, or dt itself where dt is smaller still, so that a
  // scene with a very small fixed dt need not spell dt_min out.
  const double dt_min_default = dt ? std::min(1e-4, *dt) : 1e-4;
  if (auto v = rd.number(t, p, "dt_min", positive(), dt_min_default)) {
    if (dt && *v > *dt) {
      rd.fail("time.dt_min", "a positive number <= time.dt (" + fmt(*dt) + ")",
              Reader::member(t, "dt_min") ? *Reader::member(t, "dt_min") : json(*v));
    } else {
      out.dt_min = *v;
    }
  }
  if (auto v = rd.number(t, p, "duration", positive(), 1.0)) out.duration = *v;
  if (auto v = rd.integer(t, p, "steps", 0, 0)) out.steps = *v;
  if (auto v = rd.number(t, p, "max_courant", non_negative(), 1.0)) out.max_courant = *v;
  if (auto v = rd.integer(t, p, "max_substeps", 1, 16, "an integer in [1, 1024]")) {
    if (*v <= 1024) out.max_substeps = *v;
    else rd.fail("time.max_substeps", "an integer in [1, 1024]", *Reader::member(t, "max_substeps"));
  }
}

// The "render" section (scene/render_settings.h): camera, frame rate, colour range, what is drawn.
void read_render(Reader& rd, const json& r, RenderSettings& out) {
  const std::string p = "render";
  const std::string camera_expect =
      "an object {\"position\": [x, y, z], \"look_at\": [x, y, z], \"up\": [x, y, z], \"fov\": degrees}";
  if (const json* c = rd.section(r, p, "camera", false, camera_expect)) {
    const std::string cp = "render.camera";
    const auto eye = rd.vec3(*c, cp, "position");
    const auto target = rd.vec3(*c, cp, "look_at");
    const auto up = rd.vec3(*c, cp, "up", glm::dvec3(0.0, 0.0, 1.0));
    const Rule fov_rule{"a vertical field of view in degrees, in (0, 180)", [](double x) { return x > 0.0 && x < 180.0; }};
    const auto fov = rd.number(*c, cp, "fov", fov_rule, 40.0);
    bool ok = eye && target && up && fov;
    if (eye && target) {
      const glm::dvec3 d = *target - *eye;
      if (!(d.x * d.x + d.y * d.y + d.z * d.z > 1e-18)) {
        rd.fail("render.camera.look_at", "a point other than render.camera.position " + fmt(*eye), c->at("look_at"));
        ok = false;
      } else if (up) {
        const glm::dvec3 x{d.y * up->z - d.z * up->y, d.z * up->x - d.x * up->z, d.x * up->y - d.y * up->x};
        const double dd = d.x * d.x + d.y * d.y + d.z * d.z, uu = up->x * up->x + up->y * up->y + up->z * up->z;
        if (!(x.x * x.x + x.y * x.y + x.z * x.z > 1e-12 * dd * uu)) {
          const json shown_up = Reader::member(*c, "up") ? *Reader::member(*c, "up") : json::array({0, 0, 1});
          rd.fail("render.camera.up", "a direction not parallel to the view direction look_at - position " + fmt(d),
                  shown_up);
          ok = false;
        }
      }
    }
    if (ok) out.camera = RenderCamera{*eye, *target, *up, *fov};
  }
  if (auto v = rd.number(r, p, "fps", positive(), 30.0)) out.fps = *v;
  const auto lo = rd.number(r, p, "speed_min", non_negative(), 0.0);
  if (lo) out.speed_min = *lo;
  if (const json* w = Reader::member(r, "speed_max")) {
    const std::string expect =
        lo ? "\"auto\" or a number > render.speed_min (" + fmt(*lo) + ")" : "\"auto\" or a number > render.speed_min";
    if (w->is_string() && w->get<std::string>() == "auto") {
      out.speed_max.reset();
    } else if (w->is_number() && std::isfinite(w->get<double>()) && w->get<double>() > lo.value_or(0.0)) {
      out.speed_max = w->get<double>();
    } else {
      rd.fail("render.speed_max", expect, *w);
    }
  }
  if (auto v = rd.boolean(r, p, "show_boundary", false)) out.show_boundary = *v;
}

Scene read_scene(const json& root, const std::string& origin, const std::vector<Applied>& overridden) {
  Reader rd(origin, overridden);
  Scene scene;
  scene.source_path = origin;
  if (!root.is_object()) {
    rd.fail_top("expected a JSON object at the top level, got " + shown(root));
    throw_all(rd.errors());
  }

  // Unknown keys first: a misspelled key would otherwise also show up as a missing one.
  {
    std::vector<std::string> unknown;
    check_keys(root, schema(), "", origin, [&rd](const std::string& p) { return rd.note(p); }, unknown);
    if (!unknown.empty()) throw_all(unknown);
  }

  const std::string name_expect =
      "a non-empty name of letters, digits, '_', '-' and '.', not starting with '.' "
      "(it names the output folder)";
  if (const json* n = Reader::member(root, "name")) {
    if (n->is_string() && plain_name(n->get<std::string>())) {
      scene.name = n->get<std::string>();
    } else {
      rd.fail("name", name_expect, *n);
    }
  } else {
    rd.missing("name", name_expect);
  }
  if (auto v = rd.string(root, "", "description", std::string())) scene.description = *v;

  const auto radius = rd.number(root, "", "particle_radius", positive());
  if (radius) scene.particle_radius = *radius;
  if (auto v = rd.number(root, "", "rest_density", positive(), 1000.0)) scene.rest_density = *v;
  if (auto v = rd.vec3(root, "", "gravity", glm::dvec3(0.0, 0.0, -9.81))) scene.gravity = *v;

  bool container_ok = false;
  if (const json* c = rd.section(root, "", "container", true,
                                 "an object {\"min\": [x, y, z], \"max\": [x, y, z]}")) {
    const auto lo = rd.vec3(*c, "container", "min");
    const auto hi = rd.vec3(*c, "container", "max");
    if (lo && hi) {
      if (hi->x > lo->x && hi->y > lo->y && hi->z > lo->z) {
        scene.container = Box{*lo, *hi};
        container_ok = true;
      } else {
        rd.fail("container.max", "[x, y, z] greater than container.min " + fmt(*lo) + " on every axis",
                c->at("max"));
      }
    }
  }

  if (const json* b = rd.section(root, "", "boundary", false,
                                 "an object {\"spacing\": number, \"volume_scale\": number or "
                                 "\"calibrated\", \"clamp\": true or false}")) {
    if (auto v = rd.number(*b, "boundary", "spacing", positive(), 1.0)) scene.boundary_spacing = *v;
    // gamma of V_b = gamma / sum_k W_bk (docs/physics.md): "calibrated" leaves it to the
    // solvers, which compute it from the kernel and the two spacings.
    if (const json* g = Reader::member(*b, "volume_scale")) {
      if (g->is_string() && g->get<std::string>() == "calibrated") {
        scene.boundary_volume_calibrated = true;
      } else if (g->is_number() && std::isfinite(g->get<double>()) && g->get<double>() > 0.0) {
        scene.boundary_volume_calibrated = false;
        scene.boundary_volume_scale = g->get<double>();
      } else {
        rd.fail("boundary.volume_scale", "a positive number or \"calibrated\"", *g);
      }
    }
    if (auto v = rd.boolean(*b, "boundary", "clamp", true)) scene.clamp_to_container = *v;
  }

  const std::string blocks_expect =
      "a non-empty array of blocks {\"min\": [x, y, z], \"max\": [x, y, z], \"velocity\": [x, y, z]}";
  if (const json* blocks = Reader::member(root, "fluid_blocks")) {
    if (!blocks->is_array() || blocks->empty()) {
      rd.fail("fluid_blocks", blocks_expect, *blocks);
    } else {
      for (std::size_t i = 0; i < blocks->size(); ++i) {
        const json& bj = (*blocks)[i];
        const std::string p = "fluid_blocks[" + std::to_string(i) + "]";
        if (!bj.is_object()) {
          rd.fail(p, "an object {\"min\": [x, y, z], \"max\": [x, y, z], \"velocity\": [x, y, z]}", bj);
          continue;
        }
        const auto lo = rd.vec3(bj, p, "min");
        const auto hi = rd.vec3(bj, p, "max");
        const auto vel = rd.vec3(bj, p, "velocity", glm::dvec3(0.0));
        if (!lo || !hi || !vel) continue;
        if (!(hi->x > lo->x && hi->y > lo->y && hi->z > lo->z)) {
          rd.fail(p + ".max", "[x, y, z] greater than " + p + ".min " + fmt(*lo) + " on every axis", bj.at("max"));
          continue;
        }
        const Box box{*lo, *hi};
        bool ok = true;
        // Touching a wall is fine, and so is overlapping another block: the fluid is one lattice
        // kept a spacing from the walls, and a point is taken once (sampling.h).
        if (container_ok) {
          const Box& c = scene.container;
          const bool inside = lo->x >= c.min.x && lo->y >= c.min.y && lo->z >= c.min.z &&
                              hi->x <= c.max.x && hi->y <= c.max.y && hi->z <= c.max.z;
          if (!inside) {
            rd.fail_text(p, "expected a block inside the container " + fmt_box(c.min, c.max) +
                                ", got " + fmt_box(*lo, *hi));
            ok = false;
          }
        }
        if (radius) {
          const double s = 2.0 * *radius;
          const glm::dvec3 e = *hi - *lo;
          if (!(e.x > s && e.y > s && e.z > s)) {
            rd.fail_text(p, "expected a block that holds at least one particle, longer than the "
                            "lattice spacing 2r = " + fmt(s) + " on every axis, got extent " + fmt(e));
            ok = false;
          }
        }
        if (ok) scene.fluid_blocks.push_back(FluidBlock{box, *vel});
      }
    }
  } else {
    rd.missing("fluid_blocks", blocks_expect);
  }

  if (const json* w = rd.section(root, "", "wind", false, "an object (docs/scenes.md, \"wind\")")) {
    read_wind(rd, *w, container_ok ? std::optional<double>(scene.container.min.z) : std::nullopt, scene.wind);
  }

  std::vector<std::string> solver_keys(std::begin(kSolverKeys), std::end(kSolverKeys));
  if (const json* s = rd.section(root, "", "solver", true,
                                 "an object naming every solver parameter: " + list(solver_keys))) {
    read_solver(rd, *s, scene.solver);
  }
  if (const json* t = rd.section(root, "", "time", true,
                                 "an object with at least \"mode\" (fixed or cfl) and \"dt\"")) {
    read_time(rd, *t, scene.time);
  }
  if (const json* o = rd.section(root, "", "output", false, "an object {\"vtk_every\": integer}")) {
    if (auto v = rd.integer(*o, "output", "vtk_every", 0, 0)) scene.output.vtk_every = *v;
  }
  if (const json* r = rd.section(root, "", "render", false,
                                 "an object {\"camera\": {...}, \"fps\": number, \"speed_min\": number, "
                                 "\"speed_max\": number or \"auto\", \"show_boundary\": true or false}")) {
    read_render(rd, *r, scene.render);
  }

  if (!rd.errors().empty()) throw_all(rd.errors());
  // Bounds of the scene as a whole, once every value is valid, so that run, compare and bench
  // all refuse before anything is sampled or allocated: lengths the engine's floats can hold
  // (scene/precision_bounds.h), a time step and a step count that can end (scene/time_bounds.h),
  // and particles, grid cells and memory this engine and this machine can hold (scene/scene_size.h).
  for (const SceneProblem& p : precision_problems(scene)) rd.fail_text(p.key, p.text);
  for (const SceneProblem& p : time_bound_problems(scene)) rd.fail_text(p.key, p.text);
  if (auto p = size_problem(scene, estimate_scene_size(scene), machine_size_limits())) rd.fail_text(p->key, p->text);
  if (!rd.errors().empty()) throw_all(rd.errors());
  return scene;
}

}  // namespace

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

Scene parse_scene(const std::string& json_text, const std::string& origin,
                  const std::vector<SceneOverride>& overrides) {
  json root = parse_json(json_text, origin);
  std::vector<Applied> overridden;
  if (!overrides.empty() && !root.is_object()) {
    throw SceneError(origin + ": expected a JSON object at the top level, got " + shown(root));
  }
  for (const SceneOverride& o : overrides) {
    overridden.push_back(Applied{apply_override(root, o, origin), o.key + "=" + o.value});
  }
  return read_scene(root, origin, overridden);
}

Scene load_scene(const std::string& path, const std::vector<SceneOverride>& overrides) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw SceneError(path + ": is a directory, not a scene file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw SceneError(path + ": cannot open the scene file (" + std::strerror(errno) + ")");
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) {
    throw SceneError(path + ": cannot read the scene file (" + std::strerror(errno) + ")");
  }
  return parse_scene(text.str(), path, overrides);
}

}  // namespace dfpbf
