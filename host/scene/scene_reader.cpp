// The errors of one load (scene_reader.h): every message starts with the file's name and names
// the key, and says so where the value came from --set.
#include "scene/scene_reader.h"

#include <utility>

namespace dfpbf::loader {

namespace {

// Whether `inner` is `outer` or lies inside it ("time.dt" in "time", "fluid_blocks[0].min" in
// "fluid_blocks").
bool related(const std::string& inner, const std::string& outer) {
  if (inner.compare(0, outer.size(), outer) != 0) return false;
  return inner.size() == outer.size() || inner[outer.size()] == '.' || inner[outer.size()] == '[';
}

}  // namespace

Reader::Reader(std::string origin, std::vector<AppliedOverride> overridden)
    : origin_(std::move(origin)), overridden_(std::move(overridden)) {}

std::string Reader::note(const std::string& path) const {
  for (const AppliedOverride& o : overridden_) {
    if (related(path, o.path) || related(o.path, path)) return " (the value came from --set " + o.text + ")";
  }
  return "";
}

void Reader::fail(const std::string& path, const std::string& expect, const json& got, const std::string& hint) {
  errors_.push_back(origin_ + ": key '" + path + "': expected " + expect + ", got " + shown(got) + note(path) + hint);
}

void Reader::fail_text(const std::string& path, const std::string& text) {
  errors_.push_back(origin_ + ": key '" + path + "': " + text + note(path));
}

void Reader::missing(const std::string& path, const std::string& expect) {
  errors_.push_back(origin_ + ": missing key '" + path + "' (expected " + expect + ")");
}

void Reader::fail_top(const std::string& text) { errors_.push_back(origin_ + ": " + text); }

const json* Reader::member(const json& obj, const std::string& key) {
  if (!obj.is_object()) return nullptr;
  auto it = obj.find(key);
  return it == obj.end() ? nullptr : &*it;
}

const json* Reader::section(const json& parent, const keys::KeyInfo& info) {
  const json* v = member(parent, info.name());
  if (!v) {
    if (info.need == keys::Need::required) missing(info.path, info.allowed);
    return nullptr;
  }
  if (!v->is_object()) {
    fail(info.path, info.allowed, *v);
    return nullptr;
  }
  return v;
}

}  // namespace dfpbf::loader
