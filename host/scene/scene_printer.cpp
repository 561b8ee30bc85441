// The printer and the key tables (scene_printer.h): both walk the key declarations, so that a
// key the loader reads is a key they write.
#include "scene/scene_printer.h"

#include "scene/scene_keys.h"

#include <algorithm>
#include <stdexcept>

namespace dfpbf {

namespace {

using nlohmann::ordered_json;

template <class T>
ordered_json write_keys(const keys::Section<T>& sec, const T& value, const std::string& group = "") {
  ordered_json j = ordered_json::object();
  for (const keys::Key<T>& k : sec.keys) {
    if (k.group == group) j[k.name()] = k.write(value);
  }
  return j;
}

ordered_json write_wind(const WindSettings& w) {
  const keys::Declarations& d = keys::declarations();
  ordered_json j = write_keys(d.wind, w);
  if (w.pulse.form != WindPulseForm::always) {
    j["pulse"] = write_keys(d.pulse, w.pulse, w.pulse.form == WindPulseForm::seconds ? "seconds" : "steps");
  }
  return j;
}

ordered_json write_render(const RenderSettings& r) {
  const keys::Declarations& d = keys::declarations();
  ordered_json j = ordered_json::object();
  if (r.camera) j["camera"] = write_keys(d.camera, *r.camera);
  const ordered_json rest = write_keys(d.render, r);
  for (const auto& [key, value] : rest.items()) j[key] = value;
  return j;
}

// JSON laid out as the shipped scenes are: a key a line, indented by 2, with vectors on one line.
std::string layout(const ordered_json& v, const std::string& indent) {
  const bool flat = v.is_array() && std::none_of(v.begin(), v.end(), [](const ordered_json& e) {
    return e.is_structured();
  });
  if (!v.is_structured()) return v.dump();
  if (v.empty()) return v.is_array() ? "[]" : "{}";
  if (flat) {
    std::string s = "[";
    for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i].dump();
    return s + "]";
  }
  const std::string inner = indent + "  ";
  std::string s = v.is_array() ? "[\n" : "{\n";
  bool first = true;
  for (auto it = v.begin(); it != v.end(); ++it) {
    s += (first ? "" : ",\n") + inner;
    if (v.is_object()) s += ordered_json(it.key()).dump() + ": ";
    s += layout(*it, inner);
    first = false;
  }
  return s + "\n" + indent + (v.is_array() ? "]" : "}");
}

// The node of a section's path ("" the root, "fluid_blocks[i]" the element of the array).
const keys::SchemaNode* find_section(const keys::SchemaNode& node, const std::string& path) {
  if (node.kind == keys::SchemaNode::object && (node.info ? node.info->path : "") == path) return &node;
  for (const keys::SchemaNode& c : node.children) {
    if (const keys::SchemaNode* found = find_section(c, path)) return found;
  }
  return nullptr;
}

void object_paths(const keys::SchemaNode& node, std::vector<std::string>& out) {
  if (node.kind == keys::SchemaNode::object) out.push_back(node.info ? node.info->path : "");
  for (const keys::SchemaNode& c : node.children) object_paths(c, out);
}

// A table cell: a '|' of the text would end the cell.
std::string cell(const std::string& text) {
  std::string out;
  for (char c : text) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

}  // namespace

ordered_json scene_to_json(const Scene& s) {
  const keys::Declarations& d = keys::declarations();
  ordered_json j = write_keys(d.top, s);
  j["container"] = write_keys(d.container, s.container);
  j["boundary"] = write_keys(d.boundary, s);
  ordered_json blocks = ordered_json::array();
  for (const FluidBlock& b : s.fluid_blocks) blocks.push_back(write_keys(d.block, b));
  j["fluid_blocks"] = blocks;
  if (!s.bodies.empty()) {
    ordered_json bodies = ordered_json::array();
    for (const RigidBodySettings& b : s.bodies) bodies.push_back(write_keys(d.body, b));
    j["bodies"] = bodies;
  }
  j["wind"] = write_wind(s.wind);
  j["solver"] = write_keys(d.solver, s.solver);
  j["time"] = write_keys(d.time, s.time);
  j["output"] = write_keys(d.output, s.output);
  j["render"] = write_render(s.render);
  return j;
}

std::string scene_to_json_text(const Scene& scene) { return layout(scene_to_json(scene), "") + "\n"; }

std::vector<std::string> key_table_sections() {
  std::vector<std::string> out;
  object_paths(keys::schema(), out);
  return out;
}

std::string key_table_markdown(const std::string& section) {
  const keys::SchemaNode* node = find_section(keys::schema(), section);
  if (!node) throw std::invalid_argument("no section '" + section + "' in the scene keys");
  std::string t = "| key | type | default | allowed | meaning |\n|---|---|---|---|---|\n";
  for (const keys::SchemaNode& c : node->children) {
    const keys::KeyInfo& k = *c.info;
    t += "| `" + k.name() + "` | " + cell(k.type) + " | " + cell(k.fallback) + " | " + cell(k.allowed) + " | " +
         cell(k.doc) + " |\n";
  }
  return t;
}

std::string key_table_block(const std::string& section) {
  const std::string name = section.empty() ? "top" : section;
  return "<!-- dfpbf keys " + name + " (generated from host/scene/scene_keys*.cpp: edit there) -->\n" +
         key_table_markdown(section) + "<!-- end of dfpbf keys " + name + " -->\n";
}

}  // namespace dfpbf
