// Reading a scene's values: the errors of one load, each naming the file and the key (and the
// --set that gave the value), and the walk over a section's declared keys (scene_keys.h) that
// reads each present key by its rule, reports a missing required one, and fills in defaults.
#pragma once

#include "scene/scene_diagnostics.h"
#include "scene/scene_keys.h"
#include "scene/scene_overrides.h"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace dfpbf::loader {

class Reader {
 public:
  Reader(std::string origin, std::vector<AppliedOverride> overridden);

  std::vector<std::string>& errors() { return errors_; }
  const std::string& origin() const { return origin_; }

  // " (the value came from --set ...)" when an override touched this key or one around it.
  std::string note(const std::string& path) const;

  void fail(const std::string& path, const std::string& expect, const json& got, const std::string& hint = "");
  void fail_text(const std::string& path, const std::string& text);
  void missing(const std::string& path, const std::string& expect);
  void fail_top(const std::string& text);

  static const json* member(const json& obj, const std::string& key);

  // A section of `parent`: nullptr when absent (after reporting it if required) or not an object.
  const json* section(const json& parent, const keys::KeyInfo& info);

 private:
  std::string origin_;
  std::vector<AppliedOverride> overridden_;
  std::vector<std::string> errors_;
};

// Reads the keys of `keys` (those of `group` only, where a section has groups) from the object
// `obj` at `path` into `out`, in declaration order, so that a key's rule may depend on the keys
// before it. Returns the keys that failed.
template <class T>
keys::KeyState read_keys(Reader& rd, const json& obj, const std::string& path, const std::vector<keys::Key<T>>& list,
                         T& out, const std::string& group = "") {
  keys::KeyState state;
  for (const keys::Key<T>& k : list) {
    if (k.group != group) continue;
    const std::string name = k.name();
    const std::string p = join_key(path, name);
    if (const json* v = Reader::member(obj, name)) {
      if (std::optional<keys::Refusal> r = k.read(*v, out, state)) {
        rd.fail(p, r->expect, *v, r->hint);
        state.failed.insert(name);
      }
    } else if (k.needed && k.needed(out)) {
      rd.missing(p, k.allowed);
      state.failed.insert(name);
    } else {
      if (k.fill) k.fill(out, state);
      if (!k.relation) continue;
      if (std::optional<keys::Refusal> r = k.relation(out, state)) {
        rd.fail_text(p, "expected " + r->expect + ", got its default " + shown(k.write(out)));
        state.failed.insert(name);
      }
    }
  }
  return state;
}

// Reads a whole scene from its parsed (and overridden) JSON: unknown keys first, then every
// section, then the bounds of the scene as a whole (scene_sections.cpp).
Scene read_scene(const json& root, const std::string& origin, const std::vector<AppliedOverride>& overridden);

}  // namespace dfpbf::loader
