// The scene file's keys, each declared once (scene_keys.cpp): its path, the Scene member it fills,
// its rule (type, range, choices, in the words of the loader's messages), its default and one line
// of documentation. The section readers (scene_sections.cpp), the --set overrides
// (scene_overrides.cpp), the unknown-key check and its suggestions (scene_diagnostics.cpp), the
// printer and the key tables of docs/scenes.md (scene_printer.cpp, `dfpbf keys`) all work from
// these declarations, so that no key is known to one of them and unknown to another.
#pragma once

#include "scene/scene.h"

#include <nlohmann/json.hpp>

#include <functional>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace dfpbf::keys {

using json = nlohmann::json;
using ordered_json = nlohmann::ordered_json;

// When an absent key is an error.
enum class Need {
  optional,   // absent: its default
  required,   // absent: an error
  with_wind,  // an error while the wind blows (wind.enabled), its default otherwise
};

// What every user of the declarations knows of a key or a section, whatever it fills.
struct KeyInfo {
  std::string path;      // "solver.omega"; keys of an array's elements: "fluid_blocks[i].min"
  std::string type;      // as docs/scenes.md writes it: "number", "integer", "vector", "object", ...
  std::string allowed;   // what the loader expects, in its messages' words: "a positive number"
  std::string fallback;  // the default as docs/scenes.md writes it ("`1.0`"), or "required"
  std::string doc;       // one line: what it means
  Need need = Need::optional;
  bool text = false;     // a string key: --set takes the value's text as it is (name, description)
  std::string group;     // keys that go together: wind.pulse reads one group, "seconds" or "steps"

  std::string name() const;  // the last part of the path: "omega"
};

// A refused value: what was expected (the message's "expected ...") and a hint for the end of
// the message (" (did you mean 'rdfpbf'?)").
struct Refusal {
  std::string expect;
  std::string hint;
};

// The keys of one section refused or missing so far, for a rule that depends on an earlier key
// (max_density_iterations >= min_density_iterations): it says less where that one failed.
struct KeyState {
  std::set<std::string> failed;
  bool ok(const std::string& name) const { return failed.count(name) == 0; }
};

// A key that fills a member of T, the settings struct of its section (SolverSettings for
// "solver", Scene for the top level and "boundary", FluidBlock for "fluid_blocks[i]").
template <class T>
struct Key : KeyInfo {
  // Reads a present value into `t`, or refuses it and leaves `t` as it was.
  std::function<std::optional<Refusal>(const json& v, T& t, const KeyState& s)> read;
  // The value as a scene file writes it.
  std::function<ordered_json(const T& t)> write;
  // Whether an absent key is an error (null: never); `need` says the same to the docs.
  std::function<bool(const T& t)> needed;
  // An absent key's default where it depends on another key (omega on the method, dt_min on dt).
  // Without it the value `t` holds stays: the struct's default, or what the section reader set
  // (wind.bottom: the container's floor).
  std::function<void(T& t, const KeyState& s)> fill;
  // A rule between keys that a default must meet too (max >= min iterations): checked when the
  // key is absent; `read` checks it on a present value.
  std::function<std::optional<Refusal>(const T& t, const KeyState& s)> relation;
};

template <class T>
struct Section {
  KeyInfo info;  // the section itself: its path, "object", whether required, its expected shape
  std::vector<Key<T>> keys;
};

// Every section's declarations, in file order.
struct Declarations {
  Section<Scene> top;            // name, description, particle_radius, rest_density, gravity
  Section<Box> container;
  Section<Scene> boundary;       // members of Scene itself
  KeyInfo blocks;                // "fluid_blocks": the array
  Section<FluidBlock> block;     // "fluid_blocks[i]": one element
  KeyInfo bodies;                // "bodies": the array
  Section<RigidBodySettings> body;  // "bodies[i]": one element
  Section<WindSettings> wind;
  Section<WindPulse> pulse;      // "wind.pulse": keys of two groups, "seconds" and "steps"
  Section<SolverSettings> solver;
  Section<TimeSettings> time;
  Section<OutputSettings> output;
  Section<RenderSettings> render;
  Section<RenderCamera> camera;  // "render.camera"
};

// Built once from the code (the solver's method names come from the method registry).
const Declarations& declarations();

// The shape of the file, made from the declarations: which keys exist where.
struct SchemaNode {
  enum Kind { leaf, object, array };
  std::string name;
  Kind kind = leaf;
  const KeyInfo* info = nullptr;     // null for the root and for an array's element node "[]"
  std::vector<SchemaNode> children;  // object: its keys; array: one element node named "[]"
};

const SchemaNode& schema();
const SchemaNode* find_child(const SchemaNode& node, const std::string& key);

// Every key and section of the schema, in file order (a depth-first walk of schema()).
const std::vector<const KeyInfo*>& all_keys();

}  // namespace dfpbf::keys
