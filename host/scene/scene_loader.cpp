// Scene files: parse, apply --set overrides, check every key against the schema, then read and
// validate the values (docs/scenes.md). A scene either loads whole or fails with messages that
// each start with the file name and say which key and what was expected. The parts: the key
// declarations (scene_keys.*), the messages (scene_diagnostics.*), the overrides
// (scene_overrides.*), the section readers (scene_reader.*, scene_sections.cpp).
#include "scene/scene_loader.h"

#include "scene/scene_diagnostics.h"
#include "scene/scene_overrides.h"
#include "scene/scene_reader.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace dfpbf {

Scene parse_scene(const std::string& json_text, const std::string& origin,
                  const std::vector<SceneOverride>& overrides) {
  nlohmann::json root = loader::parse_json(json_text, origin);
  std::vector<loader::AppliedOverride> overridden;
  if (!overrides.empty() && !root.is_object()) {
    throw SceneError(origin + ": expected a JSON object at the top level, got " + loader::shown(root));
  }
  for (const SceneOverride& o : overrides) {
    overridden.push_back(loader::AppliedOverride{loader::apply_override(root, o, origin), o.key + "=" + o.value});
  }
  return loader::read_scene(root, origin, overridden);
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
