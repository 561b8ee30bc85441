// Messages of the scene loader (scene_diagnostics.h). Every message starts with the file's name
// and names the key, so that a user fixes a scene in one pass instead of finding out mid-run.
#include "scene/scene_diagnostics.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <set>
#include <utility>

namespace dfpbf::loader {

std::string fmt(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

std::string fmt(const glm::dvec3& v) { return "[" + fmt(v.x) + ", " + fmt(v.y) + ", " + fmt(v.z) + "]"; }

std::string fmt_box(const glm::dvec3& lo, const glm::dvec3& hi) { return fmt(lo) + ".." + fmt(hi); }

namespace {
std::string cut(std::string s) {
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}
}  // namespace

std::string shown(const json& v) { return cut(v.dump()); }
std::string shown(const nlohmann::ordered_json& v) { return cut(v.dump()); }

std::string list(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i) s += (i ? ", " : "") + names[i];
  return s;
}

std::string join_key(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// Transpositions count as one edit, so that "omgea" is one edit from "omega", as a person
// would count it.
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

// Close enough: within a third of the word's length (at least one edit, at most three), case
// ignored.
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

// A near miss among the level's own keys comes first; then the same name, or a near miss,
// elsewhere, for a key put at the wrong level ("dt" at the top level is "time.dt").
std::string suggestion(const keys::SchemaNode& level, const std::string& level_path, const std::string& key) {
  std::vector<std::string> names;
  for (const keys::SchemaNode& c : level.children) names.push_back(c.name);
  if (auto n = nearest(key, names)) return " (did you mean '" + join_key(level_path, *n) + "'?)";
  const std::vector<const keys::KeyInfo*>& all = keys::all_keys();
  for (const keys::KeyInfo* k : all) {
    if (lower(k->name()) == lower(key)) return " (did you mean '" + k->path + "'?)";
  }
  names.clear();
  for (const keys::KeyInfo* k : all) names.push_back(k->name());
  if (auto n = nearest(key, names)) {
    for (const keys::KeyInfo* k : all) {
      if (k->name() == *n) return " (did you mean '" + k->path + "'?)";
    }
  }
  return "";
}

// Values of the wrong kind (a number where an object belongs) are left to the section readers,
// which report them with the expectation.
void find_unknown_keys(const json& j, const keys::SchemaNode& node, const std::string& path,
                       const std::string& origin, const std::function<std::string(const std::string&)>& note,
                       std::vector<std::string>& errors) {
  if (node.kind == keys::SchemaNode::object && j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      const keys::SchemaNode* child = keys::find_child(node, it.key());
      const std::string p = join_key(path, it.key());
      if (!child) {
        errors.push_back(origin + ": unknown key '" + p + "'" + suggestion(node, path, it.key()) + note(p));
      } else {
        find_unknown_keys(it.value(), *child, p, origin, note, errors);
      }
    }
  } else if (node.kind == keys::SchemaNode::array && j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) {
      find_unknown_keys(j[i], node.children[0], path + "[" + std::to_string(i) + "]", origin, note, errors);
    }
  }
}

// A cap keeps a badly broken file from printing hundreds of lines; the first ones are what a
// user fixes first anyway.
void throw_all(const std::vector<std::string>& errors) {
  constexpr std::size_t kShown = 20;
  std::string all;
  for (std::size_t i = 0; i < errors.size() && i < kShown; ++i) all += (i ? "\n" : "") + errors[i];
  if (errors.size() > kShown) {
    all += "\n(" + std::to_string(errors.size() - kShown) + " more errors not shown)";
  }
  throw SceneError(all);
}

namespace {

// Where the parser is, to name a key given twice by its path.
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

// Line and column from the byte count, the way nlohmann counts them: e.byte characters were
// read, the last being the offending one (or the end of the text).
std::string syntax_error(const json::parse_error& e, const std::string& text, const std::string& origin) {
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
  return origin + ": not valid JSON at line " + std::to_string(line) + ", column " + std::to_string(column) +
         ": " + detail;
}

}  // namespace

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
    throw SceneError(syntax_error(e, text, origin));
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

}  // namespace dfpbf::loader
