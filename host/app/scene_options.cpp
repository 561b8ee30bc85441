#include "app/commands.h"

namespace dfpbf::app {

Scene load_scene_with_options(const SceneOptions& o) {
  std::vector<SceneOverride> overrides;
  // The dedicated flags are overrides like any other, applied before the --set ones so that a
  // --set given explicitly has the last word.
  if (!o.method.empty()) overrides.push_back({"solver.method", o.method});
  if (o.steps >= 0) overrides.push_back({"time.steps", std::to_string(o.steps)});
  if (o.duration > 0.0) {
    overrides.push_back({"time.steps", "0"});
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", o.duration);
    overrides.push_back({"time.duration", buf});
  }
  for (const std::string& s : o.sets) overrides.push_back(parse_override(s));
  return load_scene(o.scene_path, overrides);
}

}  // namespace dfpbf::app
